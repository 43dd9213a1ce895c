#pragma once
// Module header: every public header of cdbcm/mill/, the ball mill: configuration with the paper's presets,
// the dense placement and bed measures, and the sample builder. Kept complete by
// tests/static/umbrella_check.cmake.

#include "cdbcm/mill/mill_config.hpp"
#include "cdbcm/mill/packing.hpp"
#include "cdbcm/mill/sample_builder.hpp"

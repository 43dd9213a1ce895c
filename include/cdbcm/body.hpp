#pragma once
// Module header: every public header of cdbcm/body/, bodies as arrays (positions, velocities, shapes) and the
// drum and plane walls. Kept complete by tests/static/umbrella_check.cmake.

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/body/walls.hpp"

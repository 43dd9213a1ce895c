#pragma once
// Module header: every public header of cdbcm/restitution/, the RestitutionRule concept and the restitution
// rules (weighted mean, none). Kept complete by tests/static/umbrella_check.cmake.

#include "cdbcm/restitution/concepts.hpp"
#include "cdbcm/restitution/weighted_mean.hpp"

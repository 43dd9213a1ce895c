#pragma once
// Module header: every public header of cdbcm/bcm/, the Bonded Cell Method's particles: parents, fragments
// (union-find), damage, sizes and specific surface. Kept complete by tests/static/umbrella_check.cmake.

#include "cdbcm/bcm/disjoint_sets.hpp"
#include "cdbcm/bcm/particle_set.hpp"

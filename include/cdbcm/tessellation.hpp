#pragma once
// Module header: every public header of cdbcm/tessellation/, the TessellationGenerator concept, Voronoi and
// lattice cells, shared sides. Kept complete by tests/static/umbrella_check.cmake.

#include "cdbcm/tessellation/concepts.hpp"
#include "cdbcm/tessellation/lattice.hpp"
#include "cdbcm/tessellation/shared_sides.hpp"
#include "cdbcm/tessellation/voronoi.hpp"

#pragma once
// Module header: every public header of cdbcm/solver/, the body-level NLGS, the sweep orders, the
// Delassus-level NLGS and its natural-map error. Kept complete by tests/static/umbrella_check.cmake.

#include "cdbcm/solver/anderson_acceleration.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/contact_solver.hpp"
#include "cdbcm/solver/delassus.hpp"
#include "cdbcm/solver/delassus_nlgs.hpp"
#include "cdbcm/solver/fragment_balance.hpp"
#include "cdbcm/solver/linear_solver.hpp"
#include "cdbcm/solver/natural_map_error.hpp"
#include "cdbcm/solver/nlgs.hpp"
#include "cdbcm/solver/parameters.hpp"
#include "cdbcm/solver/rigid_fragments.hpp"
#include "cdbcm/solver/sparse_least_squares.hpp"
#include "cdbcm/solver/subspace_solve.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/solver/sweep/parallel_concepts.hpp"
#include "cdbcm/solver/sweep/partitioned.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"
#include "cdbcm/solver/warm_start.hpp"

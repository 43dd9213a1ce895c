#pragma once
// Module header: every public header of cdbcm/laws/, the ContactLaw and BondingLaw concepts and the contact
// laws (Signorini-Coulomb, frictionless, bonded cells). Kept complete by tests/static/umbrella_check.cmake.

#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/laws/cohesive_local_solver.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/coulomb_local_solver.hpp"
#include "cdbcm/laws/local_branch.hpp"
#include "cdbcm/laws/local_factors.hpp"
#include "cdbcm/laws/local_problem.hpp"
#include "cdbcm/laws/mergeable_points.hpp"
#include "cdbcm/laws/signorini_coulomb.hpp"

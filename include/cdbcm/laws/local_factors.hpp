#pragma once
// Optional requirement (10) of ContactLaw: the quotients of a point's local solve that stay the
// same for a whole step, taken once per solve instead of at every visit.
//
// A visit of the body-level sweep computes b from the bodies' current velocities, then the law's
// exact 2x2 solve divides by det W (the stick case), by W_nn + s mu W_tn (the slide case) and,
// for an open predictive point, g_m / h. None of the divisors depends on the velocities, but
// the quotients do (through b), so each division sits on the chain from one visit's velocity
// store to the next visit's load: about 13 cycles of latency each, two or three per visit, where
// a visit costs about 75 (docs/performance.md, "The local solve's divisions"). With the
// reciprocals taken once per solve a visit multiplies instead.
//
//   law.local_factors_of(problem, state) -> local_factors   once per point and solve; problem
//                                                          holds W, gap and time step (its b is
//                                                          not read)
//   law.solve_local(problem, state, factors) -> local_solution
//                                                          the same cases in the same order as
//                                                          solve_local(problem, state), with each
//                                                          quotient x / d replaced by x * (1 / d):
//                                                          the same solution up to the rounding
//                                                          of a product instead of a quotient
//                                                          (a few ulps), and the same open case
//                                                          bit for bit (g_m / h is the same
//                                                          quotient, taken earlier)

#include <concepts>

#include "cdbcm/laws/coulomb_local_solver.hpp"
#include "cdbcm/laws/local_problem.hpp"

namespace cdbcm::laws {

/// The step-constant quotients of one point's local solve (requirement (10), the file comment).
struct local_factors {
  coulomb_local_factors coulomb;  ///< 1 / det W and 1 / (W_nn +- mu W_tn) of the frictional solve
  double gap_rate = 0;            ///< g_m / h, the predictive gap's normal shift (m/s)
};

/// Optional requirement (10) of ContactLaw (the file comment). A solver that sweeps a point many
/// times with the same W (solver::nlgs_solve) takes the factors once per solve when the law has
/// them.
template <class L>
concept HasLocalFactors = requires(const L& law, const local_problem& p, const typename L::point_state& s,
                                   const local_factors& f) {
  { law.local_factors_of(p, s) } -> std::same_as<local_factors>;
  { law.solve_local(p, s, f) } -> std::same_as<local_solution>;
};

}  // namespace cdbcm::laws

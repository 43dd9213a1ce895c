#pragma once
// The branch of a contact law a point's local solution lies on, as linear conditions: what a
// solver needs to finish a step with one linear solve once Gauss-Seidel has found every point's
// status (solver/subspace_solve.hpp).
//
// On each branch the local solution is affine in the velocity: with w = W R + b + c (c the
// law's own shift: restitution, positive gap, bond drift),
//   free     R = 0                                   (open)
//   stick    w_t = 0 and w_n = 0                      (inside the cone, an intact bond below its
//                                                      thresholds)
//   slide    R = d rho with rho >= 0, and w_n = 0     (on a Coulomb cone: d = (s mu, 1))
//   hold     R kept as it is                          (a branch the law does not linearise, such
//                                                      as a bond flowing at its threshold)

#include <concepts>
#include <cstdint>

#include "cdbcm/laws/local_problem.hpp"

namespace cdbcm::laws {

/// Which linear conditions hold on a point's branch (see the file comment).
enum class branch_kind : std::uint8_t { free, stick, slide, hold };

/// One point's branch and the constants of its conditions.
struct local_branch {
  branch_kind kind = branch_kind::hold;  ///< which conditions hold
  velocity2 offset;    ///< c: the velocity the law adds to W R + b before its conditions (m/s)
  impulse2 direction;  ///< d for slide: R = d rho (dimensionless, d_n = 1)
};

/// Optional requirement (8) of ContactLaw: law.branch(problem, state, status) -> local_branch, the
/// branch on which law.solve_local(problem, state) returned `status`. A solver that finishes the
/// step by a linear solve (solver::solver_method::subspace) needs it.
template <class L>
concept HasLinearBranch = requires(const L& law, const local_problem& p, const typename L::point_state& s,
                                   contact_status status) {
  { law.branch(p, s, status) } -> std::same_as<local_branch>;
};

/// The branch of the Signorini-Coulomb solve (laws/coulomb_local_solver.hpp) for the status it
/// returned, with the velocity offset c and friction coefficient mu of that solve.
inline local_branch coulomb_branch(contact_status status, velocity2 offset, double mu) {
  switch (status) {
    case contact_status::stick:
      return {branch_kind::stick, offset, {}};
    case contact_status::slide_positive:
      return {branch_kind::slide, offset, {mu, 1}};
    case contact_status::slide_negative:
      return {branch_kind::slide, offset, {-mu, 1}};
    case contact_status::open:
    case contact_status::inactive:
      return {branch_kind::free, offset, {}};
    case contact_status::yielding:
      break;
  }
  return {branch_kind::hold, offset, {}};
}

}  // namespace cdbcm::laws

#pragma once
// The ContactLaw policy concept.
//
// A contact law decides, for one contact point, whether it takes part in the step and what
// impulse it carries given its local problem (laws/local_problem.hpp). It never sees the
// simulator.

#include <concepts>
#include <string_view>
#include <type_traits>

#include "cdbcm/laws/local_problem.hpp"

namespace cdbcm::laws {

/// A contact law: for one contact point, whether it takes part in the step and what impulse it
/// carries given its local problem. Requirements, numbered so that diagnostics and docs can refer
/// to them:
///  (1) L is copyable and default constructible; its parameters are public data members with
///      units in their comments, checked by validate().
///  (2) L::name is a static constexpr std::string_view, used in manifests and benchmark labels.
///  (3) L::point_state is a trivially copyable type the simulator stores for every contact point
///      of this law (empty for laws without memory; bond state for cohesive laws).
///  (4) law.is_active(problem, state) -> bool: whether the point enters the sweep this step.
///      An inactive point carries no impulse.
///  (5) law.solve_local(problem, state) -> local_solution: the exact solution of the local
///      problem, the impulse satisfying the law with w = W R + b (+ its own shifts).
///  (6) law.validate() throws cdbcm::input_error naming the field if a parameter is out of range.
///  Optional:
///  (7) law.make_point_state(pair_kind) -> point_state: the state of a newly detected point. Without it
///      the simulator value-initialises point_state.
///  (8) law.branch(problem, state, status) -> local_branch: the linear conditions of the branch
///      solve_local's result lies on (laws/local_branch.hpp, HasLinearBranch). Without it the
///      subspace solver method is not available for the law.
///  (9) law.same_local_law(state_a, state_b) -> bool: whether two points obey the same local law, so
///      that the points of one straight side between two rigid bodies can be solved as its two
///      extreme points (laws/mergeable_points.hpp, HasMergeablePoints). Without it no side is merged.
///  (10) law.local_factors_of(problem, state) -> local_factors and law.solve_local(problem, state,
///      factors) -> local_solution: the quotients of the local solve that stay the same for a step,
///      taken once per solve, and the solve that multiplies by them (laws/local_factors.hpp,
///      HasLocalFactors). Without it every visit divides.
template <class L>
concept ContactLaw = std::copyable<L> && std::default_initializable<L> && requires {
  { L::name } -> std::convertible_to<std::string_view>;
} && requires {
  typename L::point_state;
} && std::is_trivially_copyable_v<typename L::point_state> &&
    requires(const L& law, const local_problem& p, const typename L::point_state& s) {
  { law.is_active(p, s) } -> std::same_as<bool>;
  { law.solve_local(p, s) } -> std::same_as<local_solution>;
  law.validate();
};

/// A contact law that can hold persistent bonds (the Bonded Cell Method). On top of ContactLaw:
///  (B1) law.make_bond_point(interface_length) -> point_state: one end of an intact interface of that
///       length (m);
///  (B2) L::is_bonded(state) -> bool: whether the point is still intact;
///  (B3) law.advance(state, u_minus, u_plus, status, h, theta) -> bool: the end-of-step update of an
///       intact point from its relative velocities and final status; true when it broke in this step.
///  (B4) L::plastic_displacement(state) -> velocity2: the relative displacement (t, n) of the two
///       material points that the law accounts for (m). For an intact point the simulator passes in
///       local_problem::restitution_shift the drift velocity (geometric - plastic displacement) / (theta h),
///       the positional error that a finite Gauss-Seidel solve leaves, and the law decides how much
///       of it to correct in the step.
///  Optional:
///  (B5) law.drift_to_project(problem, state) -> velocity2: the relative displacement (t, n) (m) the
///       simulator gives an intact point that sticks at the end of the step by moving its cells'
///       positions, not their velocities (solver/drift_projection.hpp; HasDriftProjection). A law
///       that corrects its drift in the velocity solve returns zero or leaves (B5) out. The
///       problem holds the point's final block W, gap, restitution_shift and time step; its b is
///       that of a zero relative velocity (the solve is over) and is not meant to be read.
template <class L>
concept BondingLaw = ContactLaw<L> &&
    requires(const L& law, typename L::point_state& s, const velocity2& u, contact_status status, double x) {
  { law.make_bond_point(x) } -> std::same_as<typename L::point_state>;
  { L::is_bonded(s) } -> std::same_as<bool>;
  { law.advance(s, u, u, status, x, x) } -> std::same_as<bool>;
  { L::plastic_displacement(s) } -> std::same_as<velocity2>;
};

/// Whether a BondingLaw provides the optional requirement (B5).
template <class L>
concept HasDriftProjection = BondingLaw<L> &&
    requires(const L& law, const local_problem& p, const typename L::point_state& s) {
  { law.drift_to_project(p, s) } -> std::same_as<velocity2>;
};

/// Whether L provides the optional requirement (7) of ContactLaw.
template <class L>
concept HasPointStateFactory = requires(const L& law, pair_kind kind) {
  { law.make_point_state(kind) } -> std::same_as<typename L::point_state>;
};

}  // namespace cdbcm::laws

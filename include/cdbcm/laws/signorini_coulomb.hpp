#pragma once
// Frictional contact: Signorini + Coulomb on the restitution-weighted velocity.
//
//   w = u+ + E u-        (E u- from the restitution rule; zero for the default e = 0)
//   0 <= R_n _|_ w~_n >= 0,  |R_t| <= mu R_n,  sliding opposes w_t.
// If the point closes and sticks, u+ = -E u-: the classical restitution coefficients.
//
// Which points take part, and what happens at a positive gap g_m (at the intermediate
// configuration), is the gap rule:
//  - gap_rule::velocity (LMGC90's RST_CLB): active iff g_m <= 0, and w~ = w. An approaching
//    point is caught one step late, after penetrating by up to (1 - theta) h |u_n|.
//  - gap_rule::predictive (default; LMGC90's IQS_CLB where restitution is off): every detected
//    point is active; at g_m > 0 the condition is on w~_n = u_n+ + g_m / h. Then the end-of-step
//    gap g_m + theta h u_n+ is >= (1 - theta) g_m, and the next intermediate gap (that plus
//    (1 - theta) h u_n+) is >= 0: an approaching point is caught as it closes and never overlaps
//    (with g_m / (theta h) the end gap would be 0 but the next prediction would overlap). At
//    g_m <= 0 it is the velocity rule, so an overlap is never pushed back (that would inject
//    energy). A point with a restitution shift (E u- != 0) needs the velocity rule to bounce, so
//    such a point still waits for g_m <= 0.

#include <cmath>
#include <cstdint>
#include <string_view>

#include "cdbcm/error.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/coulomb_local_solver.hpp"
#include "cdbcm/laws/local_branch.hpp"
#include "cdbcm/laws/local_factors.hpp"
#include "cdbcm/laws/mergeable_points.hpp"

namespace cdbcm::laws {

/// Which points take part in the sweep and how a positive gap enters (see the file comment).
enum class gap_rule : std::uint8_t {
  predictive,  ///< every detected point; at g_m > 0 the condition is on u_n+ + g_m / h
  velocity,    ///< only points with g_m <= 0, on the velocity alone
};

namespace detail {
inline bool unilateral_active(const local_problem& p, gap_rule rule) {
  if (p.gap <= 0) return true;
  return rule == gap_rule::predictive && p.restitution_shift.n == 0 && p.restitution_shift.t == 0;
}
/// The normal velocity the complementarity acts on, w~_n, minus the part W R.
inline double unilateral_normal_shift(const local_problem& p) {
  return p.gap > 0 ? p.gap / p.time_step : p.restitution_shift.n;
}
}  // namespace detail

/// Signorini + Coulomb on the restitution-weighted velocity \f$ w = u^+ + E u^- \f$:
/// \f[ 0 \le R_n \perp \tilde w_n \ge 0, \qquad |R_t| \le \mu R_n, \qquad
///     |R_t| < \mu R_n \Rightarrow w_t = 0, \qquad |R_t| = \mu R_n \Rightarrow R_t w_t \le 0. \f]
/// The paper's contact law (mu = 0.4); models ContactLaw with the optional requirements (7) to (10).
struct signorini_coulomb {
  /// Requirement (2) of ContactLaw.
  static constexpr std::string_view name = "signorini_coulomb";
  /// The friction coefficient of the point, set from mu or wall_mu when it is detected.
  struct point_state {
    double mu = 0.4;  ///< dimensionless
  };

  double mu = 0.4;  ///< Coulomb friction coefficient between bodies (dimensionless, >= 0); 0.4 in the paper
  /// Friction coefficient against drum and plane walls (dimensionless); negative means "same as mu".
  /// A smooth wall with the particles' own mu lets a thin charge slip on it as a block.
  double wall_mu = -1;
  gap_rule rule = gap_rule::predictive;  ///< activity and positive-gap treatment (see above)

  /// Requirement (7): mu between bodies, wall_mu (if set) against walls.
  point_state make_point_state(pair_kind kind) const {
    return {kind == pair_kind::against_wall && wall_mu >= 0 ? wall_mu : mu};
  }

  /// Requirement (4): by the gap rule.
  bool is_active(const local_problem& p, const point_state&) const {
    return detail::unilateral_active(p, rule);
  }

  /// Requirement (5): the exact 2x2 Coulomb solve (laws/coulomb_local_solver.hpp).
  local_solution solve_local(const local_problem& p, const point_state& s) const {
    return solve_coulomb_local(p.w_tt, p.w_tn, p.w_nn, p.b_t + p.restitution_shift.t,
                               p.b_n + detail::unilateral_normal_shift(p), s.mu);
  }

  /// Requirement (10) (laws/local_factors.hpp): the reciprocals of the solve's divisors and g_m / h.
  local_factors local_factors_of(const local_problem& p, const point_state& s) const {
    return {coulomb_local_factors_of(p.w_tt, p.w_tn, p.w_nn, s.mu), p.gap / p.time_step};
  }

  /// Requirement (10): solve_local with the point's factors `f` (products for quotients).
  local_solution solve_local(const local_problem& p, const point_state& s, const local_factors& f) const {
    const double shift_n = p.gap > 0 ? f.gap_rate : p.restitution_shift.n;
    return solve_coulomb_local(p.w_tt, p.w_tn, p.w_nn, p.b_t + p.restitution_shift.t, p.b_n + shift_n, s.mu,
                               f.coulomb);
  }

  /// Requirement (8): the branch of solve_local's result, with its restitution and gap shifts.
  local_branch branch(const local_problem& p, const point_state& s, contact_status status) const {
    return coulomb_branch(status, {p.restitution_shift.t, detail::unilateral_normal_shift(p)}, s.mu);
  }

  /// Requirement (9) (laws/mergeable_points.hpp): two points with the same mu.
  bool same_local_law(const point_state& a, const point_state& b) const { return a.mu == b.mu; }

  /// Requirement (6): mu >= 0, wall_mu finite.
  void validate() const {
    require_non_negative("contact_law.mu", mu);
    require_finite("contact_law.wall_mu", wall_mu);
  }
};

/// Frictionless unilateral contact (Signorini only): signorini_coulomb with mu = 0, kept as a
/// type of its own so that an experiment can name it in a config struct.
struct frictionless {
  /// Requirement (2) of ContactLaw.
  static constexpr std::string_view name = "frictionless";
  /// No memory.
  struct point_state {};

  gap_rule rule = gap_rule::predictive;  ///< activity and positive-gap treatment

  /// By the gap rule.
  bool is_active(const local_problem& p, const point_state&) const {
    return detail::unilateral_active(p, rule);
  }

  /// Normal impulse only.
  local_solution solve_local(const local_problem& p, const point_state&) const {
    return solve_coulomb_local(p.w_tt, p.w_tn, p.w_nn, p.b_t + p.restitution_shift.t,
                               p.b_n + detail::unilateral_normal_shift(p), 0.0);
  }

  /// Requirement (10): g_m / h only (no friction, so no slide or stick quotient).
  local_factors local_factors_of(const local_problem& p, const point_state&) const {
    return {{}, p.gap / p.time_step};
  }

  /// Requirement (10): solve_local with g_m / h taken from `f`.
  local_solution solve_local(const local_problem& p, const point_state&, const local_factors& f) const {
    const double shift_n = p.gap > 0 ? f.gap_rate : p.restitution_shift.n;
    return solve_coulomb_local(p.w_tt, p.w_tn, p.w_nn, p.b_t + p.restitution_shift.t, p.b_n + shift_n, 0.0);
  }

  /// Requirement (8): as signorini_coulomb's with mu = 0.
  local_branch branch(const local_problem& p, const point_state&, contact_status status) const {
    return coulomb_branch(status, {p.restitution_shift.t, detail::unilateral_normal_shift(p)}, 0.0);
  }

  /// Requirement (9): every frictionless point obeys the same law.
  bool same_local_law(const point_state&, const point_state&) const { return true; }

  /// Nothing to check.
  void validate() const {}
};

static_assert(ContactLaw<signorini_coulomb>);
static_assert(HasPointStateFactory<signorini_coulomb>);
static_assert(ContactLaw<frictionless>);
static_assert(HasLinearBranch<signorini_coulomb>);
static_assert(HasLinearBranch<frictionless>);
static_assert(HasMergeablePoints<signorini_coulomb>);
static_assert(HasMergeablePoints<frictionless>);
static_assert(HasLocalFactors<signorini_coulomb>);
static_assert(HasLocalFactors<frictionless>);

}  // namespace cdbcm::laws

#pragma once
// The Bonded Cell Method contact law: a point of an intact interface between two cells of one
// particle is cohesive and rigid-plastic (laws/cohesive_local_solver.hpp); once its plastic
// displacement reaches the distance threshold it breaks irreversibly and behaves as the
// frictional law Friction from then on (Orozco et al.; Nguyen et al., PRE 2015).
//
// Per point, with l_a = l / 2 its share of the interface length and h the time step:
//   N_c = C_n l_a h,  T_c = beta C_n l_a h                       impulse thresholds
//   bonded points are always active and have no restitution (w = u+);
//   while yielding, Delta += h [(1 - theta) u- + theta u+]       plastic relative displacement
//   break when max(Delta_n, 0)^2 + Delta_t^2 >= epsilon^2         (eps_n^2 + eps_t^2 = eps^2)
// Delta grows only while the point's final status is yielding, which filters the creep a
// finite Gauss-Seidel solve would otherwise accumulate at sticking bonds.

#include <cmath>
#include <cstdint>
#include <string_view>

#include "cdbcm/error.hpp"
#include "cdbcm/laws/cohesive_local_solver.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/local_branch.hpp"
#include "cdbcm/laws/local_factors.hpp"
#include "cdbcm/laws/mergeable_points.hpp"
#include "cdbcm/laws/signorini_coulomb.hpp"

namespace cdbcm::laws {

/// Where an intact point's drift correction acts.
enum class drift_stage : std::uint8_t {
  /// After the step, by moving the cells' positions (BondingLaw (B5), solver/drift_projection.hpp):
  /// velocities, yielding and breakage see only the loads. The default.
  position,
  /// In the velocity solve, limited to the largest fraction that keeps a sticking point inside
  /// its envelope; the load alone decides whether the point itself yields, but a neighbour's
  /// correction still loads it.
  envelope,
  /// In the velocity solve in full (the behaviour before 2026-12): the correction's target velocity
  /// acts as a load, and bonds yield and break with nothing outside asking for it.
  velocity,
};

/// The Bonded Cell Method's cohesive interface law (models BondingLaw). An intact point of an
/// interface of length l carries l/2 of it and is rigid-plastic: it sticks while its impulse lies
/// inside the envelope
/// \f[ -C_n \tfrac{l}{2} h \le R_n, \qquad |R_t| \le \max\!\big(0,\ \beta C_n \tfrac{l}{2} h + \mu R_n\big)
/// \f] (Mohr-Coulomb; the capped envelope drops the \f$\mu R_n\f$ term), yields on it while the plastic
/// displacement \f$\Delta\f$ accumulates, and breaks for good once
/// \f$ \sqrt{\max(\Delta_n, 0)^2 + \Delta_t^2} \ge \epsilon \f$. Broken and never-bonded points follow
/// the Friction law (Signorini-Coulomb with mu by default).
template <ContactLaw Friction = signorini_coulomb>
struct bonded_cell {
  /// Requirement (2) of ContactLaw.
  static constexpr std::string_view name = "bonded_cell";

  /// Per-point memory: intact or not, the share of the interface, the plastic displacement.
  struct point_state {
    bool bonded = false;                        ///< intact cohesive point
    double length = 0;                          ///< l_a, the interface length this point carries (m)
    double delta_t = 0;                         ///< plastic tangential displacement (m)
    double delta_n = 0;                         ///< plastic normal opening (m)
    typename Friction::point_state friction{};  ///< state of the law that takes over after breaking
  };

  double c_n = 1e6;       ///< normal (tensile) stress threshold C_n (Pa), >= 0
  double beta = 1.0;      ///< C_t / C_n, ratio of the shear to the tensile threshold, >= 0
  double epsilon = 1e-6;  ///< distance threshold (m), > 0
  double mu = 0.4;        ///< friction coefficient in the Mohr-Coulomb envelope of intact points, >= 0
  cohesive_envelope envelope = cohesive_envelope::mohr_coulomb;  ///< shape of the shear threshold
  /// Fraction in [0, 1] of an intact point's positional drift (geometric relative displacement
  /// minus the plastic one) corrected in each step. Velocity-level constraints solved to a finite
  /// tolerance let bonded cells creep apart or into each other by many epsilon over a run; this
  /// pulls them back without touching Delta (docs/decisions.md).
  double drift_correction = 0.2;
  /// Drift (in units of epsilon) left alone: only the part beyond it is corrected. >= 0.
  double drift_band = 0.1;
  /// Where the correction acts (drift_stage; docs/decisions.md, "Drift correction of intact bonds").
  drift_stage drift_at = drift_stage::position;
  Friction friction{};  ///< law of broken and never-bonded points

  /// State of a point detected by the narrow phase: never bonded.
  point_state make_point_state(pair_kind kind) const {
    point_state s;
    if constexpr (HasPointStateFactory<Friction>) s.friction = friction.make_point_state(kind);
    return s;
  }

  /// State of one end of an intact interface of length `interface_length` (m): it carries half.
  point_state make_bond_point(double interface_length) const {
    point_state s = make_point_state(pair_kind::between_bodies);
    s.bonded = true;
    s.length = 0.5 * interface_length;
    return s;
  }

  /// BondingLaw (B2): whether the point is still intact.
  static bool is_bonded(const point_state& s) { return s.bonded; }
  /// BondingLaw (B4): the plastic displacement (Delta_t, Delta_n) (m).
  static velocity2 plastic_displacement(const point_state& s) { return {s.delta_t, s.delta_n}; }

  /// Intact points always take part in the sweep; the others when the friction law says so.
  bool is_active(const local_problem& p, const point_state& s) const {
    return s.bonded || friction.is_active(p, s.friction);
  }

  /// The exact local solution: the cohesive rigid-plastic solve for an intact point (with the
  /// drift correction beyond the dead band, limited to the envelope by default), the friction
  /// law's otherwise.
  local_solution solve_local(const local_problem& p, const point_state& s) const {
    if (!s.bonded) return friction.solve_local(p, s.friction);
    const double n_c = c_n * s.length * p.time_step;
    const shear_envelope shear = make_shear_envelope(envelope, n_c, beta * n_c, mu);
    if (drift_at == drift_stage::velocity) {
      const velocity2 c = drift_offset(p);
      return solve_cohesive_local(p.w_tt, p.w_tn, p.w_nn, p.b_t + c.t, p.b_n + c.n, n_c, shear);
    }
    // The load alone decides: a point that yields without the correction yields with none of it.
    const local_solution plain = solve_cohesive_local(p.w_tt, p.w_tn, p.w_nn, p.b_t, p.b_n, n_c, shear);
    if (plain.status != contact_status::stick || drift_at == drift_stage::position) return plain;
    const velocity2 c = drift_offset(p);
    const impulse2 d = correction_impulse(p, c);
    const double lambda = admissible_fraction(plain.r, d, n_c, shear);
    return {{plain.r.t + lambda * d.t, plain.r.n + lambda * d.n}, contact_status::stick};
  }

  /// Requirement (10) of ContactLaw (laws/local_factors.hpp): the friction law's factors. An intact
  /// point's cohesive solve does not use them.
  local_factors local_factors_of(const local_problem& p,
                                 const point_state& s) const requires HasLocalFactors<Friction> {
    return friction.local_factors_of(p, s.friction);
  }

  /// Requirement (10): solve_local with the friction law's factors `f` for a point that is not
  /// intact; an intact one takes the cohesive solve as without them.
  local_solution solve_local(const local_problem& p, const point_state& s,
                             const local_factors& f) const requires HasLocalFactors<Friction> {
    if (!s.bonded) return friction.solve_local(p, s.friction, f);
    return solve_local(p, s);
  }

  /// Requirement (8) of ContactLaw: an intact point that sticks is rigid (w + c = 0, c the part of
  /// its drift offset that solve_local applies); one at a threshold is held; the others are the
  /// friction law's.
  local_branch branch(const local_problem& p, const point_state& s,
                      contact_status status) const requires HasLinearBranch<Friction> {
    if (!s.bonded) return friction.branch(p, s.friction, status);
    if (status != contact_status::stick) return {branch_kind::hold, {}, {}};
    if (drift_at == drift_stage::position) return {branch_kind::stick, {}, {}};
    const velocity2 c = drift_offset(p);
    if (drift_at == drift_stage::velocity) return {branch_kind::stick, c, {}};
    const double n_c = c_n * s.length * p.time_step;
    const shear_envelope shear = make_shear_envelope(envelope, n_c, beta * n_c, mu);
    const impulse2 plain = stick_impulse(p, {0, 0});
    const double lambda = admissible_fraction(plain, correction_impulse(p, c), n_c, shear);
    return {branch_kind::stick, {lambda * c.t, lambda * c.n}, {}};
  }

  /// Requirement (9) (laws/mergeable_points.hpp): two points that are not intact and whose
  /// friction-law states agree; an intact point's thresholds are its own.
  bool same_local_law(const point_state& a,
                      const point_state& b) const requires HasMergeablePoints<Friction> {
    return !a.bonded && !b.bonded && friction.same_local_law(a.friction, b.friction);
  }

  /// End-of-step update of an intact point from its relative velocities at the start and the end
  /// of the step and its final status. Returns true if the point broke in this step.
  bool advance(point_state& s, const velocity2& u_minus, const velocity2& u_plus, contact_status status,
               double h, double theta) const {
    if (!s.bonded || status != contact_status::yielding) return false;
    s.delta_t += h * ((1 - theta) * u_minus.t + theta * u_plus.t);
    s.delta_n += h * ((1 - theta) * u_minus.n + theta * u_plus.n);
    const double opening = std::max(s.delta_n, 0.0);
    if (opening * opening + s.delta_t * s.delta_t >= epsilon * epsilon) {
      s.bonded = false;
      return true;
    }
    return false;
  }

  /// BondingLaw (B5): the relative displacement (t, n) (m) the simulator gives an intact sticking
  /// point after the step by moving the cells (drift_stage::position): the correction's share of
  /// the excess drift, -drift_offset theta h. Zero with the other stages and for other points.
  velocity2 drift_to_project(const local_problem& p, const point_state& s) const {
    if (!s.bonded || drift_at != drift_stage::position) return {0, 0};
    const velocity2 c = drift_offset(p);
    return {-c.t * p.theta_h, -c.n * p.theta_h};
  }

  /// The velocity an intact point adds to W R + b (m/s). While sticking the target is
  /// w = u+ + k (excess drift) / (theta h) = 0, the excess being the part of the drift beyond the
  /// dead band: small drifts, which the finite solve leaves anyway, are not chased, and the drift
  /// stays bounded by about drift_band epsilon.
  velocity2 drift_offset(const local_problem& p) const {
    const double band = drift_band * epsilon;
    const auto excess = [&](double drift_velocity) {
      const double d = drift_velocity * p.theta_h;
      const double beyond = std::max(std::abs(d) - band, 0.0);
      return drift_correction * std::copysign(beyond, d) / p.theta_h;
    };
    return {excess(p.restitution_shift.t), excess(p.restitution_shift.n)};
  }

  /// The sticking impulse R = -W^-1 (b + c) of the local problem p with offset c (N s).
  static impulse2 stick_impulse(const local_problem& p, const velocity2& c) {
    const double det = p.w_tt * p.w_nn - p.w_tn * p.w_tn;
    const double bt = p.b_t + c.t, bn = p.b_n + c.n;
    return {-(p.w_nn * bt - p.w_tn * bn) / det, -(p.w_tt * bn - p.w_tn * bt) / det};
  }

  /// The change -W^-1 c of the sticking impulse that the full drift offset c asks for (N s).
  static impulse2 correction_impulse(const local_problem& p, const velocity2& c) {
    const double det = p.w_tt * p.w_nn - p.w_tn * p.w_tn;
    return {-(p.w_nn * c.t - p.w_tn * c.n) / det, -(p.w_tt * c.n - p.w_tn * c.t) / det};
  }

  /// The largest lambda in [0, 1] for which r + lambda d stays in the envelope R_n >= -N_c,
  /// |R_t| <= c + s R_n, given r inside it. Each condition is affine in lambda, g(0) + lambda g',
  /// and limits lambda to g(0) / (-g') where g' < 0; the result is continuous in r and d, so no
  /// decision hangs on the sign of a cancelling expression. A point whose r lies on the envelope's
  /// tensile tail (zero shear capacity, R_t = 0) gets no correction.
  static double admissible_fraction(const impulse2& r, const impulse2& d, double n_c,
                                    const shear_envelope& shear) {
    double lambda = 1.0;
    const auto limit = [&](double g0, double g1) {
      if (g1 < 0) lambda = std::min(lambda, std::max(g0, 0.0) / -g1);
    };
    limit(r.n + n_c, d.n);
    limit(shear.cohesion + shear.slope * r.n - r.t, shear.slope * d.n - d.t);
    limit(shear.cohesion + shear.slope * r.n + r.t, shear.slope * d.n + d.t);
    return std::max(lambda, 0.0);
  }

  /// Throws input_error naming the field (contact_law.c_n, ...) for a parameter out of range.
  void validate() const {
    require_non_negative("contact_law.c_n", c_n);
    require_non_negative("contact_law.beta", beta);
    require_positive("contact_law.epsilon", epsilon);
    require_non_negative("contact_law.mu", mu);
    require_in_range("contact_law.drift_correction", drift_correction, 0.0, 1.0);
    require_non_negative("contact_law.drift_band", drift_band);
    friction.validate();
  }
};

static_assert(ContactLaw<bonded_cell<>>);
static_assert(HasPointStateFactory<bonded_cell<>>);
static_assert(BondingLaw<bonded_cell<>>);
static_assert(HasLinearBranch<bonded_cell<>>);
static_assert(HasMergeablePoints<bonded_cell<>>);
static_assert(HasLocalFactors<bonded_cell<>>);

}  // namespace cdbcm::laws

#pragma once
// Exact solution of the 2D Signorini-Coulomb local problem by enumeration of its cases,
// the building block of every frictional law (and of the shifted cohesive variants).
//
// Find R = (R_t, R_n) and w = W R + b with
//   0 <= R_n  _|_  w_n >= 0,   |R_t| <= mu R_n,
//   |R_t| < mu R_n  =>  w_t = 0,   |R_t| = mu R_n > 0  =>  w_t R_t <= 0.
// Cases, first valid wins (docs/theory.md, "Local solver"):
//   open   b_n >= 0                         -> R = 0
//   stick  R = -W^-1 b inside the cone
//   slide  R_t = s mu R_n with w_n = 0      -> R_n = -b_n / (W_nn + s mu W_tn), checked for
//          R_n >= 0 and s w_t <= 0, first with s = sign of the stick candidate, then -s.
// With W symmetric positive definite and b_n < 0 one of these always holds; a projected
// fixed-point iteration remains as a guard for ill-posed data (e.g. a huge mu W_tn coupling).

#include <algorithm>
#include <cmath>

#include "cdbcm/laws/local_problem.hpp"

namespace cdbcm::laws {

/// Projection of (x_t, x_n) on the cone |x_t| <= mu x_n.
inline impulse2 project_on_coulomb_cone(impulse2 x, double mu) {
  const double abs_t = std::abs(x.t);
  if (x.n >= 0 && abs_t <= mu * x.n) return x;  // inside
  if (mu * abs_t <= -x.n) return {0, 0};        // inside the polar cone
  const double n = (mu * abs_t + x.n) / (1 + mu * mu);
  return {std::copysign(mu * n, x.t), n};
}

/// Solves the local Signorini-Coulomb problem w = W R + b for the velocity (b_t, b_n) the
/// complementarity acts on (restitution already added by the caller).
inline local_solution solve_coulomb_local(double w_tt, double w_tn, double w_nn, double b_t, double b_n,
                                          double mu) {
  if (b_n >= 0) return {{0, 0}, contact_status::open};
  if (mu <= 0) return {{0, -b_n / w_nn}, contact_status::slide_positive};

  const double det = w_tt * w_nn - w_tn * w_tn;
  const double stick_t = -(w_nn * b_t - w_tn * b_n) / det;
  const double stick_n = -(w_tt * b_n - w_tn * b_t) / det;
  if (stick_n >= 0 && std::abs(stick_t) <= mu * stick_n) return {{stick_t, stick_n}, contact_status::stick};

  const double first = stick_t >= 0 ? 1.0 : -1.0;
  for (const double s : {first, -first}) {
    const double denom = w_nn + s * mu * w_tn;
    if (!(denom > 0)) continue;
    const double r_n = -b_n / denom;
    if (r_n < 0) continue;
    const double r_t = s * mu * r_n;
    const double w_t = w_tt * r_t + w_tn * r_n + b_t;
    if (s * w_t <= 0)
      return {{r_t, r_n}, s > 0 ? contact_status::slide_positive : contact_status::slide_negative};
  }

  // Guard: projected fixed point R <- proj_K(R - rho (W R + b)) with rho = 1 / max eigenvalue.
  const double trace = w_tt + w_nn;
  const double rho = 1.0 / (0.5 * trace + std::sqrt(0.25 * (w_tt - w_nn) * (w_tt - w_nn) + w_tn * w_tn));
  impulse2 r{0, -b_n / w_nn};
  for (int k = 0; k < 200; ++k) {
    const double u_t = w_tt * r.t + w_tn * r.n + b_t;
    const double u_n = w_tn * r.t + w_nn * r.n + b_n;
    // De Saxce's modified velocity makes the fixed point the Coulomb solution.
    r = project_on_coulomb_cone({r.t - rho * u_t, r.n - rho * (u_n + mu * std::abs(u_t))}, mu);
  }
  const contact_status status = r.n <= 0                                 ? contact_status::open
                                : std::abs(r.t) < mu * r.n * (1 - 1e-12) ? contact_status::stick
                                : r.t > 0                                ? contact_status::slide_positive
                                                                         : contact_status::slide_negative;
  return {r, status};
}

/// The reciprocals of the three denominators of solve_coulomb_local for one block W and one
/// mu: a solver that visits the same contact many times with the same W (the Delassus-level
/// NLGS) divides once per contact instead of three times per visit. Divisions are the longest
/// latency on a visit's dependency chain: without them the solve of the 2-contact FC2D
/// problem FC2D_SliderCrankLagrangian00001 took 6.0 instead of 7.1 us.
struct coulomb_local_factors {
  double inv_det = 0;             ///< 1 / (W_tt W_nn - W_tn^2)
  double inv_slide_positive = 0;  ///< 1 / (W_nn + mu W_tn), used only if that is > 0
  double inv_slide_negative = 0;  ///< 1 / (W_nn - mu W_tn), used only if that is > 0
};

/// Factors of the block (w_tt, w_tn, w_nn) with coefficient mu (W symmetric positive definite).
inline coulomb_local_factors coulomb_local_factors_of(double w_tt, double w_tn, double w_nn, double mu) {
  return {1.0 / (w_tt * w_nn - w_tn * w_tn), 1.0 / (w_nn + mu * w_tn), 1.0 / (w_nn - mu * w_tn)};
}

/// solve_coulomb_local with the divisions of the open, stick and slide cases replaced by
/// products with precomputed reciprocals: the same cases in the same order, the same result
/// up to the rounding of a product instead of a quotient (a few ulps). The guard case and
/// mu = 0 go to solve_coulomb_local itself.
inline local_solution solve_coulomb_local(double w_tt, double w_tn, double w_nn, double b_t, double b_n,
                                          double mu, const coulomb_local_factors& f) {
  if (b_n >= 0) return {{0, 0}, contact_status::open};
  if (mu <= 0) return solve_coulomb_local(w_tt, w_tn, w_nn, b_t, b_n, mu);

  const double stick_t = -(w_nn * b_t - w_tn * b_n) * f.inv_det;
  const double stick_n = -(w_tt * b_n - w_tn * b_t) * f.inv_det;
  if (stick_n >= 0 && std::abs(stick_t) <= mu * stick_n) return {{stick_t, stick_n}, contact_status::stick};

  const double first = stick_t >= 0 ? 1.0 : -1.0;
  for (const double s : {first, -first}) {
    const double denom = w_nn + s * mu * w_tn;
    if (!(denom > 0)) continue;
    const double r_n = -b_n * (s > 0 ? f.inv_slide_positive : f.inv_slide_negative);
    if (r_n < 0) continue;
    const double r_t = s * mu * r_n;
    const double w_t = w_tt * r_t + w_tn * r_n + b_t;
    if (s * w_t <= 0)
      return {{r_t, r_n}, s > 0 ? contact_status::slide_positive : contact_status::slide_negative};
  }
  return solve_coulomb_local(w_tt, w_tn, w_nn, b_t, b_n, mu);  // ill-posed data: the guard
}

}  // namespace cdbcm::laws

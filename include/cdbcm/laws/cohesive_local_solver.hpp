#pragma once
// Exact solution of the 2D local problem of a cohesive, rigid-plastic bonded point (the Bonded
// Cell Method interface), by enumeration of its cases.
//
// Unknowns R = (R_t, R_n) and w = W R + b. With the impulse thresholds N_c (tension) and T_c
// (cohesion in shear), both >= 0, the admissible set and the flow rule are (docs/theory.md,
// "Cohesive interface"):
//   R_n >= -N_c,   (R_n + N_c) _|_ w_n >= 0                 opening only at the tensile threshold
//   |R_t| <= T(R_n)                                          shear capacity, by variant:
//      mohr_coulomb   T = max(0, T_c + mu R_n)               cohesion plus friction (default)
//      shifted_cone   T = (T_c / N_c) (R_n + N_c)            a Coulomb cone of slope T_c/N_c with its
//                                                            apex at the tensile limit (LMGC90's
//                                                            IQS_MOHR_DS_CLB)
//      box            T = T_c                                Tresca, independent of R_n
//   |R_t| < T  =>  w_t = 0 ;   |R_t| = T > 0  =>  w_t R_t <= 0.
// Compression is carried without limit. Below the thresholds the point is rigid (stick); at a
// threshold it flows plastically (status yielding).
//
// All three envelopes are T = max(0, c + s R_n) over R_n >= -N_c with (c, s) = (T_c, mu),
// (T_c, T_c/N_c) and (T_c, 0), so one enumeration serves them:
//   stick  R = -W^-1 b, admissible;
//   slide  R_t = sigma (c + s R_n) with w_n = 0, for sigma = sign of the stick candidate, then -sigma;
//   free   R_t = 0, w_n = 0 where the capacity is zero (tension below -c/s);
//   open   R_n = -N_c and R_t the stick value in t clamped to the capacity T(-N_c).

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "cdbcm/laws/local_problem.hpp"

namespace cdbcm::laws {

enum class cohesive_envelope : std::uint8_t { mohr_coulomb, shifted_cone, box };

/// Shear capacity intercept and slope (c, s) of an envelope: T(R_n) = max(0, c + s R_n).
struct shear_envelope {
  double cohesion = 0;  ///< c (N s/m)
  double slope = 0;     ///< s (dimensionless)
  /// Shear capacity T(r_n) (N s/m) at normal impulse r_n.
  double capacity(double r_n) const { return std::max(0.0, cohesion + slope * r_n); }
};

inline shear_envelope make_shear_envelope(cohesive_envelope kind, double tension_threshold,
                                          double shear_threshold, double mu) {
  switch (kind) {
    case cohesive_envelope::shifted_cone:
      return {shear_threshold, tension_threshold > 0 ? shear_threshold / tension_threshold : 0.0};
    case cohesive_envelope::box:
      return {shear_threshold, 0.0};
    default:
      return {shear_threshold, mu};
  }
}

/// Solves the cohesive local problem w = W R + b for impulse thresholds N_c = tension_threshold
/// and the shear envelope `shear`.
inline local_solution solve_cohesive_local(double w_tt, double w_tn, double w_nn, double b_t, double b_n,
                                           double tension_threshold, const shear_envelope& shear) {
  const double n_c = tension_threshold;
  auto admissible = [&](double r_t, double r_n) {
    const double scale = std::abs(r_n) + std::abs(r_t) + n_c + shear.cohesion;
    return r_n >= -n_c - 1e-14 * scale && std::abs(r_t) <= shear.capacity(r_n) + 1e-14 * scale;
  };

  // Stick: the point stays rigid.
  const double det = w_tt * w_nn - w_tn * w_tn;
  const double stick_t = -(w_nn * b_t - w_tn * b_n) / det;
  const double stick_n = -(w_tt * b_n - w_tn * b_t) / det;
  if (admissible(stick_t, stick_n)) return {{stick_t, stick_n}, contact_status::stick};

  // Slide on the envelope with w_n = 0 and R_n above the tensile limit.
  const double first = stick_t >= 0 ? 1.0 : -1.0;
  for (const double sigma : {first, -first}) {
    const double denom = w_nn + sigma * shear.slope * w_tn;
    if (!(denom > 0)) continue;
    const double r_n = -(b_n + sigma * shear.cohesion * w_tn) / denom;
    if (r_n < -n_c || shear.cohesion + shear.slope * r_n < 0) continue;
    const double r_t = sigma * (shear.cohesion + shear.slope * r_n);
    const double w_t = w_tt * r_t + w_tn * r_n + b_t;
    if (sigma * w_t <= 0) return {{r_t, r_n}, contact_status::yielding};
  }

  // Tension beyond the reach of the shear envelope (Mohr-Coulomb with N_c > T_c / mu): no shear
  // capacity, w_n = 0 with R_t = 0.
  {
    const double r_n = -b_n / w_nn;
    if (r_n >= -n_c && shear.cohesion + shear.slope * r_n <= 0) return {{0.0, r_n}, contact_status::yielding};
  }

  // Open at the tensile threshold, the tangential impulse limited by the capacity there.
  {
    const double r_n = -n_c;
    const double cap = shear.capacity(r_n);
    const double r_t = std::clamp(-(b_t + w_tn * r_n) / w_tt, -cap, cap);
    const double w_n = w_tn * r_t + w_nn * r_n + b_n;
    if (w_n >= 0) return {{r_t, r_n}, contact_status::yielding};
  }

  // Guard for ill-posed data: projected fixed point on the admissible set, with the normal
  // velocity condition enforced through the projection of R_n onto [-N_c, inf).
  const double trace = w_tt + w_nn;
  const double rho = 1.0 / (0.5 * trace + std::sqrt(0.25 * (w_tt - w_nn) * (w_tt - w_nn) + w_tn * w_tn));
  impulse2 r{0, std::max(-n_c, -b_n / w_nn)};
  for (int k = 0; k < 500; ++k) {
    const double u_t = w_tt * r.t + w_tn * r.n + b_t;
    const double u_n = w_tn * r.t + w_nn * r.n + b_n;
    r.n = std::max(-n_c, r.n - rho * (u_n + shear.slope * std::abs(u_t)));
    const double cap = shear.capacity(r.n);
    r.t = std::clamp(r.t - rho * u_t, -cap, cap);
  }
  return {r, contact_status::yielding};
}

}  // namespace cdbcm::laws

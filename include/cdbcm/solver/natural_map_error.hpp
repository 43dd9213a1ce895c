#pragma once
// Natural-map residual of the frictional contact problem u = W r + q (physics.md 4.7,
// "Siconos error"; De Saxce's bipotential formulation):
//     u~_c = (u_t, u_n + mu_c |u_t|)                  modified velocity
//     e_c  = r_c - proj_{K_c}(r_c - u~_c),  K_c = { r_n >= 0, |r_t| <= mu_c r_n }
//     error = sqrt(sum_c |e_c|^2) / |q|,  or undivided when |q| <= 2.2e-16
// e = 0 exactly at a solution (r in K, u~ in the dual cone, r . u~ = 0), and the measure
// needs no solver state, so a test can judge any r without a reference answer.
// Components are (t, n), as in solver/delassus.hpp.

#include <cmath>
#include <span>
#include <vector>

#include "cdbcm/laws/local_problem.hpp"
#include "cdbcm/solver/delassus.hpp"

namespace cdbcm::solver {

/// Below this |q| the error is absolute: a packing at rest has |q| ~ 1e-18 and r ~ 0, where a
/// relative measure would only amplify round-off. The value is the one of the FC2D suite.
inline constexpr double natural_map_absolute_below = 2.2e-16;

/// The natural-map residual of an FC2D solution: with the De Saxce velocity
/// \f$ \tilde u_c = (u_t, u_n + \mu_c |u_t|) \f$ of \f$ u = W r + q \f$,
/// \f[ e_c = r_c - \mathrm{proj}_{K_c}(r_c - \tilde u_c), \qquad
///     \text{error} = \sqrt{\textstyle\sum_c |e_c|^2} / |q| \f]
/// (undivided when \f$|q| \le 2.2\times 10^{-16}\f$), \f$K_c\f$ being the Coulomb cone.
struct natural_map_residual {
  double absolute = 0;  ///< sqrt(sum_c |e_c|^2) (N s/m)
  double q_norm = 0;    ///< |q| (m/s)
  /// The accepted measure: absolute / |q|, or absolute itself when |q| <= 2.2e-16.
  double error() const { return q_norm > natural_map_absolute_below ? absolute / q_norm : absolute; }
};

namespace detail {
/// Projection on |x_t| <= mu x_n. Written here rather than reused because the polar-cone test
/// must come first for mu = 0 (with mu = 0 and x_t = 0, "inside" would also accept x_n < 0).
inline laws::impulse2 project_on_cone(laws::impulse2 x, double mu) {
  const double abs_t = std::abs(x.t);
  if (mu * abs_t <= -x.n) return {0, 0};  // polar cone, including x_n < 0 when mu = 0
  if (abs_t <= mu * x.n) return x;        // inside
  const double n = (mu * abs_t + x.n) / (1 + mu * mu);
  return {std::copysign(mu * n, x.t), n};
}
}  // namespace detail

/// |e_c|^2 of one contact for impulse r and velocity u (u = W r + q already evaluated).
inline double natural_map_squared(const laws::impulse2& r, const laws::velocity2& u, double mu) {
  const laws::impulse2 x{r.t - u.t, r.n - (u.n + mu * std::abs(u.t))};
  const laws::impulse2 p = detail::project_on_cone(x, mu);
  const double et = r.t - p.t, en = r.n - p.n;
  return et * et + en * en;
}

/// Residual from r and u = W r + q already evaluated (no allocation).
inline natural_map_residual natural_map(std::span<const laws::impulse2> r, std::span<const laws::velocity2> u,
                                        std::span<const double> mu, double q_norm) {
  double sum = 0;
  for (std::size_t c = 0; c < r.size(); ++c) sum += natural_map_squared(r[c], u[c], mu[c]);
  return {std::sqrt(sum), q_norm};
}

/// |q| of a problem, the reference scale of the relative error.
inline double velocity_norm(std::span<const laws::velocity2> q) {
  double s = 0;
  for (const auto& v : q) s += v.t * v.t + v.n * v.n;
  return std::sqrt(s);
}

/// Residual of impulses r for a whole problem; evaluates u = W r + q into scratch (resized).
inline natural_map_residual natural_map(const delassus_problem& p, std::span<const laws::impulse2> r,
                                        std::vector<laws::velocity2>& scratch) {
  if (r.size() != p.contacts())
    throw input_error("natural_map.r", "has " + std::to_string(r.size()) + " contacts, the problem has " +
                                           std::to_string(p.contacts()));
  scratch.resize(p.contacts());
  p.W.multiply_add(r, p.q, scratch);
  return natural_map(r, scratch, p.mu, velocity_norm(p.q));
}

/// The accepted natural-map error of impulses r for problem p (allocates its own scratch).
inline double natural_map_error(const delassus_problem& p, std::span<const laws::impulse2> r) {
  std::vector<laws::velocity2> u;
  return natural_map(p, r, u).error();
}

}  // namespace cdbcm::solver

#include "cdbcm/laws/cohesive_local_solver.hpp"

#include <doctest/doctest.h>

#include "cdbcm/laws/coulomb_local_solver.hpp"
#include "cdbcm/random.hpp"

using namespace cdbcm::laws;

namespace {
// Checks the cohesive rigid-plastic conditions on (R, w = W R + b) to round-off relative tolerances.
void check_cohesive(double w_tt, double w_tn, double w_nn, double b_t, double b_n, double n_c,
                    const shear_envelope& shear, const local_solution& s) {
  const double v_scale = std::abs(b_t) + std::abs(b_n) + w_nn * n_c + w_tt * shear.cohesion;
  const double r_scale = v_scale / std::min(w_tt, w_nn);
  const double u_t = w_tt * s.r.t + w_tn * s.r.n + b_t;
  const double u_n = w_tn * s.r.t + w_nn * s.r.n + b_n;
  CHECK(s.r.n >= -n_c - 1e-12 * r_scale);                            // tension never beyond the threshold
  CHECK(u_n >= -1e-10 * v_scale);                                    // no interpenetration velocity
  CHECK(std::abs((s.r.n + n_c) * u_n) <= 1e-9 * r_scale * v_scale);  // opens only at the threshold
  const double cap = shear.capacity(s.r.n);
  CHECK(std::abs(s.r.t) <= cap + 1e-12 * r_scale);
  if (std::abs(s.r.t) < cap * (1 - 1e-9)) {
    CHECK(std::abs(u_t) <= 1e-9 * v_scale);  // below the shear capacity: no slip
  } else if (cap > 0) {
    CHECK(s.r.t * u_t <= 1e-9 * r_scale * v_scale);  // at the capacity: slip opposes the impulse
  }
  const bool inside = s.r.n > -n_c * (1 - 1e-9) && std::abs(s.r.t) < cap * (1 - 1e-9);
  if (inside) CHECK(s.status == contact_status::stick);
}
}  // namespace

TEST_SUITE("laws/cohesive_local_solver") {
  TEST_CASE("a pull below the tensile threshold is carried rigidly, above it the point opens at -N_c") {
    // Diagonal block: the stick impulse is -b / W.
    const shear_envelope shear{1.0, 0.4};
    const auto below = solve_cohesive_local(1, 0, 2, 0, 1.0, 1.0, shear);  // needs R_n = -0.5 > -1
    CHECK(below.status == contact_status::stick);
    CHECK(below.r.n == doctest::Approx(-0.5));
    const auto above = solve_cohesive_local(1, 0, 2, 0, 4.0, 1.0, shear);  // would need -2 < -1
    CHECK(above.status == contact_status::yielding);
    CHECK(above.r.n == doctest::Approx(-1.0));
    CHECK(2 * above.r.n + 4.0 > 0);  // and it separates
  }

  TEST_CASE(
      "shear capacity: T_c + mu P for Mohr-Coulomb, beta (P + N_c) for the shifted cone, T_c for the box") {
    const double n_c = 1.0, t_c = 1.0, mu = 0.4, p = 2.0;
    // Compression P imposed through b_n, large tangential drive: the point slides at the capacity.
    for (const auto kind :
         {cohesive_envelope::mohr_coulomb, cohesive_envelope::shifted_cone, cohesive_envelope::box}) {
      CAPTURE(static_cast<int>(kind));
      const auto shear = make_shear_envelope(kind, n_c, t_c, mu);
      const auto s = solve_cohesive_local(1, 0, 1, -50.0, -p, n_c, shear);
      const double expected = kind == cohesive_envelope::mohr_coulomb   ? t_c + mu * p
                              : kind == cohesive_envelope::shifted_cone ? (t_c / n_c) * (p + n_c)
                                                                        : t_c;
      CHECK(s.status == contact_status::yielding);
      CHECK(s.r.n == doctest::Approx(p));
      CHECK(s.r.t == doctest::Approx(expected));
    }
  }

  TEST_CASE("random SPD blocks: the solution satisfies the cohesive rigid-plastic law for every envelope") {
    cdbcm::rng g(7);
    for (int k = 0; k < 30000; ++k) {
      const double a = g.uniform(0.1, 10), c = g.uniform(0.1, 10);
      const double w_tn = g.uniform(-0.9, 0.9) * std::sqrt(a * c);
      const double n_c = g.uniform(0, 2), t_c = g.uniform(0, 2), mu = g.uniform(0, 1);
      const auto kind = static_cast<cohesive_envelope>(g.below(3));
      const auto shear = make_shear_envelope(kind, n_c, t_c, mu);
      const double b_t = g.uniform(-6, 6), b_n = g.uniform(-6, 6);
      check_cohesive(a, w_tn, c, b_t, b_n, n_c, shear,
                     solve_cohesive_local(a, w_tn, c, b_t, b_n, n_c, shear));
    }
  }

  TEST_CASE("without cohesion the Mohr-Coulomb point is a Signorini-Coulomb contact") {
    cdbcm::rng g(9);
    for (int k = 0; k < 5000; ++k) {
      const double a = g.uniform(0.1, 10), c = g.uniform(0.1, 10);
      const double w_tn = g.uniform(-0.9, 0.9) * std::sqrt(a * c);
      // Approaching points only: for b_n >= 0 a strongly coupled block can admit a sticking solution
      // beside the open one, and the Coulomb solver picks the open one by construction.
      const double mu = g.uniform(0.05, 1), b_t = g.uniform(-5, 5), b_n = g.uniform(-5, -1e-3);
      const auto coh = solve_cohesive_local(a, w_tn, c, b_t, b_n, 0.0, shear_envelope{0.0, mu});
      const auto fric = solve_coulomb_local(a, w_tn, c, b_t, b_n, mu);
      CHECK(coh.r.t == doctest::Approx(fric.r.t).epsilon(1e-9).scale(1.0));
      CHECK(coh.r.n == doctest::Approx(fric.r.n).epsilon(1e-9).scale(1.0));
    }
  }
}

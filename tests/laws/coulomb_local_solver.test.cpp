#include "cdbcm/laws/coulomb_local_solver.hpp"

#include <doctest/doctest.h>

#include "cdbcm/random.hpp"

using namespace cdbcm::laws;

namespace {
// Checks the Signorini-Coulomb conditions on (R, w = W R + b) to a relative tolerance.
void check_coulomb(double w_tt, double w_tn, double w_nn, double b_t, double b_n, double mu,
                   const local_solution& s) {
  const double scale = std::abs(b_t) + std::abs(b_n);
  const double tol = 1e-10 * scale;
  const double u_t = w_tt * s.r.t + w_tn * s.r.n + b_t;
  const double u_n = w_tn * s.r.t + w_nn * s.r.n + b_n;
  const double r_scale = (std::abs(s.r.t) + std::abs(s.r.n) + scale / w_nn);
  CHECK(s.r.n >= -1e-14 * r_scale);
  CHECK(u_n >= -tol);
  CHECK(std::abs(s.r.n * u_n) <= 1e-10 * r_scale * scale);
  CHECK(std::abs(s.r.t) <= mu * s.r.n + 1e-12 * r_scale);
  if (std::abs(s.r.t) < mu * s.r.n * (1 - 1e-9)) {
    CHECK(std::abs(u_t) <= tol);  // sticking: no slip
  } else if (s.r.n > 0) {
    CHECK(s.r.t * u_t <= tol * r_scale);  // sliding opposes the slip
  }
}
}  // namespace

TEST_SUITE("laws/coulomb_local_solver") {
  TEST_CASE("separating velocity gives no impulse") {
    const auto s = solve_coulomb_local(2, 0.1, 1, 0.3, 0.5, 0.4);
    CHECK(s.r.t == 0);
    CHECK(s.r.n == 0);
    CHECK(s.status == contact_status::open);
  }

  TEST_CASE("normal impact on a diagonal block sticks with R = -b / W") {
    const auto s = solve_coulomb_local(2, 0, 4, 0.0, -2.0, 0.4);
    CHECK(s.status == contact_status::stick);
    CHECK(s.r.n == doctest::Approx(0.5));
    CHECK(s.r.t == doctest::Approx(0.0));
  }

  TEST_CASE("large tangential velocity slides on the cone edge") {
    const auto s = solve_coulomb_local(1, 0, 1, 10.0, -1.0, 0.4);
    CHECK(s.status == contact_status::slide_negative);
    CHECK(s.r.n == doctest::Approx(1.0));
    CHECK(s.r.t == doctest::Approx(-0.4));
  }

  TEST_CASE("random SPD blocks: the solution satisfies Signorini and Coulomb") {
    cdbcm::rng g(42);
    for (int k = 0; k < 20000; ++k) {
      const double a = g.uniform(0.1, 10), c = g.uniform(0.1, 10);
      const double w_tn = g.uniform(-0.95, 0.95) * std::sqrt(a * c);
      const double mu = g.uniform(0, 1.5);
      const double b_t = g.uniform(-5, 5), b_n = g.uniform(-5, 5);
      const auto s = solve_coulomb_local(a, w_tn, c, b_t, b_n, mu);
      check_coulomb(a, w_tn, c, b_t, b_n, mu, s);
    }
  }

  TEST_CASE("with precomputed reciprocals: the same case and the same impulse to rounding") {
    cdbcm::rng g(43);
    int stick = 0, slide = 0;
    for (int k = 0; k < 20000; ++k) {
      const double a = g.uniform(0.1, 10), c = g.uniform(0.1, 10);
      const double w_tn = g.uniform(-0.95, 0.95) * std::sqrt(a * c);
      const double mu = k % 10 == 0 ? 0.0 : g.uniform(0, 1.5);
      const double b_t = g.uniform(-5, 5), b_n = g.uniform(-5, 5);
      const auto plain = solve_coulomb_local(a, w_tn, c, b_t, b_n, mu);
      const auto fast =
          solve_coulomb_local(a, w_tn, c, b_t, b_n, mu, coulomb_local_factors_of(a, w_tn, c, mu));
      const double scale = std::abs(plain.r.t) + std::abs(plain.r.n) + 1e-300;
      CHECK(std::abs(fast.r.t - plain.r.t) <= 1e-13 * scale);
      CHECK(std::abs(fast.r.n - plain.r.n) <= 1e-13 * scale);
      // Only a solution on a case boundary may change case (both cases then give one point).
      if (fast.status != plain.status) CHECK(std::abs(std::abs(plain.r.t) - mu * plain.r.n) <= 1e-12 * scale);
      check_coulomb(a, w_tn, c, b_t, b_n, mu, fast);
      stick += plain.status == contact_status::stick;
      slide +=
          plain.status == contact_status::slide_positive || plain.status == contact_status::slide_negative;
    }
    CHECK(stick > 1000);  // both cases are exercised
    CHECK(slide > 1000);
  }

  TEST_CASE("cone projection") {
    const auto inside = project_on_coulomb_cone({0.1, 1}, 0.5);
    CHECK(inside.t == 0.1);
    const auto polar = project_on_coulomb_cone({0.1, -1}, 0.5);
    CHECK(polar.n == 0);
    const auto edge = project_on_coulomb_cone({2, 1}, 0.5);
    CHECK(std::abs(edge.t) == doctest::Approx(0.5 * edge.n));
  }
}

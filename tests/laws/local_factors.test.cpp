#include "cdbcm/laws/local_factors.hpp"

#include <doctest/doctest.h>

#include <cmath>

#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/laws/signorini_coulomb.hpp"
#include "cdbcm/random.hpp"

using namespace cdbcm::laws;

namespace {
// A random local problem: W symmetric positive definite, b of either sign, the gap open (predictive
// shift g / h) in a third of the cases and closed with a restitution shift in another third.
local_problem random_problem(cdbcm::rng& g, int k) {
  local_problem p;
  p.w_tt = g.uniform(0.1, 10);
  p.w_nn = g.uniform(0.1, 10);
  p.w_tn = g.uniform(-0.95, 0.95) * std::sqrt(p.w_tt * p.w_nn);
  p.b_t = g.uniform(-5, 5);
  p.b_n = g.uniform(-5, 5);
  p.time_step = 1e-5;
  p.theta_h = 0.5e-5;
  p.gap = k % 3 == 0 ? g.uniform(0, 2e-5) : -g.uniform(0, 1e-6);
  if (k % 3 == 1) p.restitution_shift = {g.uniform(-0.5, 0.5), g.uniform(-0.5, 0.5)};
  return p;
}

// The factored solve against the plain one on problem p: the same open case bit for bit, the same
// impulse to the rounding of a product against a quotient (a few ulps: 1e-13 relative), and a case
// change only where both cases meet (on the cone's edge). Returns the plain solution's status.
template <class Law>
contact_status check_same_solution(const Law& law, const local_problem& p, const typename Law::point_state& s,
                                   double mu) {
  const local_solution plain = law.solve_local(p, s);
  const local_solution fast = law.solve_local(p, s, law.local_factors_of(p, s));
  if (plain.status == contact_status::open || fast.status == contact_status::open) {
    CHECK(fast.status == plain.status);
    CHECK(fast.r.t == plain.r.t);
    CHECK(fast.r.n == plain.r.n);
    return plain.status;
  }
  const double scale = std::abs(plain.r.t) + std::abs(plain.r.n) + 1e-300;
  CHECK(std::abs(fast.r.t - plain.r.t) <= 1e-13 * scale);
  CHECK(std::abs(fast.r.n - plain.r.n) <= 1e-13 * scale);
  // Only a solution on the cone's edge may change case (both cases then give one point).
  if (fast.status != plain.status) CHECK(std::abs(std::abs(plain.r.t) - mu * plain.r.n) <= 1e-12 * scale);
  return plain.status;
}
}  // namespace

TEST_SUITE("laws/local_factors") {
  TEST_CASE("signorini_coulomb: the factored solve is the plain one, open cases bit for bit") {
    const signorini_coulomb law{0.4, 0.8};
    cdbcm::rng g(7);
    int open = 0, stick = 0, slide = 0;
    for (int k = 0; k < 30000; ++k) {
      const local_problem p = random_problem(g, k);
      const auto state =
          law.make_point_state(k % 4 == 0 ? pair_kind::against_wall : pair_kind::between_bodies);
      const contact_status s = check_same_solution(law, p, state, state.mu);
      open += s == contact_status::open;
      stick += s == contact_status::stick;
      slide += s == contact_status::slide_positive || s == contact_status::slide_negative;
    }
    CHECK(open > 3000);  // every case is exercised
    CHECK(stick > 3000);
    CHECK(slide > 3000);
  }

  TEST_CASE("the factors hold g_m / h as the plain solve divides it, and 1 / det W") {
    const signorini_coulomb law;
    local_problem p;
    p.w_tt = 3;
    p.w_tn = 1;
    p.w_nn = 2;
    p.gap = 3e-6;
    p.time_step = 1e-5;
    const local_factors f = law.local_factors_of(p, law.make_point_state(pair_kind::between_bodies));
    CHECK(f.gap_rate == p.gap / p.time_step);  // the same quotient: the open case is the same bits
    CHECK(f.coulomb.inv_det == doctest::Approx(1.0 / 5.0));
    CHECK(f.coulomb.inv_slide_positive == doctest::Approx(1.0 / (2 + 0.4)));
    CHECK(f.coulomb.inv_slide_negative == doctest::Approx(1.0 / (2 - 0.4)));
  }

  TEST_CASE("frictionless: the factored solve is the plain one") {
    const frictionless law;
    cdbcm::rng g(8);
    for (int k = 0; k < 5000; ++k) check_same_solution(law, random_problem(g, k), {}, 0.0);
  }

  TEST_CASE("bonded_cell: broken points take the friction law's factors, intact ones the cohesive solve") {
    const bonded_cell<> law;
    cdbcm::rng g(9);
    int intact_loaded = 0;
    for (int k = 0; k < 10000; ++k) {
      const local_problem p = random_problem(g, k);
      auto state = k % 2 == 0 ? law.make_bond_point(2e-3) : law.make_point_state(pair_kind::between_bodies);
      if (state.bonded) {
        // An intact point ignores the factors: the same solution bit for bit.
        const local_solution plain = law.solve_local(p, state);
        const local_solution fast = law.solve_local(p, state, law.local_factors_of(p, state));
        CHECK(fast.status == plain.status);
        CHECK(fast.r.t == plain.r.t);
        CHECK(fast.r.n == plain.r.n);
        intact_loaded += plain.r.n != 0 || plain.r.t != 0;
      } else {
        check_same_solution(law, p, state, state.friction.mu);
      }
    }
    CHECK(intact_loaded > 1000);
  }
}

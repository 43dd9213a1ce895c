#include "cdbcm/laws/bonded_cell.hpp"

#include <doctest/doctest.h>

using namespace cdbcm::laws;

TEST_SUITE("laws/bonded_cell") {
  TEST_CASE("thresholds scale with C_n, the point's half interface length and the time step") {
    bonded_cell<> law;
    law.c_n = 1e6;
    const auto s = law.make_bond_point(5e-4);  // interface of d_cell: each point carries 2.5e-4 m
    CHECK(s.bonded);
    CHECK(s.length == doctest::Approx(2.5e-4));
    local_problem p;
    p.w_tt = p.w_nn = 1.0 / 5.075e-4;  // a cell of 5.075e-4 kg/m against a fixed one
    p.time_step = 1e-7;
    // Free velocity pulling apart hard: the point opens with R_n = -C_n l_a h.
    p.b_n = 10.0;
    const auto open = law.solve_local(p, s);
    CHECK(open.status == contact_status::yielding);
    CHECK(open.r.n == doctest::Approx(-1e6 * 2.5e-4 * 1e-7));
    // A bonded point takes part whatever its gap; a broken one follows the friction law (here its
    // velocity gap rule: inactive while the gap is open).
    law.friction.rule = gap_rule::velocity;
    p.gap = 1e-3;
    CHECK(law.is_active(p, s));
    auto broken = s;
    broken.bonded = false;
    CHECK_FALSE(law.is_active(p, broken));
  }

  TEST_CASE("plastic displacement grows only while yielding and the point breaks at |Delta| = epsilon") {
    bonded_cell<> law;
    law.epsilon = 1e-6;
    auto s = law.make_bond_point(5e-4);
    const velocity2 u{0.0, 1e-3};  // opening at 1 mm/s
    CHECK_FALSE(law.advance(s, u, u, contact_status::stick, 1e-4, 0.5));
    CHECK(s.delta_n == 0);  // a sticking point does not creep
    int steps = 0;
    while (!law.advance(s, u, u, contact_status::yielding, 1e-5, 0.5)) ++steps;
    // 1e-3 m/s over 1e-5 s steps opens 1e-8 m per step: the 100th step reaches 1e-6 m.
    CHECK(steps + 1 == doctest::Approx(100).epsilon(0.011));
    CHECK_FALSE(s.bonded);
    CHECK_FALSE(law.advance(s, u, u, contact_status::yielding, 1e-5, 0.5));  // irreversible, no second break
  }

  TEST_CASE("the failure envelope in displacement space is a circle: eps_n^2 + eps_t^2 = eps^2") {
    bonded_cell<> law;
    law.epsilon = 1e-6;
    for (const double angle : {0.0, 0.3, 0.7, 1.2, 1.5707963267948966}) {
      auto s = law.make_bond_point(5e-4);
      const velocity2 u{1e-3 * std::sin(angle), 1e-3 * std::cos(angle)};
      int steps = 0;
      while (!law.advance(s, u, u, contact_status::yielding, 1e-6, 0.5)) ++steps;
      CHECK(std::hypot(s.delta_n, s.delta_t) == doctest::Approx(1e-6).epsilon(1e-3 + 1e-9 * steps));
    }
    // Closing (negative opening) alone never breaks a point.
    auto s = law.make_bond_point(5e-4);
    for (int k = 0; k < 10000; ++k)
      CHECK_FALSE(law.advance(s, {0, -1e-3}, {0, -1e-3}, contact_status::yielding, 1e-6, 0.5));
  }

  TEST_CASE("bad parameters name the field") {
    auto field = [](bonded_cell<> law) {
      try {
        law.validate();
      } catch (const cdbcm::input_error& e) {
        return e.field();
      }
      return std::string("(none)");
    };
    CHECK(field(bonded_cell<>{.c_n = -1}) == "contact_law.c_n");
    CHECK(field(bonded_cell<>{.beta = std::nan("")}) == "contact_law.beta");
    CHECK(field(bonded_cell<>{.epsilon = 0}) == "contact_law.epsilon");
  }
}

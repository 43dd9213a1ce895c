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

  // A cell of 5.075e-4 kg/m bonded to a fixed one, h = 1e-5 s, theta = 0.5, epsilon = 1 um: the
  // tensile threshold is N_c = C_n l_a h = 2.5e-3 N s/m and the sticking impulse R = -m (b + c).
  struct bonded_pair {
    bonded_cell<> law;
    bonded_cell<>::point_state s;
    local_problem p;
    double m = 5.075e-4;
    double n_c = 1e6 * 2.5e-4 * 1e-5;
    bonded_pair() {
      law.drift_at = drift_stage::envelope;
      s = law.make_bond_point(5e-4);
      p.w_tt = p.w_nn = 1.0 / m;
      p.time_step = 1e-5;
      p.theta_h = 0.5e-5;
    }
    // An opening drift of k epsilon, passed as the simulator does: drift / (theta h) (m/s).
    void drift_open(double k) { p.restitution_shift = {0, k * law.epsilon / p.theta_h}; }
    // The correction's velocity: 0.2 of the drift beyond the 0.1 epsilon band, per theta h.
    double excess(double k) const { return 0.2 * (k - 0.1) * law.epsilon / p.theta_h; }
  };

  TEST_CASE("within the envelope the drift correction applies in full, limited or not") {
    bonded_pair t;
    t.drift_open(5);
    const local_solution limited = t.law.solve_local(t.p, t.s);
    CHECK(limited.status == contact_status::stick);
    CHECK(limited.r.n == doctest::Approx(-t.m * t.excess(5)));
    CHECK(limited.r.t == doctest::Approx(0).scale(t.n_c));
    t.law.drift_at = drift_stage::velocity;
    const local_solution full = t.law.solve_local(t.p, t.s);
    CHECK(full.status == contact_status::stick);
    CHECK(full.r.n == doctest::Approx(limited.r.n));
  }

  TEST_CASE("by default the drift is corrected after the step: the velocity solve sees the load alone") {
    bonded_pair t;
    t.law.drift_at = drift_stage::position;
    CHECK(bonded_cell<>{}.drift_at == drift_stage::position);
    t.p.b_n = 0.9 * t.n_c / t.m;
    t.drift_open(20);
    const local_solution z = t.law.solve_local(t.p, t.s);
    CHECK(z.status == contact_status::stick);
    CHECK(z.r.n == doctest::Approx(-0.9 * t.n_c));  // the load's impulse, nothing added
    CHECK(t.law.branch(t.p, t.s, z.status).offset.n == 0);
    // The displacement handed to the position projection: 0.2 of the drift beyond 0.1 epsilon,
    // closing the opening (negative).
    const velocity2 d = t.law.drift_to_project(t.p, t.s);
    CHECK(d.n == doctest::Approx(-0.2 * 19.9 * t.law.epsilon));
    CHECK(d.t == 0);
    // Nothing to project for a broken point, nor with the correction in the velocity solve.
    auto broken = t.s;
    broken.bonded = false;
    CHECK(t.law.drift_to_project(t.p, broken).n == 0);
    t.law.drift_at = drift_stage::velocity;
    CHECK(t.law.drift_to_project(t.p, t.s).n == 0);
  }

  TEST_CASE("a limited drift correction cannot make a bond yield: the load alone decides") {
    bonded_pair t;
    // A load that asks for 0.9 N_c of tension, and an opening drift of 20 epsilon whose full
    // correction asks for 0.16 N_c more.
    t.p.b_n = 0.9 * t.n_c / t.m;
    t.drift_open(20);
    REQUIRE(t.m * t.excess(20) > 0.1 * t.n_c);
    t.law.drift_at = drift_stage::velocity;
    CHECK(t.law.solve_local(t.p, t.s).status == contact_status::yielding);  // the old behaviour
    t.law.drift_at = drift_stage::envelope;
    const local_solution z = t.law.solve_local(t.p, t.s);
    CHECK(z.status == contact_status::stick);
    // The largest admissible fraction: R_n lands on the tensile threshold.
    CHECK(z.r.n == doctest::Approx(-t.n_c));
    // The linear branch the subspace solve uses agrees with the local solve: w + c = 0 at R.
    const local_branch br = t.law.branch(t.p, t.s, z.status);
    CHECK(br.kind == branch_kind::stick);
    const double lambda = (t.n_c - 0.9 * t.n_c) / (t.m * t.excess(20));
    CHECK(br.offset.n == doctest::Approx(lambda * t.excess(20)));
    CHECK(t.p.w_nn * z.r.n + t.p.b_n + br.offset.n == doctest::Approx(0).scale(t.excess(20)));
    // Shear: a load at 0.95 of the cohesion T_c = beta N_c and a tangential drift of 20 epsilon.
    bonded_pair u;
    u.p.b_t = 0.95 * u.n_c / u.m;
    u.p.restitution_shift = {20 * u.law.epsilon / u.p.theta_h, 0};
    const local_solution zt = u.law.solve_local(u.p, u.s);
    CHECK(zt.status == contact_status::stick);
    CHECK(zt.r.t == doctest::Approx(-u.n_c));
  }

  TEST_CASE("a limited drift correction cannot hold a bond the load makes yield") {
    bonded_pair t;
    // A load beyond the threshold (1.1 N_c of tension) and a closing drift whose full correction
    // would pull the impulse back inside the envelope and hold the point.
    t.p.b_n = 1.1 * t.n_c / t.m;
    t.drift_open(-20);
    t.law.drift_at = drift_stage::velocity;
    CHECK(t.law.solve_local(t.p, t.s).status == contact_status::stick);  // the old behaviour
    t.law.drift_at = drift_stage::envelope;
    const local_solution z = t.law.solve_local(t.p, t.s);
    CHECK(z.status == contact_status::yielding);
    CHECK(z.r.n == doctest::Approx(-t.n_c));
    CHECK(t.law.branch(t.p, t.s, z.status).kind == branch_kind::hold);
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

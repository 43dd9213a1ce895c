// Two bonded cells (the Bonded Cell Method's interface): rigid below the thresholds, plastic
// flow at them, irreversible failure at the distance threshold, friction afterwards.
// Square cells of side a = d_cell = 5e-4 m (l = a), C_n = 1 MPa, rho = 2030 kg/m^3
// (m = 5.075e-4 kg/m); cell B is kinematic and still, and a uniform body force on A stands for
// the pull (gravity acts on the dynamic cell A only).
#include <doctest/doctest.h>

#include <cmath>

#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "physics_support.hpp"

using namespace cdbcm;
using geometry::vec2;

namespace {
struct bcm_config : default_config {
  using contact_law = laws::bonded_cell<>;
};

constexpr double side = 5e-4, c_n = 1e6, epsilon = 1e-6, rho = 2030;

struct pair_scene {
  simulation<bcm_config> sim;
  body::body_index a = 0, b = 0;
  double mass = 0;
};

// Cell A of width `width` and height `height` sits on top of cell B (a square); `force` (N/m)
// acts on A's centre.
pair_scene make_pair(const vec2& force, double h, double width = side, double height = side) {
  simulation_parameters p;
  p.time_step = h;
  p.alert_distance = 1e-5;
  p.verlet_skin = 1e-5;
  p.solver.tolerance = 1e-10;
  p.solver.max_iterations = 2000;
  p.solver.check_every = 1;
  const double mass = rho * width * height;
  p.gravity = force / mass;
  laws::bonded_cell<> law;
  law.c_n = c_n;
  law.epsilon = epsilon;
  pair_scene s{simulation<bcm_config>(p, law), 0, 0, mass};
  s.b = s.sim.add_kinematic_body(testing::rectangle(width, side, {0, -side / 2}), {0, 0});
  s.a = s.sim.add_body(testing::rectangle(width, height, {0, height / 2}), rho);
  s.sim.add_bond(s.a, s.b, {-width / 2, 0}, {width / 2, 0});
  return s;
}

using testing::bond_normal_force;
}  // namespace

TEST_SUITE("physics/bonded_cells") {
  TEST_CASE("a drift of intact cells is pulled back on positions: no velocity, no load, no yielding") {
    // Cell A moved 5 epsilon off cell B with nothing pulling: both points see an opening drift.
    // The correction (0.2 of the drift beyond 0.1 epsilon per step) moves A back after each step;
    // A never moves in the velocity solve and the bond carries nothing.
    const double h = 1e-5, y0 = side / 2;
    auto s = make_pair({0, 0}, h);
    s.sim.bodies().set_position(s.a, {0, y0 + 5 * epsilon}, 0);
    double worst_speed = 0, worst_force = 0;
    for (int k = 0; k < 60; ++k) {
      const step_report r = s.sim.step();
      CHECK(r.broken_points == 0);
      worst_speed = std::max(worst_speed, s.sim.bodies().velocity(s.a).norm());
      worst_force = std::max(
          {worst_force, std::abs(bond_normal_force(s.sim, 0)), std::abs(bond_normal_force(s.sim, 1))});
      if (k == 0)  // one step: 0.2 of the 4.9 epsilon beyond the band
        CHECK(s.sim.bodies().position(s.a).y() - y0 ==
              doctest::Approx((5 - 0.2 * 4.9) * epsilon).epsilon(1e-6));
    }
    CHECK(worst_speed < 1e-12);
    CHECK(worst_force < 1e-9);
    // The excess decays as 0.8^k: after 60 steps the drift sits at the dead band, 0.1 epsilon.
    CHECK(s.sim.bodies().position(s.a).y() - y0 == doctest::Approx(0.1 * epsilon).epsilon(1e-3));

    // The same drift corrected in the velocity solve (the stage before 2026-12) moves A and loads
    // the bond: the correction's target velocity is a load.
    simulation_parameters p = s.sim.parameters();
    laws::bonded_cell<> law = s.sim.law();
    law.drift_at = laws::drift_stage::velocity;
    simulation<bcm_config> v(p, law);
    const body::body_index b = v.add_kinematic_body(testing::rectangle(side, side, {0, -side / 2}), {0, 0});
    const body::body_index a = v.add_body(testing::rectangle(side, side, {0, side / 2}), rho);
    v.add_bond(a, b, {-side / 2, 0}, {side / 2, 0});
    v.bodies().set_position(a, {0, y0 + 5 * epsilon}, 0);
    v.step();
    CHECK(v.bodies().velocity(a).norm() > 1e-3);
    CHECK(std::abs(bond_normal_force(v, 0)) > 1);
  }

  TEST_CASE("a pull below C_n l is carried rigidly, each point taking half of it") {
    auto s = make_pair({0, 400.0}, 1e-7);  // 400 N/m < C_n l = 500 N/m
    for (int k = 0; k < 200; ++k) s.sim.step();
    CHECK(s.sim.bodies().velocity(s.a).norm() < 1e-12);
    CHECK(s.sim.bond_alive(0));
    CHECK(bond_normal_force(s.sim, 0) == doctest::Approx(-200.0).epsilon(1e-6));
    CHECK(bond_normal_force(s.sim, 1) == doctest::Approx(-200.0).epsilon(1e-6));
    CHECK(s.sim.breakage_events().empty());
  }

  TEST_CASE(
      "a pull above C_n l opens the interface at a = (F - C_n l)/m and breaks it at the distance threshold") {
    const double force = 1000.0, h = 1e-8;
    auto s = make_pair({0, force}, h);
    const double accel = (force - c_n * side) / s.mass;                             // 9.85e5 m/s^2
    const double t_break = std::sqrt(2 * epsilon * s.mass / (force - c_n * side));  // 1.42e-6 s
    double dissipated = 0;
    int step_of_break = -1;
    for (int k = 0; k < 400 && step_of_break < 0; ++k) {
      const auto r = s.sim.step();
      dissipated -= r.contact_work;
      if (k == 50) {
        // While yielding, both points sit at their tensile threshold and A accelerates uniformly.
        CHECK(bond_normal_force(s.sim, 0) == doctest::Approx(-c_n * side / 2).epsilon(1e-9));
        CHECK(s.sim.bodies().velocity(s.a).y() == doctest::Approx(accel * s.sim.time()).epsilon(1e-6));
      }
      if (r.broken_points > 0) step_of_break = k;
    }
    REQUIRE(step_of_break >= 0);
    CHECK(s.sim.breakage_events().size() == 2);  // both points, in the same step (symmetric pull)
    CHECK(s.sim.breakage_events()[0].mode == breakage_mode::tension);
    CHECK_FALSE(s.sim.bond_alive(0));
    MESSAGE("break after " << s.sim.time() << " s, analytic " << t_break << " s");
    CHECK(std::abs(s.sim.time() - t_break) <= 1.5 * h);
    // The work dissipated in the interface is its fracture energy C_n l epsilon = 5e-4 J/m.
    CHECK(dissipated == doctest::Approx(c_n * side * epsilon).epsilon(0.02));
    // Afterwards nothing holds A: it accelerates at F/m.
    const double v0 = s.sim.bodies().velocity(s.a).y();
    for (int k = 0; k < 20; ++k) s.sim.step();
    CHECK((s.sim.bodies().velocity(s.a).y() - v0) / (20 * h) ==
          doctest::Approx(force / s.mass).epsilon(1e-6));
  }

  TEST_CASE(
      "shear: static below C_t l + mu P, sliding and breaking above it, then Coulomb friction mu P only") {
    // A flat cell (5e-4 x 1e-4 m) so that the moment of the tangential pull about the interface
    // never puts a point in tension: the points slide together.
    const double width = side, height = 1e-4, pressure = 200.0, mu = 0.4;
    const double threshold = c_n * side + mu * pressure;  // beta = 1: 500 + 0.4 P N/m
    SUBCASE("below the threshold") {
      auto s = make_pair({0.9 * threshold, -pressure}, 1e-7, width, height);
      for (int k = 0; k < 200; ++k) s.sim.step();
      CHECK(s.sim.bodies().velocity(s.a).norm() < 1e-12);
      CHECK(s.sim.bond_alive(0));
    }
    SUBCASE("above the threshold") {
      const double pull = 2 * threshold, h = 1e-8;
      auto s = make_pair({pull, -pressure}, h, width, height);
      int steps = 0;
      while (s.sim.bond_alive(0) && steps < 5000) {
        s.sim.step();
        ++steps;
        if (steps == 20)
          CHECK(s.sim.bodies().velocity(s.a).x() ==
                doctest::Approx((pull - threshold) / s.mass * s.sim.time()).epsilon(1e-6));
      }
      REQUIRE_FALSE(s.sim.bond_alive(0));
      CHECK(s.sim.breakage_events()[0].mode == breakage_mode::shear);
      // Broken at a tangential slip of epsilon: t = sqrt(2 eps m / (F_t - threshold)).
      const double t_break = std::sqrt(2 * epsilon * s.mass / (pull - threshold));
      CHECK(std::abs(s.sim.time() - t_break) <= 1.5 * h);
      // Then only friction mu P resists: a = (F_t - mu P) / m.
      const double v0 = s.sim.bodies().velocity(s.a).x(), t0 = s.sim.time();
      for (int k = 0; k < 50; ++k) s.sim.step();
      CHECK((s.sim.bodies().velocity(s.a).x() - v0) / (s.sim.time() - t0) ==
            doctest::Approx((pull - mu * pressure) / s.mass).epsilon(1e-3));
    }
  }
}

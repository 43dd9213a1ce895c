// Coulomb friction on an incline, and static equilibrium of a stack and a pyramid.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "cdbcm/simulation.hpp"
#include "physics_support.hpp"

using namespace cdbcm;
using geometry::vec2;

namespace {
// A flat block (3 x as wide as high, so it slides rather than tips) resting on a plane tilted by
// `slope`; returns its velocity along the downhill direction after `steps` steps.
struct incline_result {
  double downhill_velocity;
  double normal_velocity;
  double omega;
  double time;
  double normal_force, tangential_force, weight;
};

incline_result run_incline(double slope, double mu, int steps, double h = 1e-3, double wall_mu = -1) {
  simulation<> sim(testing::analytic_parameters(h), laws::signorini_coulomb{.mu = mu, .wall_mu = wall_mu});
  const vec2 along(std::cos(slope), std::sin(slope)), normal(-std::sin(slope), std::cos(slope));
  sim.add_plane(body::plane_wall{{0, 0}, normal, {0, 0}});
  const double height = 0.01, width = 0.03;
  const auto b = sim.add_body(testing::rectangle(width, height, 0.5 * height * normal, slope), 1000);
  for (int k = 0; k < steps; ++k) sim.step();
  const vec2 v = sim.bodies().velocity(b);
  const double weight = sim.bodies().mass(b) * 9.81;
  const double h_step = sim.parameters().time_step;
  return {-v.dot(along),
          v.dot(normal),
          sim.bodies().omega(b),
          sim.time(),
          testing::impulse_on(sim, b, sim.bodies().ground(), normal) / h_step,
          testing::impulse_on(sim, b, sim.bodies().ground(), along) / h_step,
          weight};
}
}  // namespace

TEST_SUITE("physics/incline") {
  TEST_CASE("a block sticks when tan(theta) < mu, with forces m g cos, m g sin") {
    const double slope = 15.0 * std::numbers::pi / 180, mu = 0.4;
    REQUIRE(std::tan(slope) < mu);
    const auto r = run_incline(slope, mu, 2000);
    CHECK(std::abs(r.downhill_velocity) < 1e-10);
    CHECK(std::abs(r.normal_velocity) < 1e-10);
    CHECK(r.normal_force == doctest::Approx(r.weight * std::cos(slope)).epsilon(1e-6));
    CHECK(r.tangential_force == doctest::Approx(r.weight * std::sin(slope)).epsilon(1e-6));
  }

  TEST_CASE("wall contacts use wall_mu: the block follows the wall's coefficient, not the bodies' one") {
    const double slope = 30.0 * std::numbers::pi / 180;
    // Frictionless between bodies, mu = 0.7 against walls: it sticks (tan 30 deg = 0.577).
    const auto stuck = run_incline(slope, 0.0, 500, 1e-3, 0.7);
    CHECK(std::abs(stuck.downhill_velocity) < 1e-9);
    // mu = 0.7 between bodies, 0.2 against walls: it slides with a = g (sin - 0.2 cos).
    const auto sliding = run_incline(slope, 0.7, 500, 1e-3, 0.2);
    CHECK(sliding.downhill_velocity / sliding.time ==
          doctest::Approx(9.81 * (std::sin(slope) - 0.2 * std::cos(slope))).epsilon(0.01));
  }

  TEST_CASE("a block slides with a = g (sin theta - mu cos theta) when tan(theta) > mu") {
    for (const double degrees : {25.0, 30.0, 45.0}) {
      CAPTURE(degrees);
      const double slope = degrees * std::numbers::pi / 180, mu = 0.4;
      REQUIRE(std::tan(slope) > mu);
      const auto r = run_incline(slope, mu, 1000);
      const double expected = 9.81 * (std::sin(slope) - mu * std::cos(slope));
      CHECK(r.downhill_velocity / r.time == doctest::Approx(expected).epsilon(0.01));
      CHECK(std::abs(r.normal_velocity) < 1e-9);
      CHECK(std::abs(r.omega) < 1e-8);
      CHECK(r.tangential_force == doctest::Approx(mu * r.normal_force).epsilon(1e-6));
    }
  }
}

TEST_SUITE("physics/statics") {
  TEST_CASE("a stack of 10 squares: base force equals the weight, interface k carries k m g, no drift") {
    // Gauss-Seidel converges slowly on a frictional stack started from zero impulses (the two
    // points of each face make a stiff pair), so the tolerance is looser than the 1 % asserted.
    auto params = testing::analytic_parameters(1e-3);
    params.solver.tolerance = 1e-6;
    params.solver.max_iterations = 2000;
    simulation<> sim(params);
    sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
    const double a = 0.01;
    for (int k = 0; k < 10; ++k) sim.add_body(testing::rectangle(a, a, {0, (k + 0.5) * a}), 2030);
    const double m = sim.bodies().mass(0), g = 9.81, h = sim.parameters().time_step;
    double max_penetration = 0;
    for (int step = 0; step < 10000; ++step) {
      sim.step();
      for (const auto& c : sim.contacts()) max_penetration = std::max(max_penetration, -c.gap);
    }
    CHECK(sim.bodies().size() == 10);
    CHECK(testing::impulse_on(sim, 0, sim.bodies().ground(), {0, 1}) / h ==
          doctest::Approx(10 * m * g).epsilon(0.01));
    for (int k = 1; k < 10; ++k) {
      CAPTURE(k);
      // Interface between block k-1 and block k carries the weight of blocks k..9.
      CHECK(testing::impulse_on(sim, k, k - 1, {0, 1}) / h ==
            doctest::Approx((10 - k) * m * g).epsilon(0.01));
    }
    for (int k = 0; k < 10; ++k) {
      CHECK(std::abs(sim.bodies().position(k).y() - (k + 0.5) * a) < 1e-3 * a);
      CHECK(std::abs(sim.bodies().position(k).x()) < 1e-3 * a);
    }
    CHECK(max_penetration < 1e-3 * a);
  }

  TEST_CASE("a pyramid of squares stands: base reaction equals the total weight, no drift") {
    simulation<> sim(testing::analytic_parameters(1e-3));
    sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
    const double a = 0.01, spacing = 1.2 * a;
    int count = 0;
    std::vector<vec2> start;
    for (int row = 0; row < 4; ++row)
      for (int k = 0; k < 4 - row; ++k) {
        const vec2 c((k - 0.5 * (3 - row)) * spacing, (row + 0.5) * a);
        sim.add_body(testing::rectangle(a, a, c), 2030);
        start.push_back(c);
        ++count;
      }
    double mass = 0;
    for (body::body_index b = 0; b < sim.bodies().size(); ++b) mass += sim.bodies().mass(b);
    double max_penetration = 0;
    for (int step = 0; step < 10000; ++step) {
      sim.step();
      for (const auto& c : sim.contacts()) max_penetration = std::max(max_penetration, -c.gap);
    }
    CHECK(max_penetration < 1e-3 * a);
    double base = 0;
    for (body::body_index b = 0; b < sim.bodies().size(); ++b)
      base += testing::impulse_on(sim, b, sim.bodies().ground(), {0, 1});
    CHECK(count == 10);
    CHECK(base / sim.parameters().time_step == doctest::Approx(mass * 9.81).epsilon(0.01));
    for (body::body_index b = 0; b < sim.bodies().size(); ++b)
      CHECK((sim.bodies().position(b) - start[b]).norm() < 1e-3 * a);
  }
}

// Analytic checks of the theta scheme and of the restitution rule at an impact.
#include <doctest/doctest.h>

#include <numbers>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/laws/signorini_coulomb.hpp"
#include "cdbcm/simulation.hpp"
#include "physics_support.hpp"

using namespace cdbcm;
using geometry::vec2;

namespace {
struct frictionless_config : default_config {
  using contact_law = laws::frictionless;
};

// Steps until the first step in which a contact carries a positive normal impulse and returns
// the body velocity (vx, vy, omega) just before and just after that step.
template <class Sim>
std::pair<body::body_velocity, body::body_velocity> impact(Sim& sim, body::body_index b) {
  for (int k = 0; k < 100000; ++k) {
    const body::body_velocity before = sim.bodies().velocities()[b];
    sim.step();
    for (const auto& c : sim.contacts())
      if (c.r_n > 0) return {before, sim.bodies().velocities()[b]};
  }
  FAIL("no impact happened");
  return {};
}
}  // namespace

TEST_SUITE("physics/free_flight") {
  TEST_CASE("free fall and constant spin are exact with theta = 1/2") {
    auto p = testing::analytic_parameters(1e-3);
    simulation<> sim(p);
    const vec2 x0(0.1, 2.0), v0(0.3, 1.0);
    const double omega = 2.0;
    sim.add_body(geometry::regular_polygon(5, 0.01, 0.0, x0), 2000, v0, omega);
    const double a0 = sim.bodies().angle(0);
    for (int k = 0; k < 1000; ++k) sim.step();
    const double t = sim.time(), g = p.gravity.y();
    CHECK(t == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(sim.bodies().position(0).x() == doctest::Approx(x0.x() + v0.x() * t).epsilon(1e-12));
    CHECK(sim.bodies().position(0).y() ==
          doctest::Approx(x0.y() + v0.y() * t + 0.5 * g * t * t).epsilon(1e-12));
    CHECK(sim.bodies().velocity(0).y() == doctest::Approx(v0.y() + g * t).epsilon(1e-12));
    CHECK(sim.bodies().angle(0) == doctest::Approx(a0 + omega * t).epsilon(1e-12));
  }
}

TEST_SUITE("physics/impact") {
  TEST_CASE("flat landing on a wall: u_n+ = -e_n u_n- with two contact points and no spin") {
    for (const double e : {0.5, 1.0}) {
      CAPTURE(e);
      simulation<frictionless_config> sim(testing::analytic_parameters(1e-4), {},
                                          restitution::weighted_mean{e, 0});
      sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
      const double a = 0.01;
      const auto b = sim.add_body(testing::rectangle(a, a, {0, 0.5 * a + 0.02}), 1000);
      const auto [before, after] = impact(sim, b);
      int points = 0;
      for (const auto& c : sim.contacts()) points += c.r_n > 0 ? 1 : 0;
      CHECK(points == 2);
      CHECK(before.vy < 0);
      CHECK(after.vy == doctest::Approx(-e * before.vy).epsilon(1e-6));
      // The two points share the impulse only to the solver tolerance (1e-9 of ~1 m/s at 5 mm).
      CHECK(std::abs(after.omega) < 1e-6);
      CHECK(std::abs(after.vx) < 1e-12);
    }
  }

  TEST_CASE(
      "inelastic landing (e_n = 0), flat or on a corner: caught as the gap closes, no overlap, then rest") {
    for (const double tilt : {0.0, 0.3}) {
      CAPTURE(tilt);
      simulation<frictionless_config> sim(testing::analytic_parameters(1e-4));
      sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
      const double a = 0.01;
      const auto b = sim.add_body(testing::rectangle(a, a, {0, 0.02}, tilt), 1000);
      auto lowest_vertex = [&] {
        double y = 1;
        for (const auto& v : sim.bodies().world_polygon(b)) y = std::min(y, v.y());
        return y;
      };
      double lowest = lowest_vertex();
      impact(sim, b);
      // The predictive gap rule lets a point approach by at most its gap: no overlap, ever, and the
      // normal velocity of the landing vertex is -e_n u_n- = 0 once the impact is over.
      for (int k = 0; k < 50; ++k) {
        lowest = std::min(lowest, lowest_vertex());
        sim.step();
      }
      CHECK(lowest > -1e-12 * a);
      double max_un = 0;
      for (const auto& c : sim.contacts()) {
        const auto& v = sim.bodies().velocities()[b];
        if (c.r_n > 0) max_un = std::max(max_un, std::abs(c.nx * v.vx + c.ny * v.vy + v.omega * c.rni));
      }
      CHECK(max_un < 1e-9);
    }
  }

  TEST_CASE(
      "corner landing: u_n+ = -e_n u_n- at the vertex, impulse along n, angular momentum about the point "
      "kept") {
    for (const double e : {0.5, 1.0}) {
      CAPTURE(e);
      simulation<frictionless_config> sim(testing::analytic_parameters(1e-4), {},
                                          restitution::weighted_mean{e, 0});
      sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
      const double a = 0.01;
      // Tilted by 0.3 rad: the lowest vertex is off the vertical through the centre, so the impact spins it.
      const auto b = sim.add_body(testing::rectangle(a, a, {0, 0.02}, 0.3), 1000, {0.05, 0}, 0.0);
      const auto [before, after] = impact(sim, b);
      REQUIRE(sim.contacts().size() >= 1);
      const auto& c = *std::max_element(sim.contacts().begin(), sim.contacts().end(),
                                        [](const auto& l, const auto& r) { return l.r_n < r.r_n; });
      // Relative normal velocity of the vertex before and after (the wall is still).
      const double un_minus = before.vy + before.omega * c.rni;
      const double un_plus = after.vy + after.omega * c.rni;
      CHECK(un_minus < 0);
      CHECK(un_plus == doctest::Approx(-e * un_minus).epsilon(1e-6));
      CHECK(after.vx == doctest::Approx(before.vx).epsilon(1e-12));  // frictionless: impulse along n only
      // Angular momentum about the contact point P, I w - m (r_i x v) with r_i = P - x_G: the
      // frictionless impulse passes through P. Only v_y and w change, so I w - m (r_i x n) v_y is kept
      // once the step's gravity impulse h g (which acts at the centre) is taken out.
      const double m = sim.bodies().mass(b), inertia = sim.bodies().inertia(b);
      const double gravity_dv = sim.parameters().time_step * sim.parameters().gravity.y();
      const double moment_before = inertia * before.omega - m * c.rni * before.vy;
      const double moment_after = inertia * after.omega - m * c.rni * (after.vy - gravity_dv);
      CHECK(moment_after == doctest::Approx(moment_before).epsilon(1e-9));
    }
  }

  TEST_CASE("e_n = 1: total energy is conserved over several bounces") {
    simulation<frictionless_config> sim(testing::analytic_parameters(1e-4), {},
                                        restitution::weighted_mean{1.0, 0});
    sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
    const double a = 0.01;
    sim.add_body(testing::rectangle(a, a, {0, 0.5 * a + 0.005}), 1000);
    const double e0 = sim.kinetic_energy() + sim.potential_energy();
    int bounces = 0;
    bool was_contact = false;
    for (int k = 0; k < 20000 && bounces < 5; ++k) {
      sim.step();
      bool contact = false;
      for (const auto& c : sim.contacts()) contact = contact || c.r_n > 0;
      if (contact && !was_contact) ++bounces;
      was_contact = contact;
      // Between impacts the scheme is exact; at an impact the energy identity gives zero work.
      const double e1 = sim.kinetic_energy() + sim.potential_energy();
      REQUIRE(std::abs(e1 - e0) <= 1e-9 * std::abs(sim.bodies().mass(0) * 9.81 * 0.005));
    }
    CHECK(bounces == 5);
  }

  TEST_CASE("e_n = 0: the body stops in the impact step and stays at rest") {
    simulation<frictionless_config> sim(testing::analytic_parameters(1e-4));
    sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
    const double a = 0.01;
    sim.add_body(testing::rectangle(a, a, {0, 0.5 * a + 0.005}), 1000);
    impact(sim, 0);
    for (int k = 0; k < 1000; ++k) {
      sim.step();
      CHECK(sim.bodies().velocity(0).norm() < 1e-12);
    }
  }
}

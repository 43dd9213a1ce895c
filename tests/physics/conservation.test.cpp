// Conservation laws: momentum in free collisions, energy never created by contacts,
// bitwise determinism, and input validation of the simulator.
#include <doctest/doctest.h>

#include <cstring>
#include <numbers>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "physics_support.hpp"

using namespace cdbcm;
using geometry::vec2;

namespace {
template <class Sim>
vec2 linear_momentum(const Sim& sim) {
  vec2 p(0, 0);
  for (body::body_index b = 0; b < sim.bodies().size(); ++b)
    p += sim.bodies().mass(b) * sim.bodies().velocity(b);
  return p;
}
template <class Sim>
double angular_momentum(const Sim& sim) {
  double l = 0;
  for (body::body_index b = 0; b < sim.bodies().size(); ++b)
    l += sim.bodies().inertia(b) * sim.bodies().omega(b) +
         sim.bodies().mass(b) * geometry::cross(sim.bodies().position(b), sim.bodies().velocity(b));
  return l;
}

// A pile of n polygons dropped into a box (floor and two side walls) from a loose lattice.
template <class Sim>
void fill_box(Sim& sim, int n, std::uint64_t seed) {
  const double width = 0.1;
  sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  sim.add_plane(body::plane_wall{{-width / 2, 0}, {1, 0}, {0, 0}});
  sim.add_plane(body::plane_wall{{width / 2, 0}, {-1, 0}, {0, 0}});
  rng g(seed);
  const double pitch = 0.0065;
  const int per_row = static_cast<int>(width / pitch) - 1;
  for (int k = 0; k < n; ++k) {
    const vec2 c((k % per_row - 0.5 * (per_row - 1)) * pitch, 0.004 + (k / per_row) * pitch);
    const int sides = 3 + static_cast<int>(g.below(6));
    // One draw per declaration: the order of evaluation of function arguments is unspecified
    // (GCC and Clang differ), and the scene must be the same under every compiler.
    const double size = g.uniform(4e-3, 6e-3), angle = g.uniform(0, 6.3);
    const double vx = g.uniform(-0.2, 0.2), vy = g.uniform(-0.2, 0.2), omega = g.uniform(-5, 5);
    sim.add_body(geometry::regular_polygon(sides, size, angle, c), 2030, {vx, vy}, omega);
  }
}
}  // namespace

TEST_SUITE("physics/conservation") {
  TEST_CASE("two bodies colliding in free space keep linear and angular momentum to round-off") {
    for (const double e : {0.0, 0.5, 1.0}) {
      CAPTURE(e);
      auto p = testing::analytic_parameters(1e-4);
      p.gravity = {0, 0};
      simulation<> sim(p, laws::signorini_coulomb{0.4}, restitution::weighted_mean{e, 0.2});
      sim.add_body(geometry::regular_polygon(5, 0.02, 0.1, {-0.02, 0.003}), 2000, {1.0, 0.1}, 3.0);
      sim.add_body(geometry::regular_polygon(4, 0.015, 0.7, {0.02, -0.002}), 3000, {-0.5, 0.0}, -1.0);
      const vec2 p0 = linear_momentum(sim);
      const double l0 = angular_momentum(sim);
      int impacts = 0;
      for (int k = 0; k < 600; ++k) {
        sim.step();
        for (const auto& c : sim.contacts()) impacts += c.r_n > 0 ? 1 : 0;
        const vec2 p1 = linear_momentum(sim);
        CHECK((p1 - p0).norm() <= 1e-13 * p0.norm());
        CHECK(std::abs(angular_momentum(sim) - l0) <= 1e-13 * (std::abs(l0) + p0.norm() * 0.05));
      }
      CHECK(impacts > 0);
    }
  }

  TEST_CASE(
      "energy budget of a dense pile: the theta = 1/2 identity holds and contacts never create energy") {
    for (const double e : {0.0, 0.5, 1.0}) {
      CAPTURE(e);
      simulation_parameters p;
      p.time_step = 2e-4;
      p.alert_distance = 2e-4;
      p.verlet_skin = 5e-4;
      p.solver.tolerance = 1e-6;
      p.solver.max_iterations = 2000;
      simulation<> sim(p, laws::signorini_coulomb{0.4}, restitution::weighted_mean{e, e});
      fill_box(sim, 200, 3);
      double energy = sim.kinetic_energy() + sim.potential_energy();
      const double scale = sim.kinetic_energy() + 200 * sim.bodies().mass(0) * 9.81 * 0.05;
      double worst_rise = 0, worst_identity = 0, worst_unflagged_rise = 0;
      int flagged = 0;
      for (int k = 0; k < 600; ++k) {
        const auto r = sim.step();
        const double next = sim.kinetic_energy() + sim.potential_energy();
        const double rise = (next - energy) / scale;
        worst_rise = std::max(worst_rise, rise);
        worst_identity =
            std::max(worst_identity, std::abs(next - energy - r.contact_work - r.wall_work) / scale);
        if (r.separating_points > 0 && e > 0)
          ++flagged;
        else
          worst_unflagged_rise = std::max(worst_unflagged_rise, rise);
        energy = next;
      }
      MESSAGE("e = " << e << ": worst relative rise in one step " << worst_rise << ", identity error "
                     << worst_identity << ", steps with separating active points " << flagged);
      CHECK(worst_identity <= 1e-10);
      // The energy never rises beyond the solver tolerance, for every e_n, e_t <= 1.
      CHECK(worst_rise <= 1e-6);
      CHECK(worst_unflagged_rise <= 1e-6);
    }
  }

  TEST_CASE("same inputs and seed give a bitwise identical trajectory; another seed does not") {
    auto run = [](std::uint64_t seed) {
      simulation_parameters p;
      p.time_step = 2e-4;
      p.seed = seed;
      simulation<> sim(p);
      fill_box(sim, 60, 11);
      for (int k = 0; k < 400; ++k) sim.step();
      std::vector<double> state;
      for (body::body_index b = 0; b < sim.bodies().size(); ++b) {
        state.push_back(sim.bodies().position(b).x());
        state.push_back(sim.bodies().position(b).y());
        state.push_back(sim.bodies().angle(b));
        state.push_back(sim.bodies().omega(b));
      }
      return state;
    };
    const auto a = run(5), b = run(5), c = run(6);
    REQUIRE(a.size() == b.size());
    CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
    CHECK(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)) != 0);
  }
}

TEST_SUITE("physics/validation") {
  namespace {
  std::string error_field(auto&& make) {
    try {
      make();
    } catch (const input_error& e) {
      return e.field();
    }
    return "(no error)";
  }
  }  // namespace

  TEST_CASE("bad input raises input_error naming the field") {
    CHECK(error_field([] {
            simulation_parameters p;
            p.time_step = 0;
            simulation<> sim(p);
          }) == "time_step");
    CHECK(error_field([] {
            simulation_parameters p;
            p.gravity.y() = std::nan("");
            simulation<> sim(p);
          }) == "gravity.y");
    CHECK(error_field([] { simulation<> sim({}, laws::signorini_coulomb{-0.1}); }) == "contact_law.mu");
    CHECK(error_field([] {
            simulation<> sim({}, laws::signorini_coulomb{.mu = 0.4, .wall_mu = std::nan("")});
          }) == "contact_law.wall_mu");
    CHECK(error_field([] {
            simulation<> sim({}, {}, restitution::weighted_mean{1.5, 0});
          }) == "restitution.e_n");
    CHECK(error_field([] {
            simulation<> sim({}, {}, restitution::weighted_mean{0, -0.5});
          }) == "restitution.e_t");
    CHECK(error_field([] {
            simulation<> sim;
            sim.add_body(testing::rectangle(1, 1), -2.0);
          }) == "body.density");
    CHECK(error_field([] {
            simulation<> sim;
            sim.add_body(testing::rectangle(1, 1), 1.0, {std::nan(""), 0});
          }) == "body.velocity.x");
    CHECK(error_field([] {
            simulation<> sim;
            sim.add_drum(body::drum_wall{{0, 0}, -1.0, 0, 0});
          }) == "drum.radius");
    CHECK(error_field([] {
            simulation_parameters p;
            p.theta = 0.2;
            simulation<> sim(p);
          }) == "theta");
    CHECK(error_field([] {
            simulation_parameters p;
            p.solver.max_iterations = 0;
            simulation<> sim(p);
          }) == "solver.max_iterations");
  }
}

// Forces applied to bodies (simulation::set_applied_force) and bodies made of wall material
// (simulation::set_wall_material): the two pieces of a load-controlled platen.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "physics_support.hpp"

using namespace cdbcm;
using geometry::vec2;

namespace {
struct bonded_config : default_config {
  using contact_law = laws::bonded_cell<>;
};
}  // namespace

TEST_SUITE("physics/applied_loads") {
  TEST_CASE("an applied force and torque accelerate a free body like gravity, and their work is its energy") {
    simulation_parameters p = testing::analytic_parameters(1e-3);
    p.gravity = {0, 0};
    simulation<> sim(p);
    const auto b = sim.add_body(testing::rectangle(0.02, 0.01), 1000);
    const vec2 force(3.0, -4.0);
    const double torque = 2e-3;
    sim.set_applied_force(b, force, torque);
    double work = 0;
    const int steps = 200;
    for (int k = 0; k < steps; ++k) work += sim.step().applied_work;
    const double t = steps * p.time_step, m = sim.bodies().mass(b), inertia = sim.bodies().inertia(b);
    // v = F t / m and omega = T t / I after any number of steps (the force enters every free
    // velocity; nothing else acts): exact to rounding.
    CHECK(sim.bodies().velocity(b).x() == doctest::Approx(force.x() * t / m).epsilon(1e-12));
    CHECK(sim.bodies().velocity(b).y() == doctest::Approx(force.y() * t / m).epsilon(1e-12));
    CHECK(sim.bodies().omega(b) == doctest::Approx(torque * t / inertia).epsilon(1e-12));
    // With theta = 1/2 the work over h (v- + v+) / 2 is exactly the kinetic energy gained.
    CHECK(work == doctest::Approx(sim.kinetic_energy()).epsilon(1e-12));
  }

  TEST_CASE("a body of wall material takes the walls' friction coefficient") {
    // No gravity: a block pressed onto a free, much heavier plank by an applied force, sliding on
    // it at v0. Friction 0.5 between bodies, none against walls.
    const auto run = [](bool wall_material) {
      simulation_parameters p = testing::analytic_parameters(1e-4);
      p.gravity = {0, 0};
      simulation<> sim(p, laws::signorini_coulomb{.mu = 0.5, .wall_mu = 0.0});
      const auto plank = sim.add_body(testing::rectangle(1.0, 0.02, {0, -0.01}), 1e5);
      const auto block = sim.add_body(testing::rectangle(0.03, 0.01, {0, 0.005}), 1000, {0.2, 0});
      if (wall_material) sim.set_wall_material(plank);
      CHECK(sim.wall_material(plank) == wall_material);
      const double press = 1.0;  // N/m
      sim.set_applied_force(block, {0, -press});
      const int steps = 500;
      for (int k = 0; k < steps; ++k) sim.step();
      const double t = steps * p.time_step;
      // The pair's vertical momentum is the applied impulse, whatever the contact did.
      const double vertical = sim.bodies().mass(block) * sim.bodies().velocity(block).y() +
                              sim.bodies().mass(plank) * sim.bodies().velocity(plank).y();
      CHECK(vertical == doctest::Approx(-press * t).epsilon(1e-9));
      struct slid {
        double block_vx, plank_vx, friction_loss;  // m/s; friction_loss = mu N t / m
      };
      return slid{sim.bodies().velocity(block).x(), sim.bodies().velocity(plank).x(),
                  0.5 * press * t / sim.bodies().mass(block)};
    };
    const auto free = run(true);
    CHECK(free.block_vx == doctest::Approx(0.2).epsilon(1e-9));
    CHECK(std::abs(free.plank_vx) < 1e-12);
    const auto rubbing = run(false);
    // Sliding friction mu N decelerates the block (the plank, 1e5 times heavier per area, barely moves).
    CHECK(rubbing.block_vx == doctest::Approx(0.2 - rubbing.friction_loss).epsilon(0.02));
  }

  TEST_CASE("a force on a bonded cell, a ground body or a value that is not finite is refused by name") {
    simulation<> sim(testing::analytic_parameters());
    const auto b = sim.add_body(geometry::regular_polygon(6, 0.01, 0.0), 1000);
    const auto message = [&](auto&& call) {
      try {
        call();
      } catch (const input_error& e) {
        return std::string(e.what());
      }
      return std::string();
    };
    CHECK(message([&] { sim.set_applied_force(b + 7, {1, 0}); }).find("body.index") != std::string::npos);
    CHECK(message([&] {
            sim.set_applied_force(b, {std::nan(""), 0});
          }).find("body.force.x") != std::string::npos);
    CHECK(message([&] { sim.set_wall_material(b + 7); }).find("body.index") != std::string::npos);
    // A bonded cell: its fragment may be solved as one rigid body, which would not see the force.
    simulation<bonded_config> glued(testing::analytic_parameters());
    const auto lower = glued.add_body(testing::rectangle(0.01, 0.01, {0, -0.005}), 1000);
    const auto upper = glued.add_body(testing::rectangle(0.01, 0.01, {0, 0.005}), 1000);
    glued.add_bond(upper, lower, {-0.005, 0}, {0.005, 0});
    CHECK(message([&] { glued.set_applied_force(upper, {0, -1}); }).find("bonded cell") != std::string::npos);
    const auto loose = glued.add_body(testing::rectangle(0.01, 0.01, {0.05, 0.005}), 1000);
    CHECK_NOTHROW(glued.set_applied_force(loose, {0, -1}));
    // And the other way round: a body that carries a force is not glued.
    CHECK(message([&] {
            glued.add_bond(loose, upper, {0.045, 0.005}, {0.045, 0.0});
          }).find("bond.bodies") != std::string::npos);
  }
}

// The rotating drum: a block carried up by friction slips at the angle set by Coulomb and the
// centrifugal term; a charge of 500 pentagons settles into a cascading flow with a stable angle.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "cdbcm/simulation.hpp"
#include "cdbcm_scenarios/drum_fill.hpp"
#include "physics_support.hpp"

using namespace cdbcm;
using geometry::vec2;

namespace {
template <class Sim>
double bed_angle_degrees(const Sim& sim) {
  return scenarios::bed_angle_degrees(sim.bodies(), 0, sim.bodies().size());
}
}  // namespace

TEST_SUITE("physics/drum") {
  TEST_CASE("a block on the drum wall co-rotates until sin(phi) - mu cos(phi) = mu Omega^2 r / g") {
    simulation_parameters p = testing::analytic_parameters(2e-4);
    p.solver.tolerance = 1e-9;
    const double mu = 0.4, radius = 0.075, omega = 50 * 2 * std::numbers::pi / 60;
    simulation<> sim(p, laws::signorini_coulomb{mu});
    sim.add_drum(body::drum_wall{{0, 0}, radius, omega, 0});
    // A flat block (4 mm x 1 mm: too wide to tip) at the bottom of the drum, already turning with
    // it (started at rest it would slide all the way, never catching up with the wall).
    const double w = 4e-3, hgt = 1e-3;
    const double chord_depth = radius - std::sqrt(radius * radius - 0.25 * w * w);
    const vec2 centre(0, -radius + chord_depth + 0.5 * hgt);
    const auto b =
        sim.add_body(testing::rectangle(w, hgt, centre), 2030, geometry::cross(omega, centre), omega);
    // Sticking, the block turns with the drum (its polar angle grows at Omega); the slip angle is
    // where it first falls behind.
    double slip_angle = -1;
    bool co_rotating = false;
    vec2 last = sim.bodies().position(b);
    double previous_angle = std::atan2(last.x(), -last.y());
    for (int k = 0; k < 20000 && slip_angle < 0; ++k) {
      sim.step();
      const vec2 x = sim.bodies().position(b);
      const double angle = std::atan2(x.x(), -x.y());  // from the bottom, positive in the rotation sense
      const double rate = (angle - previous_angle) / p.time_step;
      if (std::abs(rate - omega) < 1e-3 * omega) co_rotating = true;
      // Onset of slip: every loaded point is on the Coulomb cone.
      bool sliding = sim.contacts().size() > 0;
      for (std::size_t c = 0; c < sim.contacts().size(); ++c) {
        const auto st = sim.contact_statuses()[c];
        if (sim.contacts()[c].r_n > 0)
          sliding = sliding && (st == laws::contact_status::slide_positive ||
                                st == laws::contact_status::slide_negative);
      }
      if (co_rotating && sliding) slip_angle = angle;
      previous_angle = angle;
      last = x;
    }
    REQUIRE(slip_angle > 0);
    const double r = last.norm();
    // Solve sin(phi) - mu cos(phi) = mu Omega^2 r / g for phi by bisection.
    const double rhs = mu * omega * omega * r / 9.81;
    double lo = 0, hi = std::numbers::pi / 2;
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      (std::sin(mid) - mu * std::cos(mid) < rhs ? lo : hi) = mid;
    }
    const double expected = lo * 180 / std::numbers::pi;
    MESSAGE("slip angle " << slip_angle * 180 / std::numbers::pi << " deg, expected " << expected << " deg");
    // The block's two vertices touch the arc 1.5 degrees either side of its centre, which shifts
    // the onset by a fraction of a degree; the time step resolves the angle to Omega h = 0.06 deg.
    CHECK(slip_angle * 180 / std::numbers::pi == doctest::Approx(expected).epsilon(0.03));
  }

  TEST_CASE("a charge of 300 pentagons is lifted by the turning drum and cascades down its free surface") {
    const simulation_parameters p = scenarios::drum_flow_parameters();
    simulation<> sim(p, laws::signorini_coulomb{0.4});
    scenarios::drum_fill_spec spec;
    spec.particles = 300;
    scenarios::fill_drum(sim, spec);
    const double period = 60.0 / spec.drum_rpm;
    const int steps_per_rev = static_cast<int>(std::lround(period / p.time_step));
    for (int k = 0; k < steps_per_rev / 2; ++k) sim.step();
    double angle_sum = 0, x_sum = 0, max_speed = 0;
    int samples = 0;
    for (int k = 0; k < steps_per_rev / 2; ++k) {
      sim.step();
      if (k % 50 == 0) {
        angle_sum += bed_angle_degrees(sim);
        double x = 0, total = 0;
        for (body::body_index b = 0; b < sim.bodies().size(); ++b) {
          x += sim.bodies().area(b) * sim.bodies().position(b).x();
          total += sim.bodies().area(b);
          max_speed = std::max(max_speed, sim.bodies().velocity(b).norm());
        }
        x_sum += x / total;
        ++samples;
      }
    }
    const double angle = angle_sum / samples, x_centre = x_sum / samples;
    MESSAGE("mean free-surface angle " << angle << " deg, centre of mass x " << x_centre * 1e3 << " mm");
    // Counter-clockwise rotation lifts the bed on the right: a positive angle and centre shifted
    // to x > 0, while no particle moves faster than the wall (Omega R = 0.39 m/s) by much.
    CHECK(angle > 10);
    CHECK(angle < 50);
    CHECK(x_centre > 0);
    CHECK(max_speed < 3 * spec.drum_rpm * 2 * std::numbers::pi / 60 * spec.drum_radius);
  }

  TEST_CASE("500 pentagons with a rough drum wall settle into a cascading flow with a stable angle") {
    // With the particles' own mu = 0.4 on the smooth wall, a charge this thin (10 % of the drum)
    // slips on the wall as a block and surges: the wall slip angle (26 deg, test above) is below the
    // dynamic angle of the bed. wall_mu = 0.8 locks the charge to the wall, as lifters or a rough
    // liner do, and the bed cascades.
    const simulation_parameters p = scenarios::drum_flow_parameters();
    simulation<> sim(p, laws::signorini_coulomb{.mu = 0.4, .wall_mu = 0.8});
    scenarios::drum_fill_spec spec;
    spec.particles = 500;
    scenarios::fill_drum(sim, spec);
    const double period = 60.0 / spec.drum_rpm;
    const int steps_per_rev = static_cast<int>(std::lround(period / p.time_step));
    for (int k = 0; k < steps_per_rev; ++k) sim.step();  // the flow forms within one revolution
    std::vector<double> angles;
    for (int k = 0; k < steps_per_rev; ++k) {
      sim.step();
      if (k % 40 == 0) angles.push_back(bed_angle_degrees(sim));
    }
    double mean = 0;
    for (double a : angles) mean += a;
    mean /= static_cast<double>(angles.size());
    double var = 0;
    for (double a : angles) var += (a - mean) * (a - mean);
    const double spread = std::sqrt(var / static_cast<double>(angles.size()));
    MESSAGE("dynamic angle " << mean << " deg, standard deviation " << spread << " deg over one revolution");
    // Angular frictional particles flow at dynamic angles of 25-50 degrees; a steady cascade keeps
    // its angle within a few degrees (the surging smooth-wall bed swings by more than 40).
    CHECK(mean > 25);
    CHECK(mean < 50);
    CHECK(spread < 3);
  }
}

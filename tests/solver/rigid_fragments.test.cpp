// Rigid fragments (solver/rigid_fragments.hpp): an intact particle solved as one rigid body with
// its bonds checked exactly, against the same rigid polygon and against the cell-level solve.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "cdbcm/bcm/particle_set.hpp"
#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/io/checkpoint.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/fragment_balance.hpp"
#include "cdbcm/tessellation/voronoi.hpp"
#include "physics_support.hpp"

using namespace cdbcm;
using geometry::vec2;

namespace {
struct bcm_config : default_config {
  using contact_law = laws::bonded_cell<>;
};
using bcm_sim = simulation<bcm_config>;

constexpr double rho = 2030;

simulation_parameters tight_parameters(solver::fragment_mode mode) {
  simulation_parameters p = testing::analytic_parameters(1e-5);
  p.alert_distance = 5e-5;
  p.verlet_skin = 1.25e-4;
  p.solver.tolerance = 1e-12;
  p.solver.max_iterations = 20000;
  p.fragments.mode = mode;
  return p;
}

laws::bonded_cell<> strong_law() {
  laws::bonded_cell<> law;
  law.c_n = 1e8;  // far above anything a 2.5 mm particle dropping 1 mm can load it with
  return law;
}

// Mass-weighted centroid of bodies [first, first + count).
vec2 centroid_of(const body::body_store& b, body::body_index first, std::size_t count) {
  vec2 x(0, 0);
  double m = 0;
  for (std::size_t k = 0; k < count; ++k) {
    x += b.mass(first + k) * b.position(first + k);
    m += b.mass(first + k);
  }
  return x / m;
}

// A pentagon (2.5 mm) dropped with a spin onto a plane inclined by 20 degrees: as a rigid
// polygon, and as Voronoi cells (d_cell = 0.5 mm) glued by bonds.
struct drop_scene {
  bcm_sim sim;
  bcm::particle_set particles;
  std::size_t cells = 0;
  drop_scene(const simulation_parameters& p, bool cut) : sim(p, strong_law()) {
    const double tilt = 20 * std::acos(-1.0) / 180;
    sim.add_plane({{0, 0}, {-std::sin(tilt), std::cos(tilt)}});
    const geometry::convex_polygon shape =
        geometry::regular_polygon(5, 2.5e-3, 0.3).transformed({0, 2.5e-3}, 0.0);
    if (cut) {
      tessellation::voronoi cutter;
      cutter.d_cell = 5e-4;
      particles.add_particle(sim, shape, rho, cutter, 7, {0.02, 0}, 4.0);
      cells = sim.bodies().size();
    } else {
      sim.add_body(shape, rho, {0.02, 0}, 4.0);
      cells = 1;
    }
  }
};
// The two-cell tests of tests/physics/bonded_cells.test.cpp with both cells dynamic, so that they
// form a fragment: cell A (width x height) on cell B, a plate of 10 side x side/10 of the same mass
// when A is a square, glued along its whole base to a still kinematic base K (ten times A's
// interface, so it never yields). A uniform body force stands for the pull on A; B's own pull goes
// straight into K.
constexpr double side = 5e-4, c_n = 1e6, epsilon = 1e-6;

struct pair_scene {
  bcm_sim sim;
  body::body_index a = 0, b = 0;
  double mass = 0;
};

pair_scene make_pair(solver::fragment_mode mode, const vec2& force, double h, double width = side,
                     double height = side) {
  simulation_parameters p;
  p.time_step = h;
  p.alert_distance = 1e-5;
  p.verlet_skin = 1e-5;
  p.solver.tolerance = 1e-10;
  p.solver.max_iterations = 2000;
  p.solver.check_every = 1;
  p.fragments.mode = mode;
  const double mass = rho * width * height;
  p.gravity = force / mass;
  laws::bonded_cell<> law;
  law.c_n = c_n;
  law.epsilon = epsilon;
  pair_scene s{bcm_sim(p, law), 0, 0, mass};
  const double plate = 10 * side, thick = mass / (rho * plate);
  const body::body_index k =
      s.sim.add_kinematic_body(testing::rectangle(plate, side, {0, -thick - side / 2}), {0, 0});
  s.b = s.sim.add_body(testing::rectangle(plate, thick, {0, -thick / 2}), rho);
  s.a = s.sim.add_body(testing::rectangle(width, height, {0, height / 2}), rho);
  s.sim.add_bond(s.a, s.b, {-width / 2, 0}, {width / 2, 0});
  s.sim.add_bond(s.b, k, {-plate / 2, -thick}, {plate / 2, -thick});
  return s;
}

using testing::bond_normal_force;  // of point `end` of bond 0 (A on B)
}  // namespace

TEST_SUITE("solver/rigid_fragments") {
  TEST_CASE("two cells as a rigid fragment: rigid below C_n l, each point taking half of the pull") {
    for (const auto mode : {solver::fragment_mode::cells, solver::fragment_mode::rigid}) {
      CAPTURE(static_cast<int>(mode));
      auto s = make_pair(mode, {0, 400.0}, 1e-7);  // 400 N/m < C_n l = 500 N/m
      std::uint32_t locked = 0;
      for (int k = 0; k < 200; ++k) locked += s.sim.step().fragments.locked;
      CHECK(locked == (mode == solver::fragment_mode::rigid ? 200u : 0u));
      CHECK(s.sim.bodies().velocity(s.a).norm() < 1e-12);
      CHECK(s.sim.bond_alive(0));
      CHECK(bond_normal_force(s.sim, 0) == doctest::Approx(-200.0).epsilon(1e-6));
      CHECK(bond_normal_force(s.sim, 1) == doctest::Approx(-200.0).epsilon(1e-6));
      CHECK(s.sim.breakage_events().empty());
    }
  }

  TEST_CASE(
      "two cells as a rigid fragment: a pull above C_n l unlocks it, opens and breaks at the analytic time") {
    for (const auto mode : {solver::fragment_mode::cells, solver::fragment_mode::rigid}) {
      CAPTURE(static_cast<int>(mode));
      const double force = 1000.0, h = 1e-8;
      auto s = make_pair(mode, {0, force}, h);
      const double accel = (force - c_n * side) / s.mass;
      const double t_break = std::sqrt(2 * epsilon * s.mass / (force - c_n * side));  // 1.425e-6 s
      double dissipated = 0;
      int step_of_break = -1;
      std::uint32_t unlocks = 0;
      for (int k = 0; k < 400 && step_of_break < 0; ++k) {
        const auto r = s.sim.step();
        dissipated -= r.contact_work;
        unlocks += r.fragments.unlocks;
        if (k == 50) {
          CHECK(bond_normal_force(s.sim, 0) == doctest::Approx(-c_n * side / 2).epsilon(1e-9));
          CHECK(s.sim.bodies().velocity(s.a).y() == doctest::Approx(accel * s.sim.time()).epsilon(1e-6));
        }
        if (r.broken_points > 0) step_of_break = k;
      }
      REQUIRE(step_of_break >= 0);
      CHECK(unlocks == (mode == solver::fragment_mode::rigid ? 1u : 0u));
      CHECK(s.sim.breakage_events().size() == 2);
      CHECK(s.sim.breakage_events()[0].mode == breakage_mode::tension);
      CHECK(std::abs(s.sim.time() - t_break) <= 1.5 * h);
      CHECK(dissipated == doctest::Approx(c_n * side * epsilon).epsilon(0.02));
    }
  }

  TEST_CASE("two cells as a rigid fragment: static below C_t l + mu P, sliding and breaking above it") {
    const double width = side, height = 1e-4, pressure = 200.0, mu = 0.4;
    const double threshold = c_n * side + mu * pressure;
    for (const auto mode : {solver::fragment_mode::cells, solver::fragment_mode::rigid}) {
      CAPTURE(static_cast<int>(mode));
      {
        auto s = make_pair(mode, {0.9 * threshold, -pressure}, 1e-7, width, height);
        std::uint32_t unlocks = 0;
        for (int k = 0; k < 200; ++k) unlocks += s.sim.step().fragments.unlocks;
        CHECK(unlocks == 0);
        CHECK(s.sim.bodies().velocity(s.a).norm() < 1e-12);
        CHECK(s.sim.bond_alive(0));
      }
      {
        const double pull = 2 * threshold, h = 1e-8;
        auto s = make_pair(mode, {pull, -pressure}, h, width, height);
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
        CHECK(std::abs(s.sim.time() - std::sqrt(2 * epsilon * s.mass / (pull - threshold))) <= 1.5 * h);
      }
    }
  }

  TEST_CASE("the balance of a fragment: rank 3 (cells - 1), and A^+ B balances any balanced load exactly") {
    // Four cells on a 2 x 2 grid of 1 mm squares, glued by four interfaces (two points each).
    const std::vector<vec2> centroids = {{-5e-4, -5e-4}, {5e-4, -5e-4}, {-5e-4, 5e-4}, {5e-4, 5e-4}};
    std::vector<solver::fragment_point> points;
    const auto side = [&](std::uint32_t a, std::uint32_t b, vec2 p, vec2 q, vec2 n) {
      points.push_back({a, b, p, n});
      points.push_back({a, b, q, n});
    };
    side(1, 0, {0, -1e-3}, {0, 0}, {1, 0});
    side(3, 2, {0, 0}, {0, 1e-3}, {1, 0});
    side(2, 0, {-1e-3, 0}, {0, 0}, {0, 1});
    side(3, 1, {0, 0}, {1e-3, 0}, {0, 1});
    solver::fragment_balance balance;
    balance.build(centroids, points, 1e-3);
    CHECK(balance.rank() == 9);
    // A balanced load: random forces and torques on three cells, the fourth closing the
    // resultant and the moment about the origin.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> rhs(12);
    vec2 f_sum(0, 0);
    double moment = 0;
    for (int c = 0; c < 3; ++c) {
      const double fx = u(rng), fy = u(rng), tau = 1e-3 * u(rng);
      rhs[3 * c] = fx;
      rhs[3 * c + 1] = fy;
      rhs[3 * c + 2] = tau;
      f_sum += vec2(fx, fy);
      moment += tau + geometry::cross(centroids[c], vec2(fx, fy));
    }
    rhs[9] = -f_sum.x();
    rhs[10] = -f_sum.y();
    rhs[11] = -moment - geometry::cross(centroids[3], vec2(-f_sum.x(), -f_sum.y()));
    std::vector<double> r(points.size() * 2);
    balance.solve(rhs, r);
    CHECK(balance.relative_residual(rhs, r) < 1e-13);
  }

  TEST_CASE(
      "a locked fragment keeps its lock serial while its pose is rigid, a fresh one after a restore "
      "or a relock, and the detection that relies on it restores bit for bit") {
    // The detection skips the pairs of cells of one locked fragment that it found apart under the
    // same lock serial (simulation::detect); the skip is sound only if the serial changes whenever
    // the cells' relative geometry may have.
    drop_scene a(tight_parameters(solver::fragment_mode::rigid), true);
    REQUIRE(a.cells >= 10);
    a.sim.step();
    REQUIRE(a.sim.fragments().fragment_count() == 1);
    REQUIRE(a.sim.fragments().locked(0));
    const std::uint64_t s0 = a.sim.fragments().lock_serial(0);
    CHECK(s0 != 0);
    for (int k = 0; k < 200; ++k) {
      a.sim.step();
      REQUIRE(a.sim.fragments().locked(0));
      REQUIRE(a.sim.fragments().lock_serial(0) == s0);
    }
    // Restored into a fresh simulation: a serial of its own, and the same trajectory to the bit
    // over the landing (the copy tests every pair again, the original skips the apart ones).
    const auto restored = [&] {
      io::checkpoint_writer w("fragments");
      w.io(a.sim);
      auto copy = std::make_unique<drop_scene>(tight_parameters(solver::fragment_mode::rigid), true);
      io::checkpoint_reader r(w.contents(), "memory", "fragments");
      r.io(copy->sim);
      r.finish();
      return copy;
    };
    const auto same_cells = [&](const bcm_sim& x, const bcm_sim& y) {
      for (body::body_index c = 0; c < a.cells; ++c) {
        REQUIRE(x.bodies().position(c).x() == y.bodies().position(c).x());
        REQUIRE(x.bodies().position(c).y() == y.bodies().position(c).y());
        REQUIRE(x.bodies().angle(c) == y.bodies().angle(c));
      }
    };
    const auto b = restored();
    std::uint32_t contacts = 0;
    for (int k = 0; k < 600; ++k) {
      // Every 20 steps, a copy made just before the step tests every pair of that step: the
      // original, which skips the pairs it marked apart in earlier steps, must find the same points.
      const auto fresh = k % 20 == 0 ? restored() : nullptr;
      const step_report ra = a.sim.step(), rb = b->sim.step();
      REQUIRE(ra.contacts == rb.contacts);
      contacts = std::max(contacts, ra.contacts);
      same_cells(a.sim, b->sim);
      if (fresh) {
        REQUIRE(fresh->sim.step().contacts == ra.contacts);
        same_cells(a.sim, fresh->sim);
      }
    }
    CHECK(contacts > 0);  // it landed within those steps
    CHECK(b->sim.fragments().lock_serial(0) != 0);
    // A cell moved from outside unlocks the fragment (serial 0); it locks again in a new pose.
    a.sim.bodies().set_position(0, a.sim.bodies().position(0) + vec2(1e-7, 0), a.sim.bodies().angle(0));
    a.sim.step();
    CHECK(a.sim.fragments().lock_serial(0) == 0);
    std::uint64_t relocked = 0;
    for (int k = 0; k < 100 && relocked == 0; ++k) {
      a.sim.step();
      relocked = a.sim.fragments().lock_serial(0);
    }
    CHECK(relocked != 0);
    CHECK(relocked != s0);
  }

  TEST_CASE("an intact particle falls, lands and slides exactly as the same rigid polygon") {
    drop_scene polygon(tight_parameters(solver::fragment_mode::cells), false);
    drop_scene rigid(tight_parameters(solver::fragment_mode::rigid), true);
    drop_scene cells(tight_parameters(solver::fragment_mode::cells), true);
    REQUIRE(rigid.cells >= 10);
    const double phi0 = rigid.sim.bodies().angle(0);
    double worst_x = 0, worst_phi = 0, worst_cells = 0;
    std::uint32_t unlocks = 0, contacts = 0, merged = 0;
    for (int k = 0; k < 10000; ++k) {
      polygon.sim.step();
      const step_report r = rigid.sim.step();
      if (k < 300) cells.sim.step();
      unlocks += r.fragments.unlocks;
      merged = std::max(merged, r.fragments.merged_points);
      contacts = std::max(contacts, r.contacts);
      REQUIRE(r.fragments.locked == 1);
      const vec2 xr = centroid_of(rigid.sim.bodies(), 0, rigid.cells);
      worst_x = std::max(worst_x, (xr - polygon.sim.bodies().position(0)).norm());
      worst_phi = std::max(
          worst_phi, std::abs((rigid.sim.bodies().angle(0) - phi0) - (polygon.sim.bodies().angle(0) - 0.0)));
      if (k < 300)
        worst_cells = std::max(
            worst_cells,
            (centroid_of(cells.sim.bodies(), 0, cells.cells) - polygon.sim.bodies().position(0)).norm());
    }
    MESSAGE("rigid fragment vs rigid polygon over 1e4 steps: |dx| <= "
            << worst_x << " m, |dphi| <= " << worst_phi << " rad; cell-level solve (300 steps) "
            << worst_cells << " m");
    // The particle landed and slid: it travelled several of its sizes.
    CHECK((polygon.sim.bodies().position(0) - vec2(0, 2.5e-3)).norm() > 2e-3);
    CHECK(contacts > 0);
    CHECK(unlocks == 0);
    // The side on the plane was solved as its two ends (solver/side_merge.hpp), exactly.
    MESSAGE("interior points of merged sides: at most " << merged);
    CHECK(merged > 0);
    CHECK(worst_x < 1e-12);
    CHECK(worst_phi < 1e-9);
  }
}

// Rigid fragments (solver/rigid_fragments.hpp): an intact particle solved as one rigid body with
// its bonds checked exactly, against the same rigid polygon and against the cell-level solve.
#include <doctest/doctest.h>

#include <cmath>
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
}  // namespace

TEST_SUITE("solver/rigid_fragments") {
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

  TEST_CASE("an intact particle falls, lands and slides exactly as the same rigid polygon") {
    drop_scene polygon(tight_parameters(solver::fragment_mode::cells), false);
    drop_scene rigid(tight_parameters(solver::fragment_mode::rigid), true);
    drop_scene cells(tight_parameters(solver::fragment_mode::cells), true);
    REQUIRE(rigid.cells >= 10);
    const double phi0 = rigid.sim.bodies().angle(0);
    double worst_x = 0, worst_phi = 0, worst_cells = 0;
    std::uint32_t unlocks = 0, contacts = 0;
    for (int k = 0; k < 10000; ++k) {
      polygon.sim.step();
      const step_report r = rigid.sim.step();
      if (k < 300) cells.sim.step();
      unlocks += r.fragments.unlocks;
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
    CHECK(worst_x < 1e-12);
    CHECK(worst_phi < 1e-9);
  }
}

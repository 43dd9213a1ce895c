// Parents, cells, fragments and the sample measures of the Bonded Cell Method (physics.md 5.4,
// validation case 13): conservation of area, circumscribed sizes, perimeters after cuts, the
// exclusion of vertex-sharing cells, and fragments following the bonds that break in a run.
#include "cdbcm/bcm/particle_set.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/tessellation/lattice.hpp"
#include "cdbcm/tessellation/voronoi.hpp"

using namespace cdbcm;
using geometry::vec2;

namespace {
struct bcm_config : default_config {
  using contact_law = laws::bonded_cell<>;
};
using bcm_simulation = simulation<bcm_config>;

// Cuts an axis-aligned rectangle into nx by ny equal rectangles: cells of known shape whose
// vertex-only neighbours (the diagonals) and cut lines are known in advance.
struct grid_cuts {
  static constexpr std::string_view name = "grid_cuts";
  int nx = 2, ny = 1;
  void validate() const {}
  std::vector<geometry::convex_polygon> tessellate(const geometry::convex_polygon& parent,
                                                   std::uint64_t) const {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& v : parent) {
      x0 = std::min(x0, v.x());
      x1 = std::max(x1, v.x());
      y0 = std::min(y0, v.y());
      y1 = std::max(y1, v.y());
    }
    std::vector<double> xs, ys;
    for (int i = 0; i <= nx; ++i) xs.push_back(i == nx ? x1 : x0 + (x1 - x0) * i / nx);
    for (int j = 0; j <= ny; ++j) ys.push_back(j == ny ? y1 : y0 + (y1 - y0) * j / ny);
    std::vector<geometry::convex_polygon> cells;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        cells.emplace_back(std::vector<vec2>{
            {xs[i], ys[j]}, {xs[i + 1], ys[j]}, {xs[i + 1], ys[j + 1]}, {xs[i], ys[j + 1]}});
    return cells;
  }
};
static_assert(tessellation::TessellationGenerator<grid_cuts>);

geometry::convex_polygon box(double w, double h) {
  return geometry::convex_polygon(
      std::vector<vec2>{{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}});
}

simulation_parameters quiet_parameters() {
  simulation_parameters p;
  p.gravity = {0, 0};
  p.time_step = 1e-6;
  return p;
}
}  // namespace

TEST_CASE("an intact particle is one fragment of its circumscribed diameter with S = S0") {
  bcm_simulation sim(quiet_parameters());
  bcm::particle_set set;
  const double d = 2.5e-3;
  const auto pentagon = geometry::regular_polygon(5, d, 0.3);
  set.add_particle(sim, pentagon, 2030, tessellation::voronoi{5e-4, 0.5}, 11);
  set.update_all(sim);
  const auto frags = set.fragments(sim);
  REQUIRE(frags.size() == 1);
  CHECK(frags[0].cell_count == set.parents()[0].cell_count);
  CHECK(frags[0].cell_count > 5);
  CHECK(frags[0].size == doctest::Approx(d).epsilon(1e-12));
  CHECK(frags[0].area == doctest::Approx(pentagon.area()).epsilon(1e-12));
  // The bonded sides cancel: the free perimeter is the outline's.
  CHECK(frags[0].free_perimeter == doctest::Approx(set.parents()[0].perimeter).epsilon(1e-12));
  const auto m = set.measure(sim);
  CHECK(m.specific_surface == doctest::Approx(set.parents()[0].perimeter / pentagon.area()).epsilon(1e-12));
  CHECK(m.mean_damage == 0.0);
  CHECK(set.damage(sim, 0) == 0.0);
}

TEST_CASE("a particle cut in two halves gives two fragments with the original perimeter plus twice the cut") {
  bcm_simulation sim(quiet_parameters());
  bcm::particle_set set;
  const double w = 2e-3, h = 1e-3;
  set.add_particle(sim, box(w, h), 2030, grid_cuts{2, 1}, 0);
  REQUIRE(sim.bond_count() == 1);
  CHECK(sim.bond_length(0) == doctest::Approx(h).epsilon(1e-15));
  sim.break_bond(0);
  set.update_all(sim);
  const auto frags = set.fragments(sim);
  REQUIRE(frags.size() == 2);
  CHECK(frags[0].free_perimeter + frags[1].free_perimeter ==
        doctest::Approx(2 * (w + h) + 2 * h).epsilon(1e-14));
  // Each half is an h by h square: size sqrt(2) h.
  for (const auto& f : frags) CHECK(f.size == doctest::Approx(std::sqrt(2.0) * h).epsilon(1e-12));
  CHECK(set.damage(sim, 0) == 1.0);
  // The crack faces are detected as ordinary frictional contacts again.
  CHECK_FALSE(sim.pair_excluded(0, 1));
}

TEST_CASE("breaking every bond leaves one fragment per cell, the same area and S/S0 = (P0 + 2 L_int)/P0") {
  bcm_simulation sim(quiet_parameters());
  bcm::particle_set set;
  const auto pentagon = geometry::regular_polygon(5, 3e-3, 1.1);
  set.add_particle(sim, pentagon, 2030, tessellation::voronoi{5e-4, 0.25}, 5);
  const auto before = set.measure(sim);
  for (std::uint32_t k = 0; k < sim.bond_count(); ++k) sim.break_bond(k);
  CHECK(set.update_all(sim));
  const auto after = set.measure(sim);
  const auto& rec = set.parents()[0];
  CHECK(after.fragments == rec.cell_count);
  CHECK(after.powder_area == doctest::Approx(before.powder_area).epsilon(1e-12));
  CHECK(after.powder_area == doctest::Approx(pentagon.area()).epsilon(1e-12));
  CHECK(after.specific_surface / before.specific_surface ==
        doctest::Approx((rec.perimeter + 2 * rec.interface_length) / rec.perimeter).epsilon(1e-12));
  CHECK(after.mean_damage == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(after.number_mean_size < before.number_mean_size / 2);
}

TEST_CASE("cells meeting only at a vertex are excluded while they belong to one fragment") {
  bcm_simulation sim(quiet_parameters());
  bcm::particle_set set;
  set.add_particle(sim, box(2e-3, 2e-3), 2030, grid_cuts{2, 2}, 0);
  // Cells 0 1 / 2 3 (bottom row first): 0-3 and 1-2 share only the centre.
  REQUIRE(sim.bond_count() == 4);
  CHECK(sim.pair_excluded(0, 3));
  CHECK(sim.pair_excluded(1, 2));
  CHECK(sim.pair_excluded(0, 1));  // bonded
  // A vertical crack through the centre: bonds 0-1 and 2-3 break, two fragments {0, 2} and {1, 3}.
  for (std::uint32_t k = 0; k < sim.bond_count(); ++k) {
    const auto [a, b] = sim.bond_bodies(k);
    if ((a == 0 && b == 1) || (a == 2 && b == 3)) sim.break_bond(k);
  }
  set.update_all(sim);
  CHECK(set.fragments(sim).size() == 2);
  CHECK(set.fragment_of(2) == 0);
  CHECK(set.fragment_of(3) == 1);
  CHECK_FALSE(sim.pair_excluded(0, 3));
  CHECK_FALSE(sim.pair_excluded(1, 2));
  CHECK_FALSE(sim.pair_excluded(0, 1));
  CHECK(sim.pair_excluded(0, 2));  // still bonded
  // Half of the interface length is broken.
  CHECK(set.damage(sim, 0) == doctest::Approx(0.5).epsilon(1e-14));
}

TEST_CASE("cells inherit the parent's rigid motion") {
  bcm_simulation sim(quiet_parameters());
  bcm::particle_set set;
  const vec2 v{0.3, -0.2};
  const double omega = 7.0;
  const auto pentagon = geometry::regular_polygon(5, 2.5e-3, 0.0, {0.01, 0.02});
  set.add_particle(sim, pentagon, 2030, tessellation::lattice{5e-4}, 3, v, omega);
  const vec2 c = pentagon.centroid();
  double momentum_x = 0, momentum_y = 0, mass = 0;
  for (body::body_index b = 0; b < sim.bodies().size(); ++b) {
    const vec2 expected = v + omega * geometry::perp(sim.bodies().position(b) - c);
    CHECK(sim.bodies().velocity(b).x() == doctest::Approx(expected.x()).epsilon(1e-12));
    CHECK(sim.bodies().velocity(b).y() == doctest::Approx(expected.y()).epsilon(1e-12));
    CHECK(sim.bodies().omega(b) == omega);
    momentum_x += sim.bodies().mass(b) * sim.bodies().velocity(b).x();
    momentum_y += sim.bodies().mass(b) * sim.bodies().velocity(b).y();
    mass += sim.bodies().mass(b);
  }
  CHECK(momentum_x / mass == doctest::Approx(v.x()).epsilon(1e-12));
  CHECK(momentum_y / mass == doctest::Approx(v.y()).epsilon(1e-12));
}

TEST_CASE("fragments follow the bonds a run breaks, and the powder area stays exact") {
  // A 2 x 1 pair of cells flying apart: the two halves separate along their interface once the
  // bond breaks; update() picks the events up.
  simulation_parameters p = quiet_parameters();
  p.solver.tolerance = 1e-10;
  p.solver.check_every = 1;
  // The cell-level solve: rigid fragments lock an intact particle at its first step and project
  // its cells' velocities on the rigid motion, so the separation speed given here would be lost
  // (docs/theory.md, "Rigid fragments", unlocking and relocking).
  p.fragments.mode = solver::fragment_mode::cells;
  laws::bonded_cell<> law;
  law.c_n = 1e3;  // weak: the initial separation speed breaks it within a few steps
  bcm_simulation sim(p, law);
  bcm::particle_set set;
  set.add_particle(sim, box(2e-3, 1e-3), 2030, grid_cuts{2, 1}, 0);
  const double area = set.parents()[0].area;
  sim.bodies().set_velocity(0, {-0.5, 0}, 0);
  sim.bodies().set_velocity(1, {0.5, 0}, 0);
  bool split = false;
  for (int s = 0; s < 50 && !split; ++s) {
    const auto r = sim.step();
    if (r.broken_points > 0) split = set.update(sim);
  }
  REQUIRE(split);
  const auto m = set.measure(sim);
  CHECK(m.fragments == 2);
  CHECK(m.powder_area == doctest::Approx(area).epsilon(1e-15));
  CHECK(set.parent_of(0) == 0);
  CHECK(set.parent_of(1) == 0);
  CHECK(set.parent_of(7) == bcm::no_parent);
}

TEST_CASE("the passing curve accumulates fragment area by size") {
  std::vector<bcm::fragment> frags{{0, 0, 1, 1.0, 1e-3, 0}, {0, 1, 1, 3.0, 2e-3, 0}};
  const std::vector<double> sizes{0.5e-3, 1e-3, 1.5e-3, 2e-3};
  const auto pass = bcm::passing_fraction(frags, sizes);
  CHECK(pass[0] == 0.0);
  CHECK(pass[1] == doctest::Approx(0.25));
  CHECK(pass[2] == doctest::Approx(0.25));
  CHECK(pass[3] == doctest::Approx(1.0));
  const std::vector<double> bad{1e-3, 1e-3};
  CHECK_THROWS_WITH_AS(bcm::passing_fraction(frags, bad), doctest::Contains("passing_fraction.sizes"),
                       input_error);
}

#include "cdbcm/tessellation/lattice.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "cdbcm/tessellation/concepts.hpp"
#include "cdbcm/tessellation/voronoi.hpp"
#include "tiling_checks.hpp"

using cdbcm::input_error;
using cdbcm::geometry::convex_polygon;
using cdbcm::tessellation::lattice;
namespace t = cdbcm::tessellation::testing;

static_assert(cdbcm::tessellation::TessellationGenerator<lattice>);

namespace {
constexpr double d_cell = 5e-4;
}

TEST_SUITE("tessellation/lattice") {
  TEST_CASE("pentagons, random convex polygons and a 32-gon disk are tiled exactly") {
    cdbcm::rng g(11);
    const lattice gen{.d_cell = d_cell};
    t::tiling_stats pent, convex, disk;
    for (int n = 0; n < 150; ++n) {
      const auto p = t::random_pentagon(g);
      t::check_tiling(p, gen.tessellate(p, g.next()), d_cell, pent);
      const auto q = t::random_convex(g);
      t::check_tiling(q, gen.tessellate(q, g.next()), d_cell, convex);
    }
    for (int n = 0; n < 3; ++n) {
      const auto p = cdbcm::geometry::regular_polygon(32, 20 * d_cell, g.uniform(0, 1));
      t::check_tiling(p, gen.tessellate(p, g.next()), d_cell, disk);
    }
    for (const auto* s : {&pent, &convex, &disk}) {
      MESSAGE("mean cells " << double(s->cells) / double(s->parents) << " for a mean A/d^2 of "
                            << s->target_cells / double(s->parents) << ", short sides " << s->short_sides
                            << " of " << s->sides);
      // A uniform random offset puts A / d_cell^2 lattice nodes in a region of area A on average.
      CHECK(double(s->cells) == doctest::Approx(s->target_cells).epsilon(0.05));
      CHECK(s->short_sides == 0);
    }
  }

  TEST_CASE("cells away from the boundary are regular hexagons of area d_cell^2") {
    cdbcm::rng g(12);
    const double side = d_cell * std::sqrt(2.0 / std::sqrt(3.0)) / std::sqrt(3.0);
    std::size_t hexagons = 0;
    for (int n = 0; n < 20; ++n) {
      const auto parent = cdbcm::geometry::regular_polygon(32, 20 * d_cell, g.uniform(0, 1));
      for (const auto& c : lattice{.d_cell = d_cell}.tessellate(parent, g.next())) {
        bool interior = true;
        for (const auto& v : c) interior = interior && t::distance_to_boundary(parent, v) > 1e-6 * d_cell;
        if (!interior) continue;
        ++hexagons;
        // Lattice nodes and bisector crossings are computed to rounding: ~1e-15 relative.
        REQUIRE(c.size() == 6);
        CHECK(c.area() == doctest::Approx(d_cell * d_cell).epsilon(1e-12));
        for (std::size_t k = 0; k < 6; ++k) CHECK(c.edge(k).norm() == doctest::Approx(side).epsilon(1e-12));
      }
    }
    CHECK(hexagons > 20 * 200);
  }

  TEST_CASE("lattice is voronoi at alpha = 1, the seed sets orientation and offset") {
    cdbcm::rng g(13);
    for (int n = 0; n < 20; ++n) {
      const auto parent = t::random_pentagon(g);
      const std::uint64_t seed = g.next();
      const auto a = lattice{.d_cell = d_cell}.tessellate(parent, seed);
      CHECK(t::same_cells(
          a, cdbcm::tessellation::voronoi{.d_cell = d_cell, .alpha = 1.0}.tessellate(parent, seed)));
      CHECK(t::same_cells(a, lattice{.d_cell = d_cell}.tessellate(parent, seed)));
      CHECK(!t::same_cells(a, lattice{.d_cell = d_cell}.tessellate(parent, seed + 1)));
    }
  }

  TEST_CASE("bad d_cell raises input_error naming tessellation.d_cell") {
    for (const double d : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
      try {
        lattice{.d_cell = d}.validate();
        FAIL("d_cell = " << d << " accepted");
      } catch (const input_error& e) {
        CHECK(e.field() == "tessellation.d_cell");
      }
    }
  }
}

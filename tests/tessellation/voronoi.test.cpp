#include "cdbcm/tessellation/voronoi.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cdbcm/tessellation/concepts.hpp"
#include "tiling_checks.hpp"

using cdbcm::input_error;
using cdbcm::geometry::convex_polygon;
using cdbcm::tessellation::voronoi;
namespace t = cdbcm::tessellation::testing;

static_assert(cdbcm::tessellation::TessellationGenerator<voronoi>);

namespace {
constexpr double d_cell = 5e-4;

/// Tessellates `count` parents from `make` at each alpha and checks every tiling property.
template <class Make>
t::tiling_stats check_many(Make make, int count, std::uint64_t seed) {
  cdbcm::rng g(seed);
  t::tiling_stats stats;
  for (const double alpha : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const voronoi gen{.d_cell = d_cell, .alpha = alpha};
    for (int n = 0; n < count; ++n) {
      const convex_polygon parent = make(g);
      t::check_tiling(parent, gen.tessellate(parent, g.next()), d_cell, stats);
    }
  }
  return stats;
}

void report(const std::string& what, const t::tiling_stats& s) {
  MESSAGE(what << ": " << s.parents << " parents, mean cells " << double(s.cells) / double(s.parents)
               << " for a mean A/d^2 of " << s.target_cells / double(s.parents) << ", short sides "
               << s.short_sides << " of " << s.sides);
}
}  // namespace

TEST_SUITE("tessellation/voronoi") {
  TEST_CASE("pentagons of 2-3 mm are tiled exactly, with whole shared sides and no tiny side") {
    const auto s = check_many(t::random_pentagon, 60, 1);
    report("pentagons", s);
    // The expected number of lattice nodes in a region of area A is A / d_cell^2 for a uniform
    // random offset, and the displaced seeds keep that count; 300 parents of about 15 cells give a
    // sampling error of about 1 %.
    CHECK(double(s.cells) == doctest::Approx(s.target_cells).epsilon(0.05));
    CHECK(s.short_sides == 0);
  }

  TEST_CASE("random convex polygons are tiled exactly") {
    const auto s = check_many(t::random_convex, 60, 2);
    report("random convex polygons", s);
    CHECK(double(s.cells) == doctest::Approx(s.target_cells).epsilon(0.15));
    // A collapse next to a hull corner is refused when it would make a neighbour reflex
    // (detail/cell_cleanup.hpp): about 1 side in a million stays short there.
    CHECK(double(s.short_sides) <= 1e-4 * double(s.sides));
  }

  TEST_CASE("a 32-gon disk of 20 d_cell is tiled exactly") {
    const auto s = check_many(
        [](cdbcm::rng& g) {
          return cdbcm::geometry::regular_polygon(32, 20 * d_cell, g.uniform(0, 1), {0.0, 0.0});
        },
        2, 3);
    report("32-gon disks", s);
    CHECK(double(s.cells) == doctest::Approx(s.target_cells).epsilon(0.05));
    CHECK(s.short_sides == 0);
  }

  TEST_CASE("cell counts per parent stay near A / d_cell^2") {
    // Per parent the count fluctuates with the lattice's offset and orientation (nodes near the
    // boundary fall in or out), by about the number of boundary cells' share: a few cells.
    cdbcm::rng g(4);
    double lo = INFINITY, hi = 0, dev2 = 0;
    const int parents = 200;
    for (int n = 0; n < parents; ++n) {
      const convex_polygon parent = t::random_pentagon(g);
      const double target = parent.area() / (d_cell * d_cell);
      const auto cells = voronoi{.d_cell = d_cell, .alpha = g.uniform()}.tessellate(parent, g.next());
      const double count = static_cast<double>(cells.size());
      CHECK(count >= 0.6 * target);
      CHECK(count <= 1.4 * target);
      lo = std::min(lo, count / target);
      hi = std::max(hi, count / target);
      dev2 += (count - target) * (count - target);
    }
    MESSAGE("count / (A / d_cell^2) in [" << lo << ", " << hi << "], rms deviation "
                                          << std::sqrt(dev2 / parents) << " cells");
  }

  TEST_CASE("the coefficient of variation of cell areas decreases as alpha grows") {
    // 200 regular pentagons of 2.5 mm, random orientation, d_cell = 0.5 mm (physics.md 7.12).
    double previous_mean = INFINITY, previous_pooled = INFINITY;
    for (const double alpha : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      cdbcm::rng g(5);
      const voronoi gen{.d_cell = d_cell, .alpha = alpha};
      double cv_sum = 0, sum = 0, sum2 = 0, cells = 0;
      const int parents = 200;
      for (int n = 0; n < parents; ++n) {
        const auto parent = cdbcm::geometry::regular_polygon(5, 2.5e-3, g.uniform(0, 7));
        const auto c = gen.tessellate(parent, g.next());
        cv_sum += t::area_cv(c);
        for (const auto& x : c) {
          sum += x.area();
          sum2 += x.area() * x.area();
          cells += 1;
        }
      }
      const double mean_cv = cv_sum / parents;
      const double mean = sum / cells;
      const double pooled_cv = std::sqrt(sum2 / cells - mean * mean) / mean;
      MESSAGE("alpha " << alpha << ": mean per-parent CV " << mean_cv << ", pooled CV " << pooled_cv
                       << ", mean cells " << cells / parents);
      CHECK(mean_cv < previous_mean);
      CHECK(pooled_cv < previous_pooled);
      previous_mean = mean_cv;
      previous_pooled = pooled_cv;
    }
  }

  TEST_CASE("the same seed gives identical cells, another seed different ones") {
    cdbcm::rng g(6);
    for (int n = 0; n < 20; ++n) {
      const convex_polygon parent = n % 2 ? t::random_pentagon(g) : t::random_convex(g);
      const voronoi gen{.d_cell = d_cell, .alpha = 0.5};
      const std::uint64_t seed = g.next();
      const auto a = gen.tessellate(parent, seed);
      CHECK(t::same_cells(a, gen.tessellate(parent, seed)));
      CHECK(!t::same_cells(a, gen.tessellate(parent, seed + 1)));
    }
  }

  TEST_CASE("a parent smaller than 1.5 d_cell^2 is a single cell") {
    const auto parent = cdbcm::geometry::regular_polygon(5, 0.9 * d_cell, 0.2);
    const auto cells = voronoi{.d_cell = d_cell}.tessellate(parent, 7);
    REQUIRE(cells.size() == 1);
    CHECK(t::same_cells(cells, {parent}));
  }

  TEST_CASE("bad parameters raise input_error naming the field and the value") {
    const auto parent = cdbcm::geometry::regular_polygon(5, 2.5e-3);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const double d : {0.0, -1e-4, nan, std::numeric_limits<double>::infinity()}) {
      const voronoi gen{.d_cell = d};
      try {
        gen.validate();
        FAIL("d_cell = " << d << " accepted");
      } catch (const input_error& e) {
        CHECK(e.field() == "tessellation.d_cell");
        CHECK(std::string(e.what()).find("got") != std::string::npos);
      }
      CHECK_THROWS_AS(gen.tessellate(parent, 1), input_error);
    }
    for (const double alpha : {-0.1, 1.5, nan}) {
      const voronoi gen{.alpha = alpha};
      try {
        gen.validate();
        FAIL("alpha = " << alpha << " accepted");
      } catch (const input_error& e) {
        CHECK(e.field() == "tessellation.alpha");
        CHECK(std::string(e.what()).find(cdbcm::detail::format_value(alpha)) != std::string::npos);
      }
      CHECK_THROWS_AS(gen.tessellate(parent, 1), input_error);
    }
    CHECK_NOTHROW(voronoi{.d_cell = 1e-3, .alpha = 0.0}.validate());
    CHECK_NOTHROW(voronoi{.d_cell = 1e-3, .alpha = 1.0}.validate());
  }
}

#include "cdbcm/geometry/intersection.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/clip.hpp"
#include "cdbcm/geometry/regular_polygon.hpp"
#include "random_shapes.hpp"

using cdbcm::geometry::convex_polygon;
using cdbcm::geometry::intersect;
using cdbcm::geometry::overlap_area;
using cdbcm::geometry::vec2;

namespace {
convex_polygon square(const vec2& lower_left, double side) {
  const vec2& o = lower_left;
  return convex_polygon{o, o + vec2(side, 0), o + vec2(side, side), o + vec2(0, side)};
}

/// a clipped successively by the supporting lines of b's sides: an independent route to a & b.
std::optional<convex_polygon> clip_by_sides(const convex_polygon& a, const convex_polygon& b) {
  std::vector<vec2> cur(a.begin(), a.end()), next;
  const double scale = cdbcm::geometry::clip_length_scale(a.vertices());
  for (std::size_t k = 0; k < b.size() && !cur.empty(); ++k) {
    cdbcm::geometry::clip_half_plane_into(cur, b[k], b.edge_normal(k), next, scale);
    std::swap(cur, next);
  }
  if (cur.empty()) return std::nullopt;
  return convex_polygon(std::move(cur));
}
}  // namespace

TEST_SUITE("geometry/intersection") {
  TEST_CASE("two unit squares offset by (0.5, 0.5) overlap in a square of area 0.25") {
    const auto a = square({0, 0}, 1), b = square({0.5, 0.5}, 1);
    const auto common = intersect(a, b);
    REQUIRE(common);
    CHECK(common->size() == 4);
    CHECK(std::abs(common->area() - 0.25) <= 1e-15);
    CHECK((common->centroid() - vec2(0.75, 0.75)).norm() <= 1e-15);
    CHECK(std::abs(overlap_area(a, b) - 0.25) <= 1e-15);
    CHECK(std::abs(overlap_area(b, a) - 0.25) <= 1e-15);
  }

  TEST_CASE("disjoint or merely touching polygons have no intersection") {
    const auto a = square({0, 0}, 1);
    CHECK_FALSE(intersect(a, square({2, 0}, 1)));                // apart
    CHECK_FALSE(intersect(a, square({1.5, -3}, 0.5)));           // boxes apart in both directions
    CHECK_FALSE(intersect(a, square({1, 0.2}, 1)));              // sharing part of a side
    CHECK_FALSE(intersect(a, square({1, 1}, 1)));                // sharing a corner
    const convex_polygon tri{{0.2, 1.4}, {0.9, 1.3}, {0.6, 2}};  // bounding boxes overlap, shapes do not
    CHECK_FALSE(intersect(convex_polygon{{0, 0}, {1, 0}, {0, 1}}, tri));
    CHECK(overlap_area(a, square({2, 0}, 1)) == 0.0);
    CHECK(overlap_area(a, square({1, 1}, 1)) == 0.0);
  }

  TEST_CASE("containment and identity") {
    const auto outer = cdbcm::geometry::regular_polygon(16, 15e-3, 0.2, {0.05, 0.02});
    const auto inner = cdbcm::geometry::regular_polygon(5, 2.5e-3, 1.0, {0.051, 0.019});
    const auto common = intersect(outer, inner);
    REQUIRE(common);
    CHECK(common->size() == inner.size());
    CHECK(common->area() == doctest::Approx(inner.area()).epsilon(1e-13));
    CHECK(overlap_area(inner, outer) == doctest::Approx(inner.area()).epsilon(1e-13));
    CHECK(overlap_area(outer, outer) == doctest::Approx(outer.area()).epsilon(1e-13));
  }

  TEST_CASE("a regular pentagon and its copy rotated by 36 degrees overlap in a regular decagon") {
    // The overlap is bounded by the 10 side lines, all at the pentagon's apothem r cos(pi/5) from
    // the common centre and 36 degrees apart: a regular decagon of area 10 apothem^2 tan(pi/10).
    const double d = 2.5e-3, r = d / 2;
    const auto p = cdbcm::geometry::regular_polygon(5, d, 0.3, {0.1, 0.2});
    const auto q = cdbcm::geometry::regular_polygon(5, d, 0.3 + std::numbers::pi / 5, {0.1, 0.2});
    const auto common = intersect(p, q);
    REQUIRE(common);
    CHECK(common->size() == 10);
    const double apothem = r * std::cos(std::numbers::pi / 5);
    CHECK(common->area() ==
          doctest::Approx(10 * apothem * apothem * std::tan(std::numbers::pi / 10)).epsilon(1e-12));
  }

  TEST_CASE("random pairs agree with clipping one by the sides of the other") {
    // Cells within 10 sizes of the origin and at least a tenth of their squared size in area, so
    // that rounding of the cut vertices (~eps |x| each) stays far below 1e-12 of the area.
    cdbcm::rng g(2025);
    int overlapping = 0;
    for (int k = 0; k < 2000; ++k) {
      const auto a = cdbcm::geometry::testing::random_fat_polygon(g, 1e-4, 1.0, 10);
      const double size = a.bounding_box().extent().maxCoeff();
      const vec2 c = cdbcm::geometry::testing::in_disk(g, a.centroid(), size);
      const auto b = cdbcm::geometry::testing::random_hull(
          g, c, size * cdbcm::geometry::testing::log_uniform(g, 0.3, 3));
      const auto boost_way = intersect(a, b);
      const auto clip_way = clip_by_sides(a, b);
      // Tiny overlaps (a corner grazing) can be a sliver for one route and not the other.
      const double area_boost = boost_way ? boost_way->area() : 0.0;
      const double area_clip = clip_way ? clip_way->area() : 0.0;
      CHECK(std::abs(area_boost - area_clip) <= 1e-12 * std::min(a.area(), b.area()));
      if (boost_way && clip_way && area_clip > 1e-6 * a.area()) {
        ++overlapping;
        CHECK(std::abs(area_boost - area_clip) <= 1e-12 * area_clip);
        CHECK((boost_way->centroid() - clip_way->centroid()).norm() <= 1e-12 * size);
        CHECK(std::abs(overlap_area(b, a) - area_boost) <= 1e-12 * area_clip);  // symmetric
      }
    }
    CHECK(overlapping > 1000);
  }

  TEST_CASE("the result is a valid convex polygon inside both operands") {
    cdbcm::rng g(6);
    for (int k = 0; k < 500; ++k) {
      const auto a = cdbcm::geometry::testing::random_polygon(g, 1e-4, 1.0);
      const double size = a.bounding_box().extent().maxCoeff();
      const auto b = cdbcm::geometry::testing::random_hull(
          g, cdbcm::geometry::testing::in_disk(g, a.centroid(), size), size);
      const auto common = intersect(a, b);
      if (!common) continue;
      CHECK(common->area() <= std::min(a.area(), b.area()) * (1 + 1e-12));
      for (const auto& v : *common) {
        CHECK(a.contains(v, 1e-12 * size));
        CHECK(b.contains(v, 1e-12 * size));
      }
    }
  }
}

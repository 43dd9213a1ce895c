#include "cdbcm/geometry/boost_adapt.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <type_traits>

#include "random_shapes.hpp"

namespace bg = boost::geometry;
using cdbcm::geometry::convex_polygon;
using cdbcm::geometry::ring;
using cdbcm::geometry::vec2;

TEST_SUITE("geometry/boost_adapt") {
  TEST_CASE("vec2 is a 2D cartesian Boost.Geometry point") {
    static_assert(std::is_same_v<bg::tag<vec2>::type, bg::point_tag>);
    static_assert(std::is_same_v<bg::coordinate_type<vec2>::type, double>);
    static_assert(std::is_same_v<bg::coordinate_system<vec2>::type, bg::cs::cartesian>);
    static_assert(bg::dimension<vec2>::value == 2);
    vec2 p(0, 0);
    bg::set<0>(p, 3.0);
    bg::set<1>(p, -4.0);
    CHECK(p.x() == 3.0);
    CHECK(p.y() == -4.0);
    CHECK(bg::get<1>(p) == -4.0);
    // 3-4-5 triangle: Pythagoras' distance is exact here.
    CHECK(bg::distance(vec2(0, 0), p) == 5.0);
  }

  TEST_CASE("convex_polygon is a counter-clockwise open ring") {
    static_assert(std::is_same_v<bg::tag<convex_polygon>::type, bg::ring_tag>);
    static_assert(bg::point_order<convex_polygon>::value == bg::counterclockwise);
    static_assert(bg::closure<convex_polygon>::value == bg::open);
    const convex_polygon square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
    CHECK(bg::num_points(square) == 4);  // open: no repeated closing vertex
    CHECK(bg::is_valid(square));
    // Boost's own perimeter closes the open ring: 4 sides of 2.
    CHECK(bg::perimeter(square) == doctest::Approx(8.0).epsilon(1e-15));
    // A clockwise reading of a counter-clockwise polygon would give a negative area.
    CHECK(bg::area(square) == doctest::Approx(4.0).epsilon(1e-15));
  }

  TEST_CASE(
      "bg::area and bg::centroid agree with convex_polygon on 1000 random polygons far from the origin") {
    // Sizes span 1e-4..1 m and centres sit up to 50 sizes from the origin. Boost's trapezoid
    // area sum (x1 + x2)(y1 - y2) loses about n eps |offset| / size relative accuracy (ours is
    // summed about the first vertex), about 1e-12 at the largest offsets for n ~ 20 vertices.
    cdbcm::rng g(2024);
    double worst_area = 0, worst_centroid = 0;
    for (int k = 0; k < 1000; ++k) {
      const double size = cdbcm::geometry::testing::log_uniform(g, 1e-4, 1.0);
      const double offset = size * cdbcm::geometry::testing::log_uniform(g, 1e-2, 50.0);
      const double phi = g.uniform(0, 2 * std::numbers::pi);
      const auto p =
          cdbcm::geometry::testing::random_hull(g, offset * vec2(std::cos(phi), std::sin(phi)), size);
      worst_area = std::max(worst_area, std::abs(bg::area(p) - p.area()) / p.area());
      vec2 c;
      bg::centroid(p, c);
      worst_centroid = std::max(worst_centroid, (c - p.centroid()).norm() / size);
    }
    MESSAGE("worst relative area difference " << worst_area << ", centroid " << worst_centroid);
    CHECK(worst_area <= 1e-12);
    CHECK(worst_centroid <= 1e-12);
  }

  TEST_CASE("bg::within, covered_by and intersects on convex_polygon") {
    const convex_polygon tri{{0, 0}, {4, 0}, {0, 4}};
    CHECK(bg::within(tri.centroid(), tri));
    CHECK(bg::within(vec2(1, 1), tri));
    CHECK_FALSE(bg::within(vec2(3, 3), tri));               // beyond the hypotenuse
    CHECK_FALSE(bg::within(vec2(2, 2), tri));               // on the hypotenuse: boundary is not within
    CHECK(bg::covered_by(vec2(2, 2), tri));                 // ... but is covered
    CHECK_FALSE(bg::within(vec2(-1e-9, 1), tri));           // just outside an edge
    const convex_polygon touching{{4, 0}, {5, 0}, {5, 1}};  // shares vertex (4, 0)
    const convex_polygon overlapping{{1, 1}, {5, 1}, {5, 5}};
    const convex_polygon apart{{3, 3}, {5, 3}, {5, 5}};
    CHECK(bg::intersects(tri, overlapping));
    CHECK(bg::intersects(tri, touching));
    CHECK_FALSE(bg::intersects(tri, apart));

    // Agreement with convex_polygon::contains on random points well off the boundary.
    cdbcm::rng g(11);
    for (int k = 0; k < 200; ++k) {
      const auto p = cdbcm::geometry::testing::random_polygon(g, 1e-3, 1.0);
      const double size = p.bounding_box().extent().maxCoeff();
      for (int m = 0; m < 20; ++m) {
        const vec2 q = cdbcm::geometry::testing::in_disk(g, p.centroid(), size);
        // Skip points within 1e-9 size of the boundary, where the two tests may round apart.
        if (p.contains(q, 1e-9) != p.contains(q, -1e-9)) continue;
        CHECK(bg::within(q, p) == p.contains(q));
      }
    }
  }

  TEST_CASE("bg::correct turns a clockwise ring counter-clockwise") {
    ring r{{0, 0}, {0, 1}, {2, 1}, {2, 0}};  // clockwise
    CHECK(bg::area(r) == doctest::Approx(-2.0).epsilon(1e-15));
    bg::correct(r);
    CHECK(bg::area(r) == doctest::Approx(2.0).epsilon(1e-15));
    CHECK(r.size() == 4);  // open ring: correct() does not append a closing point
    for (std::size_t k = 0; k < r.size(); ++k)
      CHECK(cdbcm::geometry::cross(r[(k + 1) % 4] - r[k], r[(k + 2) % 4] - r[(k + 1) % 4]) > 0);
  }

  TEST_CASE("to_ring and from_ring round-trip") {
    cdbcm::rng g(5);
    for (int k = 0; k < 100; ++k) {
      const auto p = cdbcm::geometry::testing::random_polygon(g, 1e-3, 1.0);
      const ring r = cdbcm::geometry::to_ring(p);
      REQUIRE(r.size() == p.size());
      const auto q = cdbcm::geometry::from_ring(r);
      REQUIRE(q.size() == p.size());
      for (std::size_t m = 0; m < p.size(); ++m) CHECK((q[m] - p[m]).norm() == 0.0);
    }
  }

  TEST_CASE(
      "from_ring drops the closing point, fixes orientation, and removes duplicates and collinear points") {
    // A clockwise, closed square of side 2 with an edge midpoint, a repeated vertex and a
    // near-duplicate (1e-15 m away, far below 1e-12 of the size).
    const ring r{{0, 0}, {0, 1}, {0, 2}, {2, 2}, {2, 2}, {2, 2 + 1e-15}, {2, 0}, {1, 0}, {0, 0}};
    const convex_polygon p = cdbcm::geometry::from_ring(r);
    CHECK(p.size() == 4);
    CHECK(p.area() == doctest::Approx(4.0).epsilon(1e-14));
    for (std::size_t k = 0; k < p.size(); ++k)
      CHECK(cdbcm::geometry::cross(p.edge(k), p.edge((k + 1) % 4)) > 0);
    // A collinear point one part in 1e11 off the line is still collinear for convex_polygon.
    const ring nearly{{0, 0}, {1, 1e-11}, {2, 0}, {2, 2}, {0, 2}};
    CHECK(cdbcm::geometry::from_ring(nearly).size() == 4);
  }

  TEST_CASE("from_ring rejects what is not a convex polygon") {
    const auto message = [](const ring& r) -> std::string {
      try {
        (void)cdbcm::geometry::from_ring(r);
      } catch (const cdbcm::input_error& e) {
        return e.what();
      }
      return "";
    };
    CHECK(message({{0, 0}, {1, 1}, {2, 2}, {3, 3}}).find("at least 3 vertices") != std::string::npos);
    CHECK(message({{0, 0}, {2, 0}, {1, 0.2}, {2, 2}, {0, 2}}).find("reflex") != std::string::npos);
    CHECK(message({{0, 0}, {1, 0}, {NAN, 1}}).find("ring point 2") != std::string::npos);
    CHECK(message({}).find("at least 3") != std::string::npos);
  }
}

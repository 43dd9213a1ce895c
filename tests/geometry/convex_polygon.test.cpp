#include "cdbcm/geometry/convex_polygon.hpp"

#include <doctest/doctest.h>

#include <numbers>
#include <string>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"

using cdbcm::geometry::convex_polygon;
using cdbcm::geometry::vec2;

namespace {
std::string message_of(std::vector<vec2> v) {
  try {
    convex_polygon p(std::move(v));
  } catch (const cdbcm::input_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_SUITE("geometry/convex_polygon") {
  TEST_CASE("rectangle: area, centroid, perimeter, polar moment b h (b^2 + h^2) / 12") {
    const double b = 3, h = 2;
    const convex_polygon r{{1, 1}, {1 + b, 1}, {1 + b, 1 + h}, {1, 1 + h}};
    CHECK(r.area() == doctest::Approx(b * h).epsilon(1e-14));
    CHECK(r.centroid().x() == doctest::Approx(1 + b / 2).epsilon(1e-14));
    CHECK(r.centroid().y() == doctest::Approx(1 + h / 2).epsilon(1e-14));
    CHECK(r.perimeter() == doctest::Approx(2 * (b + h)).epsilon(1e-14));
    CHECK(r.polar_moment() == doctest::Approx(b * h * (b * b + h * h) / 12).epsilon(1e-13));
  }

  TEST_CASE("right triangle: polar moment about the centroid a b (a^2 + b^2) / 36") {
    const double a = 4, b = 3;
    const convex_polygon t{{0, 0}, {a, 0}, {0, b}};
    CHECK(t.area() == doctest::Approx(a * b / 2).epsilon(1e-14));
    CHECK(t.centroid().x() == doctest::Approx(a / 3).epsilon(1e-14));
    CHECK(t.polar_moment() == doctest::Approx(a * b * (a * a + b * b) / 36).epsilon(1e-13));
  }

  TEST_CASE("regular n-gon: area n/2 r^2 sin(2 pi/n) and its polar moment") {
    for (int n : {3, 4, 5, 6, 16, 64}) {
      const double d = 2.5e-3;
      const auto p = cdbcm::geometry::regular_polygon(n, d, 0.3, {0.01, -0.02});
      const double r = d / 2;
      CHECK(p.area() == doctest::Approx(0.5 * n * r * r * std::sin(2 * std::numbers::pi / n)).epsilon(1e-12));
      CHECK(p.polar_moment() ==
            doctest::Approx(cdbcm::geometry::regular_polygon_polar_moment(n, r)).epsilon(1e-11));
      CHECK(p.bounding_radius() == doctest::Approx(r).epsilon(1e-12));
    }
  }

  TEST_CASE("mass properties are invariant under rigid motion") {
    cdbcm::rng g(7);
    const auto p = cdbcm::geometry::regular_polygon(7, 1.0, 0.1);
    for (int k = 0; k < 50; ++k) {
      const vec2 shift{g.uniform(-100, 100), g.uniform(-100, 100)};  // braces: drawn in order
      const double angle = g.uniform(-10, 10);
      const auto q = p.transformed(shift, angle);
      CHECK(q.area() == doctest::Approx(p.area()).epsilon(1e-11));
      CHECK(q.polar_moment() == doctest::Approx(p.polar_moment()).epsilon(1e-9));
      CHECK(q.perimeter() == doctest::Approx(p.perimeter()).epsilon(1e-12));
      const vec2 expected = cdbcm::geometry::rotation(angle) * p.centroid() + shift;
      CHECK((q.centroid() - expected).norm() < 1e-12 * 100);
    }
  }

  TEST_CASE("clockwise input is reordered to counter-clockwise") {
    const convex_polygon p{{0, 0}, {0, 1}, {1, 1}, {1, 0}};
    CHECK(p.area() == doctest::Approx(1.0));
    for (std::size_t k = 0; k < p.size(); ++k)
      CHECK(cdbcm::geometry::cross(p.edge(k), p.edge((k + 1) % 4)) > 0);
  }

  TEST_CASE("invalid polygons are rejected with the offending vertex named") {
    CHECK(message_of({{0, 0}, {1, 0}}).find("at least 3 vertices") != std::string::npos);
    CHECK(message_of({{0, 0}, {1, 0}, {std::nan(""), 1}}).find("vertex 2") != std::string::npos);
    CHECK(message_of({{0, 0}, {1, 0}, {INFINITY, 1}}).find("NaN or infinite") != std::string::npos);
    CHECK(message_of({{0, 0}, {1, 0}, {1, 1}, {1, 0}}).find("repeats vertex 1") != std::string::npos);
    CHECK(message_of({{0, 0}, {1, 0}, {2, 0}}).find("zero area") != std::string::npos);
    const auto reflex = message_of({{0, 0}, {2, 0}, {1, 0.5}, {2, 2}, {0, 2}});
    CHECK(reflex.find("vertex 2") != std::string::npos);
    CHECK(reflex.find("not convex") != std::string::npos);
    CHECK(message_of({{0, 0}, {1, 0}, {2, 0}, {1, 1}}).find("vertex 1: is collinear") != std::string::npos);
    // A pentagram: every turn is to the left, but the outline winds twice.
    std::vector<vec2> star;
    for (int k = 0; k < 5; ++k)
      star.emplace_back(std::cos(4 * std::numbers::pi * k / 5), std::sin(4 * std::numbers::pi * k / 5));
    CHECK(message_of(star).find("self-overlapping") != std::string::npos);
  }
}

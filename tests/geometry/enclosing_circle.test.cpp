#include "cdbcm/geometry/enclosing_circle.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "random_shapes.hpp"

using cdbcm::geometry::circle;
using cdbcm::geometry::smallest_enclosing_circle;
using cdbcm::geometry::vec2;

namespace {
/// Largest distance from c's centre to a point, relative to its radius, minus 1: > 0 means outside.
double worst_excess(const circle& c, const std::vector<vec2>& pts) {
  double worst = -INFINITY;
  for (const auto& p : pts) worst = std::max(worst, (p - c.center).norm() / c.radius - 1);
  return worst;
}

/// The optimum by exhaustion: the smallest circle through 2 points (as a diameter) or 3 points
/// (circumcircle) that holds every point to 1e-12 relative. O(n^4), independent of Welzl.
double brute_force_radius(const std::vector<vec2>& pts) {
  const std::size_t n = pts.size();
  double best = INFINITY;
  const auto consider = [&](const vec2& c, double r) {
    if (!(r < best)) return;
    for (const auto& p : pts)
      if ((p - c).norm() > r * (1 + 1e-12)) return;
    best = r;
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      consider(0.5 * (pts[i] + pts[j]), 0.5 * (pts[i] - pts[j]).norm());
      for (std::size_t k = j + 1; k < n; ++k) {
        // Circumcentre from the perpendicular bisectors, relative to pts[i].
        const vec2 b = pts[j] - pts[i], c = pts[k] - pts[i];
        const double d = 2 * (b.x() * c.y() - b.y() * c.x());
        if (d == 0) continue;
        const vec2 u((c.y() * b.squaredNorm() - b.y() * c.squaredNorm()) / d,
                     (b.x() * c.squaredNorm() - c.x() * b.squaredNorm()) / d);
        consider(pts[i] + u, u.norm());
      }
    }
  return best;
}

/// A point set of one of several shapes: uniform in a disk, uniform in a thin strip (nearly
/// collinear), on a circle (all cocircular), clustered with duplicates, or a lattice.
std::vector<vec2> random_set(cdbcm::rng& g, std::size_t n, int shape, const vec2& center, double size) {
  std::vector<vec2> pts;
  for (std::size_t k = 0; k < n; ++k) {
    switch (shape) {
      case 0:
        pts.push_back(cdbcm::geometry::testing::in_disk(g, center, size));
        break;
      case 1:
        pts.push_back(center + vec2{g.uniform(-size, size), 1e-7 * size * g.uniform(-1, 1)});
        break;
      case 2: {
        const double phi = g.uniform(0, 2 * std::numbers::pi);
        pts.push_back(center + size * vec2(std::cos(phi), std::sin(phi)));
        break;
      }
      case 3:
        if (k > 0 && g.uniform() < 0.5)
          pts.push_back(pts[g.below(static_cast<std::uint32_t>(pts.size()))]);
        else
          pts.push_back(cdbcm::geometry::testing::in_disk(g, center, size));
        break;
      default:
        pts.push_back(center + size * vec2(g.below(4), g.below(3)));
    }
  }
  return pts;
}
}  // namespace

TEST_SUITE("geometry/enclosing_circle") {
  TEST_CASE("one and two points") {
    const std::vector<vec2> one{{0.3, -0.2}};
    const circle c1 = smallest_enclosing_circle(one);
    CHECK(c1.center == one[0]);
    CHECK(c1.radius == 0.0);
    const std::vector<vec2> two{{1, 1}, {4, 5}};
    const circle c2 = smallest_enclosing_circle(two);
    CHECK((c2.center - vec2(2.5, 3)).norm() <= 1e-15);
    CHECK(c2.radius == doctest::Approx(2.5).epsilon(1e-15));
    CHECK(c2.diameter() == doctest::Approx(5.0).epsilon(1e-15));
  }

  TEST_CASE("duplicate and collinear points") {
    const std::vector<vec2> same(7, vec2(0.1, 0.2));
    CHECK(smallest_enclosing_circle(same).radius == 0.0);
    // On a line: the circle on the two extreme points.
    std::vector<vec2> line;
    for (int k = 0; k < 20; ++k) line.push_back(vec2(1, 2) + (k % 7 - 2.5) * vec2(0.3, -0.4));
    const circle c = smallest_enclosing_circle(line);
    CHECK(c.diameter() == doctest::Approx(6 * 0.5).epsilon(1e-14));  // from -2.5 to 3.5 steps of 0.5 m
    CHECK((c.center - (vec2(1, 2) + 0.5 * vec2(0.3, -0.4))).norm() <= 1e-14);
    // Two distinct points repeated many times.
    std::vector<vec2> pair;
    for (int k = 0; k < 50; ++k) pair.push_back(k % 2 ? vec2(0, 0) : vec2(0, 3));
    CHECK(smallest_enclosing_circle(pair).radius == doctest::Approx(1.5).epsilon(1e-15));
  }

  TEST_CASE("regular pentagon, square and rectangle (physics.md 5.4 fragment sizes)") {
    for (double d : {1e-3, 2.5e-3, 3e-3}) {
      const auto pent = cdbcm::geometry::regular_polygon(5, d, 0.4, {0.1, -0.03});
      const circle c = smallest_enclosing_circle(pent.vertices());
      CHECK(c.diameter() == doctest::Approx(d).epsilon(1e-13));
      CHECK((c.center - vec2(0.1, -0.03)).norm() <= 1e-13 * d);
    }
    const double a = 0.7e-3;
    const std::vector<vec2> sq{{0, 0}, {a, 0}, {a, a}, {0, a}};
    CHECK(smallest_enclosing_circle(sq).diameter() == doctest::Approx(std::sqrt(2.0) * a).epsilon(1e-14));
    const std::vector<vec2> rect{{0, 0}, {2 * a, 0}, {2 * a, a}, {0, a}};
    CHECK(smallest_enclosing_circle(rect).diameter() == doctest::Approx(std::sqrt(5.0) * a).epsilon(1e-14));
    // An obtuse triangle: the longest side is the diameter, the third vertex is strictly inside.
    const std::vector<vec2> obtuse{{0, 0}, {4, 0}, {1, 1}};
    const circle t = smallest_enclosing_circle(obtuse);
    CHECK(t.radius == doctest::Approx(2.0).epsilon(1e-15));
    CHECK((t.center - vec2(2, 0)).norm() <= 1e-15);
  }

  TEST_CASE("500 random sets of 3..60 points: the radius is the brute-force optimum") {
    cdbcm::rng g(123);
    for (int set = 0; set < 500; ++set) {
      const std::size_t n = 3 + g.below(58);
      const int shape = set % 5;
      const double size = cdbcm::geometry::testing::log_uniform(g, 1e-4, 1.0);
      const vec2 center = size * vec2{g.uniform(-100, 100), g.uniform(-100, 100)};
      const auto pts = random_set(g, n, shape, center, size);
      const circle c = smallest_enclosing_circle(pts, static_cast<std::uint64_t>(set));
      CAPTURE(set);
      CAPTURE(shape);
      CHECK(worst_excess(c, pts) <= 1e-12);
      const double optimum = brute_force_radius(pts);
      CHECK(c.radius <= optimum * (1 + 1e-12));
      CHECK(c.radius >= optimum * (1 - 1e-12));
    }
  }

  TEST_CASE("large sets far from the origin: every point inside, the seed changes only rounding") {
    cdbcm::rng g(99);
    for (int shape = 0; shape < 5; ++shape) {
      const double size = 2e-3;
      const auto pts = random_set(g, 20000, shape, vec2(0.15, -0.12), size);
      const circle c0 = smallest_enclosing_circle(pts, 0);
      CHECK(worst_excess(c0, pts) <= 1e-12);
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        const circle c = smallest_enclosing_circle(pts, seed);
        CHECK(std::abs(c.radius - c0.radius) <= 1e-12 * c0.radius);
        CHECK((c.center - c0.center).norm() <= 1e-9 * c0.radius);
      }
      // The radius is bounded below by half the largest pairwise distance (here from the
      // extreme x coordinates) and above by the largest distance to any fixed point.
      double xmin = INFINITY, xmax = -INFINITY, far = 0;
      for (const auto& p : pts) {
        xmin = std::min(xmin, p.x());
        xmax = std::max(xmax, p.x());
        far = std::max(far, (p - pts[0]).norm());
      }
      CHECK(c0.radius >= 0.5 * (xmax - xmin) * (1 - 1e-12));
      CHECK(c0.radius <= far * (1 + 1e-12));
    }
  }

  TEST_CASE("the in-place variant gives the same circle and permutes its buffer") {
    cdbcm::rng g(4);
    auto pts = random_set(g, 100, 0, vec2(0, 0), 1.0);
    const auto original = pts;
    const circle c = smallest_enclosing_circle(pts, 7);
    CHECK(pts == original);  // the span overload works on a copy
    const circle d = cdbcm::geometry::smallest_enclosing_circle_in_place(pts, 7);
    CHECK(d.center == c.center);
    CHECK(d.radius == c.radius);
    CHECK(pts != original);
    CHECK(std::is_permutation(pts.begin(), pts.end(), original.begin()));
  }

  TEST_CASE("circle::contains") {
    const circle c{{1, 1}, 2};
    CHECK(c.contains({2, 2}));
    CHECK(c.contains({3, 1}));  // on the circle
    CHECK_FALSE(c.contains({3.001, 1}));
    CHECK(c.contains({3.001, 1}, 0.01));
  }

  TEST_CASE("bad input is rejected with the field named") {
    CHECK_THROWS_WITH_AS(smallest_enclosing_circle(std::vector<vec2>{}), doctest::Contains("points"),
                         cdbcm::input_error);
    CHECK_THROWS_WITH_AS(smallest_enclosing_circle(std::vector<vec2>{{0, 0}, {1, NAN}}),
                         doctest::Contains("point 1"), cdbcm::input_error);
  }
}

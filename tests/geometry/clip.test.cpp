#include "cdbcm/geometry/clip.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "random_shapes.hpp"

using cdbcm::geometry::clip_half_plane;
using cdbcm::geometry::clip_half_plane_into;
using cdbcm::geometry::convex_polygon;
using cdbcm::geometry::vec2;

namespace {
const convex_polygon unit_square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};

bool same_vertices(const convex_polygon& a, const convex_polygon& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k] != b[k]) return false;
  return true;
}

/// Shortest edge relative to the polygon's size: a duplicate vertex would make it ~0.
double shortest_edge(const convex_polygon& p) {
  double e = INFINITY;
  for (std::size_t k = 0; k < p.size(); ++k) e = std::min(e, p.edge(k).norm());
  return e / p.bounding_box().extent().maxCoeff();
}

/// Largest signed distance of p's vertices to the line, towards `normal` (m).
double farthest_beyond(const convex_polygon& p, const vec2& point, const vec2& normal) {
  double s = -INFINITY;
  for (const auto& v : p) s = std::max(s, (v - point).dot(normal.normalized()));
  return s;
}
}  // namespace

TEST_SUITE("geometry/clip") {
  TEST_CASE("the unit square cut by its diagonal keeps exactly half on the documented side") {
    // Kept side: (x - point) . normal <= 0, i.e. y >= x for normal (1, -1).
    const auto upper = clip_half_plane(unit_square, vec2(0, 0), vec2(1, -1));
    REQUIRE(upper);
    CHECK(upper->size() == 3);
    CHECK(std::abs(upper->area() - 0.5) <= 1e-15);
    CHECK(upper->contains(vec2(0.1, 0.9)));
    CHECK_FALSE(upper->contains(vec2(0.9, 0.1)));
    const auto lower = clip_half_plane(unit_square, vec2(0.5, 0.5), vec2(-1, 1));
    REQUIRE(lower);
    CHECK(lower->size() == 3);
    CHECK(std::abs(lower->area() - 0.5) <= 1e-15);
    CHECK(lower->contains(vec2(0.9, 0.1)));
    // The other diagonal, through the two remaining vertices; the normal's length is irrelevant.
    const auto left = clip_half_plane(unit_square, vec2(1, 0), vec2(3e-7, 3e-7));
    REQUIRE(left);
    CHECK(std::abs(left->area() - 0.5) <= 1e-15);
    CHECK(left->contains(vec2(0.1, 0.1)));
  }

  TEST_CASE("a cut parallel to a side keeps the exact rectangle") {
    const auto p = clip_half_plane(unit_square, vec2(0.25, 7), vec2(1, 0));  // x <= 0.25
    REQUIRE(p);
    CHECK(p->size() == 4);
    CHECK(std::abs(p->area() - 0.25) <= 1e-16);
    CHECK(std::abs(p->centroid().x() - 0.125) <= 1e-16);
  }

  TEST_CASE("a line that misses the polygon keeps it unchanged or empties it") {
    const auto pent = cdbcm::geometry::regular_polygon(5, 2.5e-3, 0.3, {0.1, -0.05});
    for (const vec2& normal : {vec2(1, 0), vec2(0.3, -0.8), vec2(-1, -1)}) {
      const vec2 far = pent.centroid() + 2e-3 * normal.normalized();  // beyond the circumcircle
      const auto kept = clip_half_plane(pent, far, normal);
      REQUIRE(kept);
      CHECK(same_vertices(*kept, pent));
      CHECK_FALSE(clip_half_plane(pent, far, -normal));
    }
    // A line along a side, or touching a vertex only: the polygon or nothing, never a sliver.
    CHECK(same_vertices(*clip_half_plane(unit_square, vec2(1, 0.3), vec2(1, 0)), unit_square));
    CHECK_FALSE(clip_half_plane(unit_square, vec2(1, 0.3), vec2(-1, 0)));
    CHECK(same_vertices(*clip_half_plane(unit_square, vec2(1, 1), vec2(1, 1)), unit_square));
    CHECK_FALSE(clip_half_plane(unit_square, vec2(1, 1), vec2(-1, -1)));
  }

  TEST_CASE("a line through one vertex creates one new vertex and no duplicate") {
    // Through (0, 0) and (1, 0.5): keeps y >= x / 2, a quadrilateral of area 3/4.
    const vec2 normal(0.5, -1);
    const auto upper = clip_half_plane(unit_square, vec2(0, 0), normal);
    REQUIRE(upper);
    CHECK(upper->size() == 4);
    CHECK(upper->area() == doctest::Approx(0.75).epsilon(1e-15));
    CHECK(shortest_edge(*upper) >= 0.5);
    const auto lower = clip_half_plane(unit_square, vec2(0, 0), -normal);
    REQUIRE(lower);
    CHECK(lower->size() == 3);
    CHECK(lower->area() == doctest::Approx(0.25).epsilon(1e-15));

    // Every vertex of a regular 16-gon in turn, with random directions.
    cdbcm::rng g(9);
    const auto ball = cdbcm::geometry::regular_polygon(16, 0.015, 0.1, {0.3, 0.2});
    for (std::size_t k = 0; k < ball.size(); ++k) {
      const double phi = g.uniform(0, 2 * std::numbers::pi);
      const vec2 n(std::cos(phi), std::sin(phi));
      const auto a = clip_half_plane(ball, ball[k], n);
      const auto b = clip_half_plane(ball, ball[k], -n);
      const double sum = (a ? a->area() : 0.0) + (b ? b->area() : 0.0);
      CHECK(std::abs(sum - ball.area()) <= 1e-12 * ball.area());
      if (a) CHECK(shortest_edge(*a) > 1e-9);
      if (b) CHECK(shortest_edge(*b) > 1e-9);
    }
  }

  TEST_CASE("lines through two vertices split a polygon along that diagonal, or keep it whole along a side") {
    cdbcm::rng g(12);
    for (int k = 0; k < 2000; ++k) {
      const auto p = cdbcm::geometry::testing::random_fat_polygon(g, 1e-4, 1.0, 10);
      const auto n = static_cast<std::uint32_t>(p.size());
      const std::uint32_t i = g.below(n), j = (i + 1 + g.below(n - 1)) % n;
      // Left of p[i] -> p[j]: away from the vertices i+1 .. j-1, which a keeps.
      const vec2 normal = cdbcm::geometry::perp(p[j] - p[i]);
      const auto a = clip_half_plane(p, p[i], normal);
      const auto b = clip_half_plane(p, p[j], -normal);
      if (j == (i + 1) % n) {  // along side i: everything is on the kept side of -normal
        CHECK_FALSE(a);
        REQUIRE(b);
        CHECK(same_vertices(*b, p));
      } else if (i == (j + 1) % n) {
        REQUIRE(a);
        CHECK(same_vertices(*a, p));
        CHECK_FALSE(b);
      } else {  // a true diagonal: both pieces use the two vertices themselves, no new vertex
        REQUIRE(a);
        REQUIRE(b);
        CHECK(a->size() + b->size() == p.size() + 2);
        CHECK(std::abs(a->area() + b->area() - p.area()) <= 1e-12 * p.area());
      }
    }
  }

  TEST_CASE("clipping is idempotent") {
    cdbcm::rng g(17);
    for (int k = 0; k < 500; ++k) {
      const auto p = cdbcm::geometry::testing::random_fat_polygon(g, 1e-4, 1.0, 10);
      const vec2 point = cdbcm::geometry::testing::in_disk(g, p.centroid(), 0.5 * p.bounding_radius());
      const double phi = g.uniform(0, 2 * std::numbers::pi);
      const vec2 normal(std::cos(phi), std::sin(phi));
      const auto once = clip_half_plane(p, point, normal);
      if (!once) continue;  // the line missed a thin polygon
      const auto twice = clip_half_plane(*once, point, normal);
      REQUIRE(twice);
      CHECK(same_vertices(*once, *twice));
    }
  }

  // The tiling tests below use cells within 10 sizes of the origin with an area of at least a
  // tenth of their squared size: the rounding of the cut vertices (see the far-from-origin case)
  // then bounds the relative error of the area sum by 4 eps 11 size perimeter / area < 4e-13.
  TEST_CASE("random polygons and lines: the two sides tile the original") {
    cdbcm::rng g(42);
    int both = 0;
    for (int k = 0; k < 2000; ++k) {
      const auto p = cdbcm::geometry::testing::random_fat_polygon(g, 1e-4, 1.0, 10);
      const double size = p.bounding_box().extent().maxCoeff();
      const vec2 point = cdbcm::geometry::testing::in_disk(g, p.centroid(), size);
      const double phi = g.uniform(0, 2 * std::numbers::pi);
      const vec2 normal = g.uniform(1e-3, 1e3) * vec2(std::cos(phi), std::sin(phi));
      // Constructing the pieces is itself the validity check (convex_polygon throws otherwise).
      const auto in = clip_half_plane(p, point, normal);
      const auto out = clip_half_plane(p, point, -normal);
      REQUIRE((in || out));
      const double sum = (in ? in->area() : 0.0) + (out ? out->area() : 0.0);
      CHECK(std::abs(sum - p.area()) <= 1e-12 * p.area());
      // Each piece stays on its side, up to the on-line band (1e-9 of the size).
      if (in) CHECK(farthest_beyond(*in, point, normal) <= 1e-9 * size);
      if (out) CHECK(farthest_beyond(*out, point, -normal) <= 1e-9 * size);
      if (in && out) {
        ++both;
        CHECK(in->contains(in->centroid()));
        CHECK(shortest_edge(*in) > 1e-12);
        CHECK(shortest_edge(*out) > 1e-12);
      }
    }
    CHECK(both > 500);  // the sampling really cuts most polygons
  }

  TEST_CASE("lines grazing a vertex at 1e-16..1e-6 of the size give valid pieces that tile") {
    cdbcm::rng g(7);
    for (int k = 0; k < 2000; ++k) {
      const auto p = cdbcm::geometry::testing::random_fat_polygon(g, 1e-4, 1.0, 10);
      const double size = p.bounding_box().extent().maxCoeff();
      const vec2& v = p[g.below(static_cast<std::uint32_t>(p.size()))];
      const double phi = g.uniform(0, 2 * std::numbers::pi);
      const vec2 n(std::cos(phi), std::sin(phi));
      const double shift =
          (g.uniform() < 0.5 ? -1 : 1) * size * cdbcm::geometry::testing::log_uniform(g, 1e-16, 1e-6);
      const vec2 point = v + shift * n;
      const auto a = clip_half_plane(p, point, n);
      const auto b = clip_half_plane(p, point, -n);
      const double sum = (a ? a->area() : 0.0) + (b ? b->area() : 0.0);
      CHECK(std::abs(sum - p.area()) <= 1e-12 * p.area());
    }
  }

  TEST_CASE("lines nearly parallel to a side give valid pieces that tile") {
    cdbcm::rng g(8);
    for (int k = 0; k < 2000; ++k) {
      const auto p = cdbcm::geometry::testing::random_fat_polygon(g, 1e-4, 1.0, 10);
      const std::size_t e = g.below(static_cast<std::uint32_t>(p.size()));
      const vec2 n = p.edge_normal(e);
      const double tilt =
          (g.uniform() < 0.5 ? -1 : 1) * cdbcm::geometry::testing::log_uniform(g, 1e-15, 1e-3);
      const vec2 tilted = n + tilt * cdbcm::geometry::perp(n);
      const vec2 point = p[e] + g.uniform() * p.edge(e) +
                         (g.uniform(-1, 1) * 1e-10 * p.bounding_box().extent().maxCoeff()) * n;
      const auto a = clip_half_plane(p, point, tilted);
      const auto b = clip_half_plane(p, point, -tilted);
      const double sum = (a ? a->area() : 0.0) + (b ? b->area() : 0.0);
      CHECK(std::abs(sum - p.area()) <= 1e-12 * p.area());
    }
  }

  TEST_CASE("far from the origin the two sides tile the original to the rounding of the cut vertices") {
    // Each cut vertex is rounded to ~eps |x| (x its coordinates), which moves the boundary of each
    // side by that much along two sides: |sum - A| <~ 2 eps |x|_max perimeter. Checked with twice
    // that margin for cells up to 1e6 sizes from the origin, for random, vertex-grazing and
    // nearly side-parallel lines.
    cdbcm::rng g(77);
    const double eps = std::numeric_limits<double>::epsilon();
    for (int k = 0; k < 3000; ++k) {
      const auto p = cdbcm::geometry::testing::random_polygon(g, 1e-4, 1.0, 1e6);
      const double size = p.bounding_box().extent().maxCoeff();
      double x_max = 0;
      for (const auto& v : p) x_max = std::max(x_max, v.cwiseAbs().maxCoeff());
      const double phi = g.uniform(0, 2 * std::numbers::pi);
      vec2 n(std::cos(phi), std::sin(phi)), point;
      switch (k % 3) {
        case 0:
          point = cdbcm::geometry::testing::in_disk(g, p.centroid(), size);
          break;
        case 1:
          point = p[g.below(static_cast<std::uint32_t>(p.size()))] +
                  size * cdbcm::geometry::testing::log_uniform(g, 1e-16, 1e-6) * n;
          break;
        default: {
          const std::size_t e = g.below(static_cast<std::uint32_t>(p.size()));
          n = p.edge_normal(e) +
              cdbcm::geometry::testing::log_uniform(g, 1e-15, 1e-3) * cdbcm::geometry::perp(p.edge_normal(e));
          point = p[e] + g.uniform() * p.edge(e);
        }
      }
      const auto a = clip_half_plane(p, point, n);
      const auto b = clip_half_plane(p, point, -n);
      const double sum = (a ? a->area() : 0.0) + (b ? b->area() : 0.0);
      CHECK(std::abs(sum - p.area()) <= 4 * eps * x_max * p.perimeter());
    }
  }

  TEST_CASE("a vertex within 1e-9 of the length scale from the line lies on it") {
    // The vertex (1 + 5e-10, 1) is beyond the line x = 1 by 5e-10 m. With a 1 m length scale it
    // lies on the line (band 1e-9 m) and is kept as is; with 0.1 m (band 1e-10 m) it is cut off
    // and replaced by a vertex on x = 1. Either way the vertex count stays 4.
    const convex_polygon kite{{0, 0}, {1, 0.5}, {1 + 5e-10, 1}, {0.5, 2}};
    std::vector<vec2> out;
    REQUIRE(clip_half_plane_into(kite.vertices(), vec2(1, 0), vec2(1, 0), out, 1.0));
    REQUIRE(out.size() == 4);
    CHECK(out[2] == kite[2]);
    REQUIRE(clip_half_plane_into(kite.vertices(), vec2(1, 0), vec2(1, 0), out, 0.1));
    REQUIRE(out.size() == 4);
    CHECK(out[2] != kite[2]);
    CHECK(std::abs(out[2].x() - 1.0) <= 1e-15);
    // On the side (1 + 5e-10, 1) -> (0.5, 2), a fraction 5e-10 / (0.5 + 5e-10) along it.
    CHECK(std::abs(out[2].y() - (1.0 + 5e-10 / (0.5 + 5e-10))) <= 1e-15);
  }

  TEST_CASE("the buffer variant matches the optional one and reuses its storage") {
    cdbcm::rng g(5);
    std::vector<vec2> a, b;
    a.reserve(64);
    b.reserve(64);
    const vec2* const a_data = a.data();
    const vec2* const b_data = b.data();
    for (int k = 0; k < 200; ++k) {
      const auto parent = cdbcm::geometry::regular_polygon(16, 1.0, g.uniform(0, 1));
      a.assign(parent.begin(), parent.end());
      // Successive cuts, the Voronoi pattern: ping-pong between the two buffers.
      auto expected = std::optional<convex_polygon>(parent);
      for (int cut = 0; cut < 6 && expected; ++cut) {
        const vec2 point = cdbcm::geometry::testing::in_disk(g, vec2(0, 0), 0.4);
        const vec2 normal = cdbcm::geometry::testing::in_disk(g, vec2(0, 0), 1.0);
        if (normal.norm() < 1e-3) continue;
        const bool kept = clip_half_plane_into(a, point, normal, b);
        expected = clip_half_plane(*expected, point, normal);
        REQUIRE(kept == expected.has_value());
        if (kept) {
          REQUIRE(b.size() == expected->size());
          for (std::size_t m = 0; m < b.size(); ++m) CHECK(b[m] == (*expected)[m]);
        }
        std::swap(a, b);
      }
    }
    // Swapping exchanges the two blocks; no reallocation means we still own exactly those two.
    CHECK(((a.data() == a_data && b.data() == b_data) || (a.data() == b_data && b.data() == a_data)));
  }

  TEST_CASE("Voronoi cells of a pentagon by successive bisector clips tile it") {
    // physics.md 5.1: C_i = P cut by {x : (x - (s_i + s_j)/2) . (s_j - s_i) <= 0} for all j != i.
    cdbcm::rng g(31);
    for (int trial = 0; trial < 50; ++trial) {
      const auto parent = cdbcm::geometry::regular_polygon(5, 2.5e-3, g.uniform(0, 1), {0.12, 0.05});
      std::vector<vec2> seeds;
      while (seeds.size() < 15) {
        const vec2 s = cdbcm::geometry::testing::in_disk(g, parent.centroid(), 1.25e-3);
        if (parent.contains(s)) seeds.push_back(s);
      }
      double total = 0;
      std::vector<vec2> cell, next;
      for (std::size_t i = 0; i < seeds.size(); ++i) {
        cell.assign(parent.begin(), parent.end());
        for (std::size_t j = 0; j < seeds.size() && !cell.empty(); ++j) {
          if (j == i) continue;
          clip_half_plane_into(cell, 0.5 * (seeds[i] + seeds[j]), seeds[j] - seeds[i], next);
          std::swap(cell, next);
        }
        REQUIRE(cell.size() >= 3);  // a seed always keeps its own cell
        const convex_polygon c(cell);
        CHECK(c.contains(seeds[i]));
        total += c.area();
      }
      CHECK(std::abs(total - parent.area()) <= 1e-12 * parent.area());
    }
  }

  TEST_CASE("bad lines are rejected with the field named") {
    std::vector<vec2> out;
    CHECK_THROWS_WITH_AS(clip_half_plane(unit_square, vec2(0, 0), vec2(0, 0)),
                         doctest::Contains("clip normal"), cdbcm::input_error);
    CHECK_THROWS_WITH_AS(clip_half_plane(unit_square, vec2(NAN, 0), vec2(1, 0)),
                         doctest::Contains("clip point"), cdbcm::input_error);
    CHECK_THROWS_WITH_AS(clip_half_plane_into(unit_square.vertices(), vec2(0, 0), vec2(1, 0), out, -1.0),
                         doctest::Contains("clip length_scale"), cdbcm::input_error);
    std::vector<vec2> same(unit_square.begin(), unit_square.end());
    same.reserve(8);
    CHECK_THROWS_WITH_AS(clip_half_plane_into(std::span<const vec2>(same), vec2(0.5, 0), vec2(1, 0), same),
                         doctest::Contains("share storage"), cdbcm::input_error);
    CHECK_FALSE(clip_half_plane_into({}, vec2(0, 0), vec2(1, 0), out));  // empty stays empty
  }
}

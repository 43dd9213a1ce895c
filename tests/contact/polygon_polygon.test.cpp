#include "cdbcm/contact/polygon_polygon.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"
#include "polygon_fixture.hpp"

using cdbcm::contact::collide_polygons;
using cdbcm::contact::pair_manifold;
using cdbcm::contact::polygon_feature;
using cdbcm::geometry::vec2;
using cdbcm::test::box;
using cdbcm::test::world_polygon;

namespace {

// Coordinates are O(1) m here, so one rounding of a coordinate is ~1e-16 m; a few operations stay
// well under 1e-14.
constexpr double exact = 1e-14;

bool near(const vec2& a, const vec2& b, double tol = exact) {
  return (a - b).norm() <= tol;
}

/// Index of the manifold point at `where`, or -1.
int find_point(const pair_manifold& m, const vec2& where, double tol = exact) {
  for (int k = 0; k < m.count; ++k)
    if (near(m.points[k].position, where, tol)) return k;
  return -1;
}

double min_gap(const pair_manifold& m) {
  double g = std::numeric_limits<double>::infinity();
  for (int k = 0; k < m.count; ++k) g = std::min(g, m.points[k].gap);
  return g;
}

// Independent geometry for the property tests: Boost.Geometry's own types, not cdbcm's.
namespace bg = boost::geometry;
using bg_point = bg::model::d2::point_xy<double>;
using bg_polygon = bg::model::polygon<bg_point, false, false>;  // CCW, open
using bg_line = bg::model::linestring<bg_point>;

bg_polygon to_boost(const world_polygon& p) {
  bg_polygon out;
  for (const auto& v : p.vertices) out.outer().emplace_back(v.x(), v.y());
  return out;
}

/// Penetration depth: the distance from the origin to the boundary of the Minkowski difference a - b,
/// which contains the origin exactly when they overlap.
double penetration_depth(const world_polygon& a, const world_polygon& b) {
  bg::model::multi_point<bg_point> diff;
  for (const auto& p : a.vertices)
    for (const auto& q : b.vertices) diff.emplace_back(p.x() - q.x(), p.y() - q.y());
  bg::model::polygon<bg_point> hull;
  bg::convex_hull(diff, hull);
  bg_line ring(hull.outer().begin(), hull.outer().end());
  return bg::distance(bg_point(0, 0), ring);
}

double distance_to_boundary(const world_polygon& p, const vec2& x) {
  bg_line ring;
  for (const auto& v : p.vertices) ring.emplace_back(v.x(), v.y());
  ring.emplace_back(p.vertices[0].x(), p.vertices[0].y());
  return bg::distance(bg_point(x.x(), x.y()), ring);
}

/// The gap along n of a point: how far beyond the supporting line of `ref` orthogonal to n it lies.
double support_gap(const world_polygon& ref, const vec2& p, const vec2& n) {
  double h = -std::numeric_limits<double>::infinity();
  for (const auto& v : ref.vertices) h = std::max(h, v.dot(n));
  return p.dot(n) - h;
}

/// Everything a manifold must satisfy whatever the configuration.
void check_manifold(const world_polygon& a, const world_polygon& b, const pair_manifold& m, double alert) {
  REQUIRE(m.count >= 0);
  REQUIRE(m.count <= 2);
  if (m.count == 0) return;
  const world_polygon& ref = m.first_is_candidate ? b : a;
  const world_polygon& inc = m.first_is_candidate ? a : b;
  CHECK(m.reference_on_first == !m.first_is_candidate);
  REQUIRE(m.reference_edge >= 0);
  REQUIRE(static_cast<std::size_t>(m.reference_edge) < ref.vertices.size());
  const vec2 n_ref = ref.normals[static_cast<std::size_t>(m.reference_edge)];
  bool any_within = false;
  for (int k = 0; k < m.count; ++k) {
    const auto& p = m.points[k];
    CHECK(near(p.normal, n_ref, 1e-15));
    CHECK(std::abs(p.normal.norm() - 1) < 1e-12);
    CHECK(distance_to_boundary(inc, p.position) < 1e-12);
    CHECK(std::abs(p.gap - support_gap(ref, p.position, p.normal)) < 1e-12);
    any_within = any_within || p.gap < alert;
  }
  CHECK(any_within);
  if (m.count == 2) {
    CHECK(m.points[0].feature != m.points[1].feature);
    // A point beyond the alert distance is only kept as the far end of a side-side contact: the two
    // points then lie on an incident edge within 1e-2 rad of the reference edge (|dir.n| = sin of the
    // tilt <= |n_inc + n| <= 1e-2).
    if (std::max(m.points[0].gap, m.points[1].gap) >= alert)
      CHECK(std::abs((m.points[1].position - m.points[0].position).normalized().dot(n_ref)) <= 1e-2 + 1e-12);
  }
}

}  // namespace

TEST_SUITE("contact/polygon_polygon") {
  TEST_CASE("equal squares face to face: two points at the shared corners, exact gap and normal") {
    const double g = 1e-3, alert = 1e-2;
    const auto a = box(0, 0, 1, 1), b = box(0, 1 + g, 1, 2 + g);
    const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
    REQUIRE(m.count == 2);
    // Equal faces tie, so the first polygon is the reference: n points from a to b, b is the candidate.
    CHECK_FALSE(m.first_is_candidate);
    for (int k = 0; k < 2; ++k) {
      CHECK(near(m.points[k].normal, vec2(0, 1), 0));
      CHECK(std::abs(m.points[k].gap - g) < exact);
    }
    CHECK(find_point(m, {0, 1 + g}) >= 0);
    CHECK(find_point(m, {1, 1 + g}) >= 0);
    check_manifold(a, b, m, alert);
  }

  TEST_CASE("offset squares: the points are the ends of the overlap of the two faces") {
    const double g = 2e-3, alert = 1e-2;
    const auto a = box(0, 0, 1, 1), b = box(0.3, 1 + g, 1.3, 2 + g);
    const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
    REQUIRE(m.count == 2);
    CHECK(find_point(m, {0.3, 1 + g}) >= 0);
    CHECK(find_point(m, {1.0, 1 + g}) >= 0);
    CHECK(std::abs(m.points[0].gap - g) < exact);
    CHECK(std::abs(m.points[1].gap - g) < exact);

    // A short square on a long bar: the bar's face is the reference, the points are the small
    // square's corners, which lie on the candidate.
    const auto bar = box(-3, -1, 3, 0), small = box(0.2, -g, 0.7, 0.5 - g);
    const pair_manifold s = collide_polygons(small.view(), bar.view(), alert);
    REQUIRE(s.count == 2);
    CHECK(s.first_is_candidate);
    CHECK(near(s.points[0].normal, vec2(0, 1), 0));
    CHECK(find_point(s, {0.2, -g}) >= 0);
    CHECK(find_point(s, {0.7, -g}) >= 0);
    CHECK(std::abs(s.points[0].gap + g) < exact);
    CHECK(std::abs(s.points[1].gap + g) < exact);
  }

  TEST_CASE("a face whose other end is just beyond the alert distance keeps both ends") {
    // Tilted by 5e-3 rad (inside the 1e-2 facing tolerance): the far end is 5e-3 m higher.
    const double alert = 4e-3, tilt = 5e-3;
    const auto a = box(-2, -1, 2, 0);
    const auto b = box(0, 0, 1, 1).transformed({0, 1e-3}, tilt);
    const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
    REQUIRE(m.count == 2);
    CHECK(min_gap(m) == doctest::Approx(1e-3).epsilon(1e-12));
    CHECK(std::max(m.points[0].gap, m.points[1].gap) ==
          doctest::Approx(1e-3 + std::sin(tilt)).epsilon(1e-12));
    check_manifold(a, b, m, alert);

    // Tilted by 0.05 rad the faces no longer face each other: only the near corner is a contact.
    const auto c = box(0, 0, 1, 1).transformed({0, 1e-3}, 0.05);
    const pair_manifold t = collide_polygons(a.view(), c.view(), alert);
    REQUIRE(t.count == 1);
    CHECK(near(t.points[0].position, {0, 1e-3}));
  }

  TEST_CASE("square resting corner-down on another: one point at the corner") {
    const double g = 1e-4, alert = 1e-2;
    const auto base = box(-1, -1, 1, 0);
    const auto diamond =
        box(-0.5, -0.5, 0.5, 0.5).transformed({0.1, g + std::sqrt(0.5)}, std::numbers::pi / 4);
    const pair_manifold m = collide_polygons(base.view(), diamond.view(), alert);
    REQUIRE(m.count == 1);
    CHECK_FALSE(m.first_is_candidate);
    CHECK(near(m.points[0].position, {0.1, g}));
    CHECK(std::abs(m.points[0].gap - g) < exact);
    CHECK(near(m.points[0].normal, {0, 1}, 1e-15));
    check_manifold(base, diamond, m, alert);
  }

  TEST_CASE("vertex-vertex: corners meeting give one point") {
    const double alert = 1e-2;
    SUBCASE("axis-aligned squares corner to corner: gap along the face normal") {
      const double d = 1e-3;
      const auto a = box(0, 0, 1, 1), b = box(1 + d, 1 + d, 2 + d, 2 + d);
      const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
      REQUIRE(m.count == 1);
      // The separating axis is a face normal, so the gap is the x (or y) offset d, not the corner
      // distance sqrt(2) d: conservative, never larger than the true distance.
      CHECK(std::abs(m.points[0].gap - d) < exact);
      const vec2 expected = m.first_is_candidate ? vec2(1, 1) : vec2(1 + d, 1 + d);
      CHECK(near(m.points[0].position, expected));
      CHECK(
          (near(m.points[0].normal.cwiseAbs(), {1, 0}, 0) || near(m.points[0].normal.cwiseAbs(), {0, 1}, 0)));
      check_manifold(a, b, m, alert);
    }
    SUBCASE("touching corners: one point, gap 0") {
      const auto a = box(0, 0, 1, 1), b = box(1, 1, 2, 2);
      const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
      REQUIRE(m.count == 1);
      CHECK(near(m.points[0].position, {1, 1}));
      CHECK(std::abs(m.points[0].gap) < exact);
    }
    SUBCASE("a diamond's corner facing a square's corner along the diagonal: the true distance") {
      // The diamond's left corner sits at (1, 1) + d (1, 1)/sqrt2; its lower-left edge, of normal
      // (-1, -1)/sqrt2, is the best axis and a's corner (1, 1) projects onto that edge's end.
      const double d = 1e-3, r = 0.5, s = d / std::sqrt(2.0);
      const auto a = box(0, 0, 1, 1);
      const auto b = box(-r, -r, r, r).transformed({1 + s + r * std::sqrt(2.0), 1 + s}, std::numbers::pi / 4);
      const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
      REQUIRE(m.count == 1);
      CHECK(m.first_is_candidate);
      CHECK(near(m.points[0].position, {1, 1}));
      CHECK(std::abs(m.points[0].gap - d) < exact);
      check_manifold(a, b, m, alert);
    }
  }

  TEST_CASE("separated beyond the alert distance: no point; just inside: points") {
    const double alert = 1e-2;
    const auto a = box(0, 0, 1, 1);
    CHECK(collide_polygons(a.view(), box(0, 1 + 1.01 * alert, 1, 2).view(), alert).count == 0);
    CHECK(collide_polygons(a.view(), box(1 + 1.01 * alert, 0.2, 2, 0.8).view(), alert).count == 0);
    CHECK(collide_polygons(a.view(), box(5, 5, 6, 6).view(), alert).count == 0);
    CHECK(collide_polygons(a.view(), box(0, 1 + 0.99 * alert, 1, 2).view(), alert).count == 2);
    // Alert distance 0: touching faces are kept only in overlap.
    CHECK(collide_polygons(a.view(), box(0, 1 + 1e-9, 1, 2).view(), 0.0).count == 0);
    CHECK(collide_polygons(a.view(), box(0, 1 - 1e-9, 1, 2).view(), 0.0).count == 2);
  }

  TEST_CASE("penetrating squares: negative gaps equal to minus the overlap depth") {
    const double p = 3e-3, alert = 1e-2;
    const auto a = box(0, 0, 1, 1), b = box(0.25, 1 - p, 0.75, 1.5 - p);
    const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
    REQUIRE(m.count == 2);
    CHECK(std::abs(m.points[0].gap + p) < exact);
    CHECK(std::abs(m.points[1].gap + p) < exact);
    CHECK(find_point(m, {0.25, 1 - p}) >= 0);
    CHECK(find_point(m, {0.75, 1 - p}) >= 0);
  }

  TEST_CASE("rotated and translated copies give the same gaps, points and normals") {
    const double alert = 1e-2;
    struct scene {
      world_polygon a, b;
      bool normal_defined;  // corner-corner has several equally good axes
    };
    const std::vector<scene> scenes = {
        {box(0, 0, 1, 1), box(0, 1.001, 1, 2.001), true},
        {box(0, 0, 1, 1), box(0.3, 1.002, 1.3, 2.002), true},
        {box(-3, -1, 3, 0), box(0.2, -0.002, 0.7, 0.498), true},
        {box(-1, -1, 1, 0),
         box(-0.5, -0.5, 0.5, 0.5).transformed({0.1, 1e-4 + std::sqrt(0.5)}, std::numbers::pi / 4), true},
        {box(0, 0, 1, 1), box(1.001, 1.001, 2.001, 2.001), false},
        {box(0, 0, 1, 1), box(0.25, 0.997, 0.75, 1.497), true},
    };
    cdbcm::rng g(11);
    for (const auto& s : scenes) {
      const pair_manifold m0 = collide_polygons(s.a.view(), s.b.view(), alert);
      REQUIRE(m0.count > 0);
      for (int trial = 0; trial < 20; ++trial) {
        const vec2 shift{g.uniform(-10, 10), g.uniform(-10, 10)};  // braces: drawn in order
        const double angle = g.uniform(-std::numbers::pi, std::numbers::pi);
        const auto rot = cdbcm::geometry::rotation(angle);
        const auto a = s.a.transformed(shift, angle), b = s.b.transformed(shift, angle);
        const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
        REQUIRE(m.count == m0.count);
        CHECK(m.first_is_candidate == m0.first_is_candidate);
        for (int k = 0; k < m0.count; ++k) {
          // Coordinates up to 10 m: rounding of ~1e-15 m per operation.
          const vec2 where = rot * m0.points[k].position + shift;
          const int j = find_point(m, where, 1e-13);
          REQUIRE(j >= 0);
          CHECK(std::abs(m.points[j].gap - m0.points[k].gap) < 1e-13);
          if (s.normal_defined) CHECK(near(m.points[j].normal, rot * m0.points[k].normal, 1e-14));
        }
        check_manifold(a, b, m, alert);
      }
    }
  }

  TEST_CASE("swapping the arguments flips first_is_candidate and gives the same points") {
    const double alert = 1e-2;
    const std::vector<std::pair<world_polygon, world_polygon>> pairs = {
        {box(0, 0, 1, 1), box(0.3, 1.002, 2.3, 2.002)},
        {box(-3, -1, 3, 0), box(0.2, -0.002, 0.7, 0.498)},
        {box(-1, -1, 1, 0),
         box(-0.5, -0.5, 0.5, 0.5).transformed({0.1, 1e-4 + std::sqrt(0.5)}, std::numbers::pi / 4)},
    };
    for (const auto& [a, b] : pairs) {
      const pair_manifold ab = collide_polygons(a.view(), b.view(), alert);
      const pair_manifold ba = collide_polygons(b.view(), a.view(), alert);
      REQUIRE(ab.count > 0);
      REQUIRE(ab.count == ba.count);
      CHECK(ab.first_is_candidate != ba.first_is_candidate);
      for (int k = 0; k < ab.count; ++k) {
        const int j = find_point(ba, ab.points[k].position, 0);
        REQUIRE(j >= 0);
        CHECK(ba.points[j].gap == ab.points[k].gap);
        CHECK(near(ba.points[j].normal, ab.points[k].normal, 0));
      }
    }
  }

  TEST_CASE("random convex pairs: gaps are signed distances along n, overlap is never missed") {
    const double alert = 0.05;
    cdbcm::rng g(2024);
    int overlapping = 0, near_miss = 0, two_points = 0;
    for (int trial = 0; trial < 20000; ++trial) {
      const auto a = cdbcm::test::random_convex(g, {0, 0});
      const double dir = g.uniform(0, 2 * std::numbers::pi), dist = g.uniform(0.2, 1.6);
      const auto b = cdbcm::test::random_convex(g, {dist * std::cos(dir), dist * std::sin(dir)});
      const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
      check_manifold(a, b, m, alert);

      const bool overlap = bg::intersects(to_boost(a), to_boost(b));
      if (overlap) {
        ++overlapping;
        // 0 in a - b: the deepest point of the manifold is the penetration depth (the minimum
        // translation distance of two convex polygons is along an edge normal).
        REQUIRE(m.count > 0);
        CHECK(min_gap(m) < 0);
        CHECK(std::abs(min_gap(m) + penetration_depth(a, b)) < 1e-12);
      } else {
        const double d = bg::distance(to_boost(a), to_boost(b));
        if (d < alert) {
          // Within the alert distance: at least one point, and the gap does not overestimate the
          // distance, except at the clipped end of two facing edges, tilted by at most 1e-2 rad, where
          // the gap along n is the distance divided by the cosine of the tilt.
          ++near_miss;
          REQUIRE(m.count > 0);
          CHECK(min_gap(m) <= d / std::cos(1e-2) + 1e-12);
          CHECK(min_gap(m) > -1e-12);
        }
      }
      if (m.count == 2) ++two_points;

      // Same points with the arguments swapped (random draws never tie exactly).
      const pair_manifold s = collide_polygons(b.view(), a.view(), alert);
      REQUIRE(s.count == m.count);
      if (m.count > 0) CHECK(s.first_is_candidate != m.first_is_candidate);
      for (int k = 0; k < m.count; ++k) CHECK(find_point(s, m.points[k].position, 0) >= 0);
    }
    // The draw covers the cases it claims to.
    CHECK(overlapping > 2000);
    CHECK(near_miss > 200);
    MESSAGE("overlapping ", overlapping, ", within alert ", near_miss, ", two-point ", two_points);
  }

  TEST_CASE("random face-to-face pairs: two points at the ends of the edge overlap") {
    const double alert = 0.05;
    cdbcm::rng g(99);
    int checked = 0;
    for (int trial = 0; trial < 5000; ++trial) {
      const auto a = cdbcm::test::random_convex(g, {0, 0});
      const auto b0 = cdbcm::test::random_convex(g, {0, 0});
      // Put edge j of b against edge k of a, anti-parallel up to a small tilt, at a small gap.
      const std::size_t k = g.below(static_cast<std::uint32_t>(a.vertices.size()));
      const std::size_t j = g.below(static_cast<std::uint32_t>(b0.vertices.size()));
      const vec2 na = a.normals[k], nb = b0.normals[j];
      const double tilt = g.uniform(-2e-3, 2e-3);
      const double turn = std::atan2(cdbcm::geometry::cross(nb, -na), nb.dot(-na)) + tilt;
      const auto b1 = b0.transformed({0, 0}, turn);
      const vec2 ak = a.vertices[k], ak1 = a.vertices[(k + 1) % a.vertices.size()];
      const vec2 bj = b1.vertices[j], bj1 = b1.vertices[(j + 1) % b1.vertices.size()];
      const double gap = g.uniform(-0.01, 0.03);
      const double slide = g.uniform(0.2, 0.8);
      // Midpoint of b's edge at a fraction `slide` along a's edge, `gap` above it.
      const vec2 target = ak + slide * (ak1 - ak) + gap * na;
      const auto b = b1.transformed(target - 0.5 * (bj + bj1), 0);
      const pair_manifold m = collide_polygons(a.view(), b.view(), alert);
      check_manifold(a, b, m, alert);
      // Only when the two edges are the SAT faces (another edge can be a better axis).
      if (m.count == 0) continue;
      const world_polygon& ref = m.first_is_candidate ? b : a;
      const std::size_t ref_edge = static_cast<std::size_t>(m.reference_edge);
      if (ref_edge != (m.first_is_candidate ? j : k)) continue;
      // A neighbour of the designated edge that is as anti-parallel (nearly collinear vertices) can be
      // the incident edge instead; the overlap ends below are those of the designated edges.
      const world_polygon& inc = m.first_is_candidate ? a : b;
      int facing_edges = 0;
      for (const auto& nq : inc.normals)
        facing_edges += nq.dot(ref.normals[ref_edge]) < -std::cos(0.02) ? 1 : 0;
      if (facing_edges > 1) continue;
      ++checked;
      REQUIRE(m.count == 2);
      // The ends of the overlap, projected on the reference edge, are the ends of the intersection of
      // the two edges' projections.
      const vec2 u = cdbcm::geometry::perp(ref.normals[ref_edge]);
      const vec2 r0 = ref.vertices[ref_edge], r1 = ref.vertices[(ref_edge + 1) % ref.vertices.size()];
      const vec2 i0 = m.first_is_candidate ? ak : b.vertices[j];
      const vec2 i1 = m.first_is_candidate ? ak1 : b.vertices[(j + 1) % b.vertices.size()];
      const double lo = std::max(0.0, std::min((i0 - r0).dot(u), (i1 - r0).dot(u)));
      const double hi = std::min((r1 - r0).dot(u), std::max((i0 - r0).dot(u), (i1 - r0).dot(u)));
      const double s0 = (m.points[0].position - r0).dot(u), s1 = (m.points[1].position - r0).dot(u);
      CHECK(std::abs(std::min(s0, s1) - lo) < 1e-12);
      CHECK(std::abs(std::max(s0, s1) - hi) < 1e-12);
    }
    CHECK(checked > 2500);
  }

  TEST_CASE("hysteresis: a tiny perturbation keeps the reference face and the feature keys") {
    const double alert = 1e-2, g = 1e-3;
    const auto a = box(0, 0, 1, 1);
    const pair_manifold m0 = collide_polygons(a.view(), box(0.2, 1 + g, 1.2, 2 + g).view(), alert);
    REQUIRE(m0.count == 2);
    REQUIRE(m0.reference_on_first);

    // b made 1e-6 longer: without history the longer face would become the reference.
    const auto b = box(0.2, 1 + g, 1.2 + 1e-6, 2 + g);
    const pair_manifold fresh = collide_polygons(a.view(), b.view(), alert);
    REQUIRE(fresh.count == 2);
    CHECK_FALSE(fresh.reference_on_first);

    const pair_manifold kept = collide_polygons(a.view(), b.view(), alert, &m0);
    REQUIRE(kept.count == 2);
    CHECK(kept.reference_on_first);
    CHECK(kept.reference_edge == m0.reference_edge);
    CHECK(kept.points[0].feature == m0.points[0].feature);
    CHECK(kept.points[1].feature == m0.points[1].feature);

    // Tilting b by 1e-4 rad about its centre makes a's face better by ~2e-5 m, less than the bias
    // (1e-3 m here): without history a's face wins, with b's face as history b's face stays.
    const vec2 c(0.7, 1.5 + g);
    const auto b2 = box(0.2, 1 + g, 1.2, 2 + g).transformed(-c, 0).transformed(c, 1e-4);
    CHECK(collide_polygons(a.view(), b2.view(), alert).reference_on_first);
    const pair_manifold tilt = collide_polygons(a.view(), b2.view(), alert, &fresh);
    CHECK_FALSE(tilt.reference_on_first);
    CHECK(tilt.reference_edge == fresh.reference_edge);

    // A clearly better face wins despite the history: b standing on a corner.
    const auto corner =
        box(-0.5, -0.5, 0.5, 0.5).transformed({0.5, 1 + g + std::sqrt(0.5)}, std::numbers::pi / 4);
    const pair_manifold flipped = collide_polygons(a.view(), corner.view(), alert, &fresh);
    REQUIRE(flipped.count == 1);
    CHECK(flipped.reference_on_first);

    // History for an edge the polygon does not have is ignored.
    pair_manifold bogus = m0;
    bogus.reference_edge = 40;
    CHECK(collide_polygons(a.view(), b.view(), alert, &bogus).reference_on_first == fresh.reference_on_first);
  }

  TEST_CASE("feature keys: pack and unpack, stable while a corner rocks on a face") {
    polygon_feature f;
    f.reference_edge = polygon_feature::max_reference_edge;
    f.incident_index = 1234;
    f.clipped = true;
    f.side = 1;
    f.reference_on_second = true;
    const polygon_feature u = polygon_feature::unpack(f.pack());
    CHECK(u.reference_edge == f.reference_edge);
    CHECK(u.incident_index == f.incident_index);
    CHECK(u.clipped == f.clipped);
    CHECK(u.side == f.side);
    CHECK(u.reference_on_second == f.reference_on_second);
    CHECK(polygon_feature::unpack(polygon_feature{}.pack()).incident_index == 0);

    // A square on its corner rocking by +-1e-3 rad: the incident edge switches between the two edges
    // around the corner, the key (reference edge, incident vertex) does not.
    const auto base = box(-1, -1, 1, 0);
    const auto square = box(-0.5, -0.5, 0.5, 0.5);
    std::uint32_t key = 0;
    for (const double rock : {-1e-3, -1e-6, 0.0, 1e-6, 1e-3}) {
      const auto b =
          square.transformed({0, 1e-4 + std::sqrt(0.5) * std::cos(rock)}, std::numbers::pi / 4 + rock);
      const pair_manifold m = collide_polygons(base.view(), b.view(), 1e-2);
      REQUIRE(m.count == 1);
      const polygon_feature p = polygon_feature::unpack(m.points[0].feature);
      CHECK_FALSE(p.clipped);
      if (key == 0) key = m.points[0].feature;
      CHECK(m.points[0].feature == key);
    }

    // A square sliding along a long face: the clipped end (on the side line) and the vertex end keep
    // their keys.
    const auto bar = box(-3, -1, 3, 0);
    const pair_manifold s0 = collide_polygons(box(2.5, 1e-3, 3.5, 1).view(), bar.view(), 1e-2);
    const pair_manifold s1 = collide_polygons(box(2.51, 1e-3, 3.51, 1).view(), bar.view(), 1e-2);
    REQUIRE(s0.count == 2);
    REQUIRE(s1.count == 2);
    // One end is the square's corner, the other its edge cut by the side line x = 3 of the bar's face;
    // both are keyed by the edge pair and the end of the overlap, so the keys differ only in the end.
    const auto f0 = polygon_feature::unpack(s0.points[0].feature),
               f1 = polygon_feature::unpack(s0.points[1].feature);
    CHECK(f0.clipped);
    CHECK(f1.clipped);
    CHECK(f0.incident_index == f1.incident_index);
    CHECK(f0.side != f1.side);
    CHECK(s0.points[0].feature == s1.points[0].feature);
    CHECK(s0.points[1].feature == s1.points[1].feature);
  }

  TEST_CASE("stacked equal squares: the side-side keys do not depend on round-off at the aligned corners") {
    // The upper square's corners sit exactly on the ends of the lower face, so whether an end is a
    // vertex or a clipped point is decided by round-off; the keys must not be.
    const auto lower = box(-1, -1, 1, 0);
    std::uint32_t keys[2] = {0, 0};
    for (const double eps : {0.0, 1e-15, -1e-15, 3e-16, -7e-16}) {
      const pair_manifold m = collide_polygons(box(-1 + eps, -eps, 1 - eps, 2).view(), lower.view(), 1e-2);
      REQUIRE(m.count == 2);
      if (keys[0] == 0) {
        keys[0] = m.points[0].feature;
        keys[1] = m.points[1].feature;
      }
      CHECK(m.points[0].feature == keys[0]);
      CHECK(m.points[1].feature == keys[1]);
    }
  }

  TEST_CASE("pentagon against a 16-gon ball: vertex contact at the exact gap") {
    // A pentagon vertex pointing at the middle of a ball edge: the ball's edge is the reference.
    const double d_ball = 15e-3, d_cell = 0.8e-3, g = 2e-6, alert = 50e-6;
    const world_polygon ball(cdbcm::geometry::regular_polygon(16, d_ball, std::numbers::pi / 16));
    // The edge between vertices 0 and 1 (at angles +-pi/16) is vertical at x = apothem.
    const double apothem = 0.5 * d_ball * std::cos(std::numbers::pi / 16);
    const world_polygon cell(
        cdbcm::geometry::regular_polygon(5, d_cell, std::numbers::pi, {apothem + g + 0.5 * d_cell, 0}));
    const pair_manifold m = collide_polygons(cell.view(), ball.view(), alert);
    REQUIRE(m.count == 1);
    CHECK(m.first_is_candidate);
    CHECK(m.points[0].gap == doctest::Approx(g).epsilon(1e-9));
    CHECK(near(m.points[0].position, {apothem + g, 0}, 1e-15));
    CHECK(near(m.points[0].normal, {1, 0}, 1e-15));
  }

  TEST_CASE("invalid input is rejected with the field named") {
    const auto a = box(0, 0, 1, 1);
    std::vector<vec2> two = {{0, 0}, {1, 0}};
    std::vector<vec2> three_normals = {{0, -1}, {1, 0}, {0, 1}};
    auto message = [](auto f) {
      try {
        f();
      } catch (const cdbcm::input_error& e) {
        return std::string(e.what());
      }
      return std::string();
    };
    CHECK(message([&] {
            collide_polygons(a.view(), {two, two}, 0.1);
          }).find("polygon b") != std::string::npos);
    CHECK(message([&] {
            collide_polygons({a.vertices, three_normals}, a.view(), 0.1);
          }).find("polygon a") != std::string::npos);
    CHECK(message([&] { collide_polygons(a.view(), a.view(), -1.0); }).find("alert_distance") !=
          std::string::npos);
    CHECK(message([&] { collide_polygons(a.view(), a.view(), NAN); }).find("alert_distance") !=
          std::string::npos);
  }
}

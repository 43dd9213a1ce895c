#pragma once
// Test helper: a polygon that owns world-space vertices and normals and hands out a polygon_view,
// the way the body store does, plus random convex polygons for property tests.

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <vector>

#include "cdbcm/contact/polygon_view.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/random.hpp"

namespace cdbcm::test {

struct world_polygon {
  std::vector<geometry::vec2> vertices, normals;

  world_polygon() = default;
  explicit world_polygon(const geometry::convex_polygon& p)
      : vertices(p.vertices().begin(), p.vertices().end()), normals(p.size()) {
    contact::compute_edge_normals(vertices, normals);
  }
  world_polygon(std::initializer_list<geometry::vec2> v) : world_polygon(geometry::convex_polygon(v)) {}

  contact::polygon_view view() const { return {vertices, normals}; }

  /// Rotated by `angle` (rad) about the origin, then shifted (m); normals are rotated, not recomputed.
  world_polygon transformed(const geometry::vec2& shift, double angle) const {
    world_polygon out;
    out.vertices.resize(vertices.size());
    out.normals.resize(normals.size());
    contact::transform_polygon(vertices, normals, shift, angle, out.vertices, out.normals);
    return out;
  }
};

/// Axis-aligned rectangle [x0, x1] x [y0, y1].
inline world_polygon box(double x0, double y0, double x1, double y1) {
  return world_polygon{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// A random convex polygon of 3..16 vertices and size ~ [0.2, 1] m around `center`.
inline world_polygon random_convex(rng& g, const geometry::vec2& center) {
  for (;;) {
    const int n = 3 + static_cast<int>(g.below(14));
    std::vector<double> angle(static_cast<std::size_t>(n));
    for (auto& a : angle) a = g.uniform(0, 2 * std::numbers::pi);
    std::sort(angle.begin(), angle.end());
    double widest = angle.front() + 2 * std::numbers::pi - angle.back();
    for (std::size_t k = 1; k < angle.size(); ++k) widest = std::max(widest, angle[k] - angle[k - 1]);
    if (widest > 0.9 * std::numbers::pi) continue;  // the centre would fall outside
    const double r = g.uniform(0.2, 1.0), stretch = g.uniform(0.5, 1.0);
    const geometry::mat2 rot = geometry::rotation(g.uniform(0, 2 * std::numbers::pi));
    std::vector<geometry::vec2> v;
    for (const double a : angle)
      v.push_back(center + rot * geometry::vec2(r * stretch * std::cos(a), r * std::sin(a)));
    try {
      return world_polygon(geometry::convex_polygon(std::move(v)));
    } catch (const input_error&) {
      // nearly coincident or collinear draws: try again
    }
  }
}

}  // namespace cdbcm::test

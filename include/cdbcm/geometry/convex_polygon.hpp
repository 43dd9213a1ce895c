#pragma once
// A validated convex polygon with counter-clockwise vertices, and its mass properties per
// unit thickness (area, centroid, polar second moment about the centroid).
//
// Mass properties (docs/theory.md, "Rigid bodies"): with c_k = x_k y_{k+1} - x_{k+1} y_k,
//   A = 1/2 sum c_k,  G = 1/(6A) sum (p_k + p_{k+1}) c_k,
//   J_O = 1/12 sum c_k (x_k^2 + x_k x_{k+1} + x_{k+1}^2 + y_k^2 + y_k y_{k+1} + y_{k+1}^2),
//   J_G = J_O - A |G|^2, so that a body of density rho has m = rho A and I = rho J_G.
// The sums are taken about the first vertex, which keeps them accurate far from the origin.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/aabb.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::geometry {

/// A validated convex polygon: at least three counter-clockwise vertices, no repeated or collinear
/// vertex, non-zero area. Area, centroid and polar moment are computed once at construction.
/// An instance always satisfies these invariants, which is why the vertices are read-only.
class convex_polygon {
 public:
  /// Relative tolerance (against the squared size of the polygon) below which a turn is
  /// treated as collinear and two vertices as repeated.
  static constexpr double relative_tolerance = 1e-12;

  convex_polygon() = default;

  /// Validates and stores the vertices. Clockwise input is reversed to counter-clockwise.
  /// Throws input_error for fewer than 3 vertices, a NaN or infinite coordinate, repeated
  /// vertices, zero area, a collinear or reflex vertex, or a self-overlapping outline;
  /// the message names the offending vertex index (of the input order).
  explicit convex_polygon(std::vector<vec2> vertices) : vertices_(std::move(vertices)) { validate(); }

  /// Same as the vector constructor: `convex_polygon{{0, 0}, {1, 0}, {0, 1}}`.
  convex_polygon(std::initializer_list<vec2> vertices) : convex_polygon(std::vector<vec2>(vertices)) {}

  /// Number of vertices.
  std::size_t size() const { return vertices_.size(); }
  /// Vertex k, counter-clockwise from vertex 0 (m).
  const vec2& vertex(std::size_t k) const { return vertices_[k]; }
  /// Vertex k (m).
  const vec2& operator[](std::size_t k) const { return vertices_[k]; }
  /// All vertices, counter-clockwise (m).
  std::span<const vec2> vertices() const { return vertices_; }
  /// Iterator to the first vertex.
  auto begin() const { return vertices_.begin(); }
  /// Iterator past the last vertex.
  auto end() const { return vertices_.end(); }

  /// Edge k runs from vertex k to vertex k+1.
  vec2 edge(std::size_t k) const { return vertices_[(k + 1) % size()] - vertices_[k]; }
  /// Outward unit normal of edge k.
  vec2 edge_normal(std::size_t k) const { return edge_unit_normal(edge(k)); }

  /// Area (m^2).
  double area() const { return area_; }
  /// Centroid (m).
  vec2 centroid() const { return centroid_; }
  /// Polar second moment of area about the centroid (m^4): I = density * polar_moment().
  double polar_moment() const { return polar_moment_; }

  /// Perimeter (m).
  double perimeter() const {
    double p = 0;
    for (std::size_t k = 0; k < size(); ++k) p += edge(k).norm();
    return p;
  }

  /// Largest distance from the centroid to a vertex (m): the radius of the bounding circle
  /// centred on the centroid, used by the broad phase.
  double bounding_radius() const {
    double r2 = 0;
    for (const auto& p : vertices_) r2 = std::max(r2, (p - centroid_).squaredNorm());
    return std::sqrt(r2);
  }

  /// Axis-aligned bounding box of the vertices (m).
  aabb bounding_box() const {
    aabb box{vertices_[0], vertices_[0]};
    for (const auto& p : vertices_) {
      box.min = box.min.cwiseMin(p);
      box.max = box.max.cwiseMax(p);
    }
    return box;
  }

  /// The polygon rotated by angle (radians, about the origin) and then translated by position.
  convex_polygon transformed(const vec2& position, double angle) const {
    const mat2 rot = rotation(angle);
    convex_polygon out = *this;
    for (auto& p : out.vertices_) p = rot * p + position;
    out.centroid_ = rot * centroid_ + position;
    return out;
  }

  /// The same polygon translated so that its centroid is the origin (the body frame).
  convex_polygon centered() const { return transformed(-centroid_, 0.0); }

  /// True if p lies inside or on the boundary (within tolerance * size).
  bool contains(const vec2& p, double tolerance = 0) const {
    for (std::size_t k = 0; k < size(); ++k)
      if (cross(edge(k), p - vertices_[k]) < -tolerance * edge(k).norm()) return false;
    return true;
  }

 private:
  void validate() {
    const std::size_t n = vertices_.size();
    if (n < 3) throw input_error("polygon", "needs at least 3 vertices, got " + std::to_string(n));
    for (std::size_t k = 0; k < n; ++k)
      if (!is_finite(vertices_[k]))
        throw input_error("polygon vertex " + std::to_string(k), "coordinate is NaN or infinite");

    const aabb box = bounding_box();
    const double scale = std::max(box.extent().maxCoeff(), 0.0);
    const double scale2 = scale * scale;
    if (!(scale > 0)) throw input_error("polygon", "all vertices coincide (zero area)");

    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b)
        if ((vertices_[a] - vertices_[b]).squaredNorm() <= relative_tolerance * relative_tolerance * scale2)
          throw input_error("polygon vertex " + std::to_string(b), "repeats vertex " + std::to_string(a));

    compute_mass_properties();
    if (std::abs(area_) <= relative_tolerance * scale2)
      throw input_error("polygon", "has zero area (collinear vertices)");

    // Indices refer to the caller's order even after a clockwise polygon is reversed.
    std::vector<std::size_t> input_index(n);
    for (std::size_t k = 0; k < n; ++k) input_index[k] = k;
    if (area_ < 0) {
      std::reverse(vertices_.begin(), vertices_.end());
      std::reverse(input_index.begin(), input_index.end());
      compute_mass_properties();
    }

    double turning = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const vec2 e_in = vertices_[k] - vertices_[(k + n - 1) % n];
      const vec2 e_out = vertices_[(k + 1) % n] - vertices_[k];
      const double turn = cross(e_in, e_out);
      if (turn <= relative_tolerance * e_in.norm() * e_out.norm() * 1e3) {
        throw input_error("polygon vertex " + std::to_string(input_index[k]),
                          turn < 0 ? "is reflex: the polygon is not convex"
                                   : "is collinear with its neighbours (degenerate polygon)");
      }
      turning += std::atan2(turn, e_in.dot(e_out));
    }
    // All left turns but winding more than once: a star-shaped, self-overlapping outline.
    if (std::abs(turning - 2 * std::numbers::pi) > 1e-6)
      throw input_error("polygon", "outline winds " +
                                       cdbcm::detail::format_value(turning / (2 * std::numbers::pi)) +
                                       " times: it is self-overlapping, not convex");
  }

  void compute_mass_properties() {
    const std::size_t n = vertices_.size();
    const vec2 origin = vertices_[0];
    double twice_area = 0, jo = 0;
    vec2 g_sum(0, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const vec2 p = vertices_[k] - origin;
      const vec2 q = vertices_[(k + 1) % n] - origin;
      const double c = cross(p, q);
      twice_area += c;
      g_sum += (p + q) * c;
      jo +=
          c * (p.x() * p.x() + p.x() * q.x() + q.x() * q.x() + p.y() * p.y() + p.y() * q.y() + q.y() * q.y());
    }
    area_ = 0.5 * twice_area;
    const vec2 g_local = g_sum / (3.0 * twice_area);
    centroid_ = origin + g_local;
    polar_moment_ = std::abs(jo / 12.0 - area_ * g_local.squaredNorm());
  }

  std::vector<vec2> vertices_;
  double area_ = 0;
  vec2 centroid_{0, 0};
  double polar_moment_ = 0;
};

}  // namespace cdbcm::geometry

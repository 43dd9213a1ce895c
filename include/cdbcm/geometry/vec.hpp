#pragma once
// 2D vector and matrix aliases over Eigen, and the planar cross products used everywhere.
// Conventions (docs/theory.md): the plane is (x, y), z points out of it, and for a scalar
// rate w, "w x r" is w * (-r_y, r_x).

#include <Eigen/Core>
#include <cmath>

namespace cdbcm::geometry {

using vec2 = Eigen::Matrix<double, 2, 1>;
using mat2 = Eigen::Matrix<double, 2, 2>;

/// Scalar cross product a x b = a_x b_y - a_y b_x (the z component of the 3D cross product).
inline double cross(const vec2& a, const vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// z x a: the vector a turned by +90 degrees.
inline vec2 perp(const vec2& a) {
  return {-a.y(), a.x()};
}

/// w z x r for a scalar angular rate w: the velocity of a point at lever arm r.
inline vec2 cross(double w, const vec2& r) {
  return {-w * r.y(), w * r.x()};
}

/// Rotation matrix of angle phi (radians, counter-clockwise).
inline mat2 rotation(double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  mat2 m;
  m << c, -s, s, c;
  return m;
}

/// The outward unit normal (e_y, -e_x)/|e| of an edge e of a counter-clockwise polygon (m -> 1).
/// Written out in scalars on purpose, instead of Eigen's `vec2(e.y(), -e.x()).normalized()`:
/// GCC 12.2 at -O2 with AVX-512VL (`-march=native` on a Xeon of this project's machines) compiled
/// that expression inside a loop over a polygon's edges into code that divided only the x
/// component by |e|, so every normal had the wrong length and direction and the narrow phase
/// reported overlaps between bodies that were apart (docs/decisions.md, "Physics independent of
/// the compiler's flags"). Same operations, same rounding as the Eigen form where that one is
/// compiled right: |e| = sqrt(e_x^2 + e_y^2), then one division per component. The caller
/// guarantees |e| > 0 (a validated polygon has no edge of zero length).
inline vec2 edge_unit_normal(const vec2& e) {
  const double ex = e.x(), ey = e.y();
  const double length = std::sqrt(ey * ey + ex * ex);
  return vec2(ey / length, -ex / length);
}

inline bool is_finite(const vec2& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y());
}

}  // namespace cdbcm::geometry

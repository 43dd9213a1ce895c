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

inline bool is_finite(const vec2& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y());
}

}  // namespace cdbcm::geometry

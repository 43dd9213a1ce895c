#pragma once
// Regular n-gons by circumscribed diameter: the paper's powder pentagons (n = 5) and its
// unbreakable balls (n = 16). The size of a particle in the paper is the diameter of its
// circumscribed circle, so that is the parameter here.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"

namespace cdbcm::geometry {

/// A regular polygon with `sides` vertices on the circle of diameter `circumscribed_diameter`
/// (m) centred at `center`; vertex 0 sits at polar angle `angle` (radians).
inline convex_polygon regular_polygon(int sides, double circumscribed_diameter, double angle = 0.0,
                                      const vec2& center = vec2(0, 0)) {
  if (sides < 3)
    throw input_error("sides", "a regular polygon needs at least 3 sides, got " + std::to_string(sides));
  require_positive("circumscribed_diameter", circumscribed_diameter);
  require_finite("angle", angle);
  const double r = 0.5 * circumscribed_diameter;
  std::vector<vec2> v;
  v.reserve(static_cast<std::size_t>(sides));
  for (int k = 0; k < sides; ++k) {
    const double a = angle + 2.0 * std::numbers::pi * k / sides;
    v.emplace_back(center.x() + r * std::cos(a), center.y() + r * std::sin(a));
  }
  return convex_polygon(std::move(v));
}

/// Area of a regular n-gon of circumscribed radius r: n/2 r^2 sin(2 pi / n).
inline double regular_polygon_area(int sides, double circumradius) {
  return 0.5 * sides * circumradius * circumradius * std::sin(2.0 * std::numbers::pi / sides);
}

/// Polar second moment about the centre of a regular n-gon of circumradius r:
/// J = A r^2 (1 + 2 cos^2(pi/n)) / 6.
inline double regular_polygon_polar_moment(int sides, double circumradius) {
  const double c = std::cos(std::numbers::pi / sides);
  return regular_polygon_area(sides, circumradius) * circumradius * circumradius * (1.0 + 2.0 * c * c) / 6.0;
}

}  // namespace cdbcm::geometry

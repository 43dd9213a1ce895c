#pragma once
// Random convex polygons and point sets shared by the geometry tests: hulls of random points
// (through Boost.Geometry, independent of the code under test), of random size, orientation and
// position.

#include <cmath>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/boost_adapt.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/random.hpp"

namespace cdbcm::geometry::testing {

/// Log-uniform number in [lo, hi].
inline double log_uniform(rng& g, double lo, double hi) {
  return lo * std::pow(hi / lo, g.uniform());
}

/// Uniform point in the disk of radius r centred at c.
inline vec2 in_disk(rng& g, const vec2& c, double r) {
  const double rho = r * std::sqrt(g.uniform()), phi = g.uniform(0, 2 * std::numbers::pi);
  return c + rho * vec2(std::cos(phi), std::sin(phi));
}

/// Convex hull of 3..max_points uniform points of the disk of diameter `size` (m) centred at
/// `center`, retried in the (rare) case the hull is too flat to be a valid convex_polygon.
inline convex_polygon random_hull(rng& g, const vec2& center, double size, int max_points = 24) {
  for (;;) {
    boost::geometry::model::multi_point<vec2> pts;
    const int n = 3 + static_cast<int>(g.below(static_cast<std::uint32_t>(max_points - 2)));
    for (int k = 0; k < n; ++k) pts.push_back(in_disk(g, center, 0.5 * size));
    ring hull;
    boost::geometry::convex_hull(pts, hull);
    try {
      return from_ring(hull);
    } catch (const input_error&) {
    }
  }
}

/// A random hull whose size is log-uniform in [min_size, max_size] (m), centred in a random
/// direction at a distance of up to max_offset sizes from the origin (log-uniform from 1e-2).
/// The default, 300 sizes, is a 0.5 mm cell 0.15 m from a drum's axis. Coordinates that far out
/// carry rounding of eps * offset, which is what limits relative accuracies to ~eps * offset / size.
inline convex_polygon random_polygon(rng& g, double min_size, double max_size, double max_offset = 300) {
  const double size = log_uniform(g, min_size, max_size);
  const double offset = size * log_uniform(g, 1e-2, max_offset);
  const double phi = g.uniform(0, 2 * std::numbers::pi);
  return random_hull(g, offset * vec2(std::cos(phi), std::sin(phi)), size);
}

/// random_polygon, redrawn until its area is at least a tenth of its squared size (bounding-box
/// side), like a Voronoi cell: relative area errors of order eps |x| perimeter / area then stay
/// within 40 eps |x| / size.
inline convex_polygon random_fat_polygon(rng& g, double min_size, double max_size, double max_offset = 300) {
  for (;;) {
    auto p = random_polygon(g, min_size, max_size, max_offset);
    const double size = p.bounding_box().extent().maxCoeff();
    if (p.area() >= 0.1 * size * size) return p;
  }
}

}  // namespace cdbcm::geometry::testing

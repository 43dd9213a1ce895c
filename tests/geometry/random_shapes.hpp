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

/// A random hull whose size is log-uniform in [min_size, max_size] (m) and whose centre is at
/// most max_offset (m) from the origin in each coordinate.
inline convex_polygon random_polygon(rng& g, double min_size, double max_size, double max_offset) {
  const double size = log_uniform(g, min_size, max_size);
  const vec2 center(g.uniform(-max_offset, max_offset), g.uniform(-max_offset, max_offset));
  return random_hull(g, center, size);
}

}  // namespace cdbcm::geometry::testing

#pragma once
// Smallest enclosing circle of a planar point set: the fragment size of physics.md section 5.4 is
// its diameter (for a regular polygon, the circumscribed diameter of [P]).
//
// Welzl's randomized algorithm in its iterative form (Welzl 1991; de Berg et al., Computational
// Geometry, section 4.7): after a random permutation, point i that falls outside the circle of
// points 0..i-1 lies on the boundary of the new circle, which is found by the same incremental
// pass over 0..i-1 with one, then two boundary points fixed. Three nested loops replace the
// recursion (no stack depth issue for large sets) and the expected work is O(n) for every input,
// because the permutation is random (cdbcm::rng, so the result is reproducible for a seed).
//
// Robustness: a point within a relative 1e-14 (plus a few ulps of the coordinates) of the current
// circle counts as inside, three (near-)collinear boundary points fall back to the circle on
// their farthest pair, and a final pass sets the radius to the largest centre-to-point distance,
// so that every point is inside the returned circle up to the rounding of that distance.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/vec.hpp"
#include "cdbcm/random.hpp"

namespace cdbcm::geometry {

/// A circle: the smallest enclosing circle of a fragment gives its size.
struct circle {
  vec2 center{0, 0};  ///< (m)
  double radius = 0;  ///< (m)

  /// Diameter (m): the size of a fragment.
  double diameter() const { return 2 * radius; }
  /// True if p is inside or on the circle, up to tolerance (m).
  bool contains(const vec2& p, double tolerance = 0) const {
    return (p - center).norm() <= radius + tolerance;
  }
};

namespace detail {

/// The circle with segment [a, b] as a diameter.
inline circle diameter_circle(const vec2& a, const vec2& b) {
  const vec2 c = 0.5 * (a + b);
  return {c, std::max((a - c).norm(), (b - c).norm())};
}

/// The circle through a, b and c, or the circle on their farthest pair if they are collinear.
inline circle circle_through(const vec2& a, const vec2& b, const vec2& c) {
  // Circumcentre relative to a, which keeps the arithmetic accurate far from the origin.
  const vec2 ab = b - a, ac = c - a;
  const double d = 2 * cross(ab, ac);
  if (d != 0) {
    const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
    const vec2 u((ac.y() * ab2 - ab.y() * ac2) / d, (ab.x() * ac2 - ac.x() * ab2) / d);
    const vec2 center = a + u;
    if (is_finite(center))
      return {center, std::max({(a - center).norm(), (b - center).norm(), (c - center).norm()})};
  }
  const double lab = ab.squaredNorm(), lac = ac.squaredNorm(), lbc = (c - b).squaredNorm();
  if (lab >= lac && lab >= lbc) return diameter_circle(a, b);
  return lac >= lbc ? diameter_circle(a, c) : diameter_circle(b, c);
}

/// Membership test with the slack described in the header comment, as a squared-distance bound.
struct inside_test {
  double absolute_slack;  ///< (m)
  double bound2 = 0;      ///< (m^2)
  void set(const circle& c) {
    const double r = c.radius * (1 + 1e-14) + absolute_slack;
    bound2 = r * r;
  }
  bool operator()(const circle& c, const vec2& p) const { return (p - c.center).squaredNorm() <= bound2; }
};

}  // namespace detail

/// Smallest enclosing circle of `points`, which it reorders (a random permutation drawn from
/// `seed`): use it on a scratch buffer in hot loops to avoid the copy. Duplicate and collinear
/// points are fine; one point gives radius 0. Throws input_error for an empty set, a non-finite
/// coordinate, or more than 2^32 - 1 points.
inline circle smallest_enclosing_circle_in_place(std::span<vec2> points, std::uint64_t seed = 0) {
  const std::size_t n = points.size();
  if (n == 0) throw input_error("points", "the smallest enclosing circle needs at least one point");
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw input_error("points",
                      std::string("at most 2^32 - 1 points are supported, got ") + std::to_string(n));
  double max_abs = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!is_finite(points[k]))
      throw input_error(std::string("point ") + std::to_string(k), "coordinate is NaN or infinite");
    max_abs = std::max(max_abs, points[k].cwiseAbs().maxCoeff());
  }

  rng g(seed);
  for (std::size_t i = n - 1; i > 0; --i)
    std::swap(points[i], points[g.below(static_cast<std::uint32_t>(i + 1))]);

  // A few ulps of the largest coordinate: the rounding of p - center far from the origin.
  detail::inside_test inside{8 * std::numeric_limits<double>::epsilon() * max_abs};
  circle c{points[0], 0};
  inside.set(c);
  for (std::size_t i = 1; i < n; ++i) {
    if (inside(c, points[i])) continue;
    c = {points[i], 0};
    inside.set(c);
    for (std::size_t j = 0; j < i; ++j) {
      if (inside(c, points[j])) continue;
      c = detail::diameter_circle(points[i], points[j]);
      inside.set(c);
      for (std::size_t k = 0; k < j; ++k) {
        if (inside(c, points[k])) continue;
        c = detail::circle_through(points[i], points[j], points[k]);
        inside.set(c);
      }
    }
  }

  double r2 = 0;
  for (const auto& p : points) r2 = std::max(r2, (p - c.center).squaredNorm());
  c.radius = std::sqrt(r2);
  return c;
}

/// Smallest enclosing circle of `points` (left untouched; one copy is made). `seed` only selects
/// the random order, which changes nothing but the last bits of the result.
inline circle smallest_enclosing_circle(std::span<const vec2> points, std::uint64_t seed = 0) {
  std::vector<vec2> scratch(points.begin(), points.end());
  return smallest_enclosing_circle_in_place(scratch, seed);
}

}  // namespace cdbcm::geometry

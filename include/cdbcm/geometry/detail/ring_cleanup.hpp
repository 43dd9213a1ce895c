#pragma once
// Clean-up of a vertex loop before it becomes a convex_polygon: weld consecutive near-duplicate
// vertices and remove (near-)collinear ones, with exactly the tolerances convex_polygon's
// validation applies, so that a cleaned loop cut from a valid polygon always validates.
// Shared by half-plane clipping, convex intersection and the Boost.Geometry ring conversion.

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::geometry::detail {

/// Largest side of the bounding box of the points (m); 0 for an empty set.
inline double extent_of(std::span<const vec2> v) {
  if (v.empty()) return 0.0;
  vec2 lo = v[0], hi = v[0];
  for (const auto& p : v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).maxCoeff();
}

/// True if the turn prev -> cur -> next is too small for convex_polygon to accept (it rejects
/// cross(e_in, e_out) <= 1e-9 |e_in| |e_out|). With drop_reflex, clearly reflex turns count too.
/// The expression mirrors convex_polygon::validate term by term so that the two agree bitwise.
inline bool is_flat_turn(const vec2& prev, const vec2& cur, const vec2& next, bool drop_reflex) {
  const vec2 e_in = cur - prev;
  const vec2 e_out = next - cur;
  const double turn = cross(e_in, e_out);
  const double threshold = convex_polygon::relative_tolerance * e_in.norm() * e_out.norm() * 1e3;
  return drop_reflex ? turn <= threshold : std::abs(turn) <= threshold;
}

/// Welds consecutive vertices (cyclically) closer than weld_distance (m), keeping the first of
/// each cluster, and removes flat turns, repeating until neither applies: removing a backtracking
/// vertex can bring its neighbours together, and welding can flatten a turn. Works in place on
/// v, whose first (returned) count vertices are the result; never allocates.
inline std::size_t clean_loop(std::span<vec2> v, double weld_distance, bool drop_reflex) {
  const double weld2 = weld_distance * weld_distance;
  std::size_t n = v.size();
  for (;;) {
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (m > 0 && (v[i] - v[m - 1]).squaredNorm() <= weld2) continue;
      v[m++] = v[i];
    }
    while (m > 1 && (v[m - 1] - v[0]).squaredNorm() <= weld2) --m;
    n = m;
    if (n < 3) return n;  // the caller decides what an unusable remainder means

    bool removed = false;
    for (std::size_t i = 0; i < n && n >= 3;) {
      if (is_flat_turn(v[(i + n - 1) % n], v[i], v[(i + 1) % n], drop_reflex)) {
        std::copy(v.begin() + static_cast<std::ptrdiff_t>(i + 1), v.begin() + static_cast<std::ptrdiff_t>(n),
                  v.begin() + static_cast<std::ptrdiff_t>(i));
        --n;
        removed = true;
      } else {
        ++i;
      }
    }
    if (!removed) return n;
  }
}

/// clean_loop on a whole vector, resized to the result.
inline void clean_ring(std::vector<vec2>& v, double weld_distance, bool drop_reflex) {
  v.resize(clean_loop(v, weld_distance, drop_reflex));
}

/// Twice the signed area of the loop (m^2), summed about its first vertex like convex_polygon does.
inline double twice_signed_area(std::span<const vec2> v) {
  double twice = 0;
  for (std::size_t k = 1; k + 1 < v.size(); ++k) twice += cross(v[k] - v[0], v[k + 1] - v[0]);
  return twice;
}

/// True if the counter-clockwise loop is usable as a convex_polygon after clean_loop: at least 3
/// vertices and an area above convex_polygon's zero-area threshold.
inline bool has_positive_area(std::span<const vec2> v) {
  if (v.size() < 3) return false;
  const double scale = extent_of(v);
  return 0.5 * twice_signed_area(v) > convex_polygon::relative_tolerance * scale * scale;
}

/// Cleans a counter-clockwise loop cut from a convex polygon and tells whether a valid convex
/// polygon remains; on false the loop is cleared.
inline bool finish_convex_loop(std::vector<vec2>& v, double weld_distance) {
  clean_ring(v, weld_distance, /*drop_reflex=*/true);
  if (has_positive_area(v)) return true;
  v.clear();
  return false;
}

}  // namespace cdbcm::geometry::detail

#pragma once
// Clipping of a convex polygon by one half-plane (one Sutherland-Hodgman stage): the building
// block of the Voronoi cells of physics.md section 5.1,
//   C_i = P  intersected with  {x : (x - (s_i + s_j)/2) . (s_j - s_i) <= 0}  for every j != i.
//
// The kept side is H = {x : (x - point) . normal <= 0}: `normal` is the OUTWARD normal of the kept
// half-plane (it points to the side that is cut away) and may have any nonzero length.
//
// Robustness. Tolerances are relative to a length scale L (by default the polygon's size; the
// Voronoi generator passes the parent's so that all its cells agree; L must not be smaller than
// the polygon):
//  - a vertex within 1e-9 L of the line counts as lying on it: both complementary clips keep it
//    as is and no intersection point is created next to it, so that a line through a vertex
//    gives neither a duplicate vertex nor a sliver. 1e-9 is convex_polygon's flatness limit (it
//    rejects turns whose sine is below 1e-9): an edge that the line crosses then rises more than
//    2e-9 L across it, so it crosses at an angle convex_polygon accepts;
//  - output vertices closer than 1e-12 L (convex_polygon::relative_tolerance) are merged, and
//    turns too flat for convex_polygon are removed;
//  - both sides of the cut are built. If the side cut away is a sliver (nothing valid remains of
//    it after the clean-up), the polygon is returned unchanged; if the kept side is, the result is
//    empty; if both are, the side whose normal is lexicographically positive keeps the polygon.
//    Either way the polygon is never split into less than itself.
// Intersection points are computed from the edge's own endpoints and signed distances, which are
// bitwise the same for `normal` and `-normal`, so the two sides of one cut share their cut
// vertices exactly and their areas add up to the original to rounding: each cut vertex is rounded
// by about eps |x| (x its coordinates), so the sum is exact to ~eps |x| perimeter, i.e. ~1e-16
// times the distance from the origin in sizes, relative. The only exception is a vertex within
// 1e-9 L of the line whose neighbouring side is within 1e-9 rad of it (a sliver triangle whose
// angle convex_polygon cannot represent goes to neither side): at most 1e-9 L^2 is lost.

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/detail/ring_cleanup.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::geometry {

/// Relative tolerances of clipping, against the length scale L (see the header comment).
inline constexpr double clip_on_line_tolerance = convex_polygon::relative_tolerance * 1e3;
inline constexpr double clip_weld_tolerance = convex_polygon::relative_tolerance;

/// Default length scale of a polygon for clipping (m): the largest side of its bounding box.
inline double clip_length_scale(std::span<const vec2> polygon) {
  return detail::extent_of(polygon);
}

namespace detail {
inline std::string format_point(const vec2& p) {
  // Appending, rather than "literal" + std::string, sidesteps a g++ 12 -Wrestrict false positive.
  std::string s = "(";
  s += cdbcm::detail::format_value(p.x());
  s += ", ";
  s += cdbcm::detail::format_value(p.y());
  s += ")";
  return s;
}

inline void require_clip_line(const vec2& point, const vec2& normal) {
  if (!is_finite(point))
    throw input_error("clip point", std::string("must be finite, got ") + format_point(point));
  if (!is_finite(normal) || !(normal.squaredNorm() > 0))
    throw input_error("clip normal", std::string("must be finite and nonzero, got ") + format_point(normal));
}

/// The point where edge a -> b crosses the line, from the signed distances s_a, s_b (opposite
/// signs). Interpolating from the nearer endpoint keeps the point accurate and on the segment.
inline vec2 crossing(const vec2& a, const vec2& b, double s_a, double s_b) {
  const double t = s_a / (s_a - s_b);
  if (t <= 0.5) return a + t * (b - a);
  return b + (s_b / (s_b - s_a)) * (a - b);
}
}  // namespace detail

/// Clips the convex counter-clockwise loop `polygon` (the vertices of a convex_polygon or the
/// output of a previous clip) to {x : (x - point) . normal <= 0} and writes the result, again a
/// clean counter-clockwise loop, into `out`. Returns false, with `out` empty, if nothing of
/// positive area remains (an empty `polygon` stays empty). If no vertex is beyond the line, `out`
/// is an exact copy of `polygon`.
///   point     (m)   any point of the line;
///   normal    (any unit, nonzero) outward normal of the kept half-plane;
///   length_scale (m) the length L the tolerances refer to: a vertex within 1e-9 L of the line
///                   lies on it, output vertices closer than 1e-12 L are merged. Clipping the
///                   result again by the same line with the same L returns it unchanged.
/// Allocation-free once out.capacity() >= 2 (polygon.size() + 1), as both sides are built in `out`
/// (reuse the buffers in a loop: the first call reserves that much);
/// `out` must not share storage with `polygon`. Throws input_error for a non-finite point or a
/// zero or non-finite normal.
inline bool clip_half_plane_into(std::span<const vec2> polygon, const vec2& point, const vec2& normal,
                                 std::vector<vec2>& out, double length_scale) {
  detail::require_clip_line(point, normal);
  require_non_negative("clip length_scale", length_scale);
  out.clear();
  const std::size_t n = polygon.size();
  if (n < 3) return false;
  const std::less<const vec2*> before;
  if (before(polygon.data(), out.data() + out.capacity()) && before(out.data(), polygon.data() + n))
    throw input_error("clip output", "must not share storage with the polygon being clipped");
  // Room for the kept side and, behind it, the side cut away.
  out.reserve(2 * (n + 1));

  // The on-line distance in units of the signed distance (x - point) . normal.
  const double band = clip_on_line_tolerance * length_scale * normal.norm();
  // -1 inside, 0 on the line, +1 beyond it.
  const auto side = [band](double s) { return s > band ? 1 : (s < -band ? -1 : 0); };
  const double s_first = (polygon[0] - point).dot(normal);
  // One Sutherland-Hodgman pass keeping the vertices with side * keep >= 0.
  const auto pass = [&](int keep) {
    bool any_in = false, any_out = false;
    double s_a = s_first;
    for (std::size_t i = 0; i < n; ++i) {
      const vec2& a = polygon[i];
      const vec2& b = polygon[i + 1 < n ? i + 1 : 0];
      const double s_b = i + 1 < n ? (b - point).dot(normal) : s_first;
      const int side_a = side(s_a), side_b = side(s_b);
      any_in = any_in || side_a * keep > 0;
      any_out = any_out || side_a * keep < 0;
      if (side_a * keep >= 0) out.push_back(a);
      if (side_a * side_b < 0) out.push_back(detail::crossing(a, b, s_a, s_b));
      s_a = s_b;
    }
    return std::pair{any_in, any_out};
  };

  const auto [any_in, any_out] = pass(-1);
  if (!any_out) return true;  // nothing cut: out is polygon, unchanged
  if (!any_in) {              // at most a segment on the line is left
    out.clear();
    return false;
  }
  const std::size_t kept_size = out.size();
  pass(+1);
  const double weld = clip_weld_tolerance * length_scale;
  const std::span<vec2> kept(out.data(), kept_size);
  const std::span<vec2> cut_away(out.data() + kept_size, out.size() - kept_size);
  const std::size_t kept_clean = detail::clean_loop(kept, weld, /*drop_reflex=*/true);
  const std::size_t cut_away_clean = detail::clean_loop(cut_away, weld, /*drop_reflex=*/true);
  const bool kept_valid = detail::has_positive_area(kept.first(kept_clean));
  const bool cut_away_valid = detail::has_positive_area(cut_away.first(cut_away_clean));
  const bool positive_normal = normal.x() > 0 || (normal.x() == 0 && normal.y() > 0);
  if (!cut_away_valid && (kept_valid || positive_normal)) {
    out.assign(polygon.begin(), polygon.end());  // only a sliver would be cut off
    return true;
  }
  if (!kept_valid) {
    out.clear();
    return false;
  }
  out.resize(kept_clean);
  return true;
}

/// As above with the polygon's own size as length scale, clip_length_scale(polygon).
inline bool clip_half_plane_into(std::span<const vec2> polygon, const vec2& point, const vec2& normal,
                                 std::vector<vec2>& out) {
  return clip_half_plane_into(polygon, point, normal, out, clip_length_scale(polygon));
}

/// The part of p in {x : (x - point) . normal <= 0}, or nullopt if it has no area. `normal` (any
/// nonzero length) points away from the kept side. Tolerances are relative to p's size.
inline std::optional<convex_polygon> clip_half_plane(const convex_polygon& p, const vec2& point,
                                                     const vec2& normal) {
  std::vector<vec2> out;
  if (!clip_half_plane_into(p.vertices(), point, normal, out)) return std::nullopt;
  return convex_polygon(std::move(out));
}

}  // namespace cdbcm::geometry

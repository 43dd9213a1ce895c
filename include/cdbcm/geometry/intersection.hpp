#pragma once
// Intersection of two convex polygons with Boost.Geometry's overlay (bg::intersection), and the
// overlap area. The intersection of two convex sets is convex, so the result is one convex
// polygon or nothing.
//
// Accuracy. Boost 1.74 by default snaps the inputs of an overlay to an integer grid of about 1e7
// cells across their bounding box ("rescaling") before computing turn points, which limits the
// vertices to ~1e-8 relative accuracy. The overlay is therefore run with Boost's no-rescale policy
// (what bg::intersection does anyway when BOOST_GEOMETRY_NO_ROBUSTNESS is defined, and by default
// in later Boost versions): the vertices are then exact to a few ulps of the coordinates, i.e.
// relative to the polygons' size, to about 1e-16 |offset| / size.
//
// The overlay runs on Boost's own point_xy rings rather than on vec2: Boost's overlay default-
// constructs boxes of points, and Eigen's uninitialised storage makes g++ 12 report
// -Wmaybe-uninitialized inside Boost at -O2 and above. Copying the few vertices costs far less
// than the overlay itself.

#include <algorithm>
#include <optional>
#include <vector>

#include "cdbcm/geometry/boost_adapt.hpp"  // all of Boost.Geometry, included in one place
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/detail/ring_cleanup.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::geometry {

namespace detail {

using overlay_point = boost::geometry::model::d2::point_xy<double>;
using overlay_ring = boost::geometry::model::ring<overlay_point, /*clockwise*/ false, /*closed*/ false>;

inline overlay_ring to_overlay_ring(const convex_polygon& p) {
  overlay_ring r;
  r.reserve(p.size());
  for (const auto& v : p) r.emplace_back(v.x(), v.y());
  return r;
}

/// bg::intersection without rescaling to the integer grid (see the header comment).
template <typename Geometry1, typename Geometry2, typename GeometryOut>
void intersection_without_rescaling(const Geometry1& a, const Geometry2& b, GeometryOut& out) {
#if defined(BOOST_GEOMETRY_USE_RESCALING)
  using strategy =
      typename boost::geometry::strategy::relate::services::default_strategy<Geometry1, Geometry2>::type;
  boost::geometry::dispatch::intersection<Geometry1, Geometry2>::apply(
      a, b, boost::geometry::detail::no_rescale_policy(), out, strategy());
#else
  boost::geometry::intersection(a, b, out);
#endif
}

}  // namespace detail

/// The intersection of a and b, or nullopt if they are disjoint or only touch (zero area).
/// Vertices closer than convex_polygon::relative_tolerance times the larger polygon's size are
/// merged and flat turns removed, as for half-plane clipping.
inline std::optional<convex_polygon> intersect(const convex_polygon& a, const convex_polygon& b) {
  if (!a.bounding_box().overlaps(b.bounding_box())) return std::nullopt;
  std::vector<detail::overlay_ring> pieces;
  detail::intersection_without_rescaling(detail::to_overlay_ring(a), detail::to_overlay_ring(b), pieces);
  if (pieces.empty()) return std::nullopt;

  std::vector<vec2> v;
  if (pieces.size() == 1) {
    for (const auto& q : pieces.front()) v.emplace_back(q.x(), q.y());
  } else {
    // Convex inputs give one piece in exact arithmetic; several can only be the same convex
    // region split by round-off along a touching edge, which their hull reassembles.
    boost::geometry::model::multi_point<detail::overlay_point> all;
    for (const auto& piece : pieces) all.insert(all.end(), piece.begin(), piece.end());
    detail::overlay_ring hull;
    boost::geometry::convex_hull(all, hull);
    for (const auto& q : hull) v.emplace_back(q.x(), q.y());
  }
  if (detail::twice_signed_area(v) < 0) std::reverse(v.begin(), v.end());
  const double tolerance = convex_polygon::relative_tolerance *
                           std::max(detail::extent_of(a.vertices()), detail::extent_of(b.vertices()));
  if (!detail::finish_convex_loop(v, tolerance)) return std::nullopt;
  return convex_polygon(std::move(v));
}

/// Area of the intersection of a and b (m^2); 0 if they are disjoint or only touch.
inline double overlap_area(const convex_polygon& a, const convex_polygon& b) {
  const auto common = intersect(a, b);
  return common ? common->area() : 0.0;
}

}  // namespace cdbcm::geometry

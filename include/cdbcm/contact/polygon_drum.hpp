#pragma once
// Polygon against the inner wall of a circular drum of centre c and radius R_d (physics.md §3.3):
// for each vertex p, g = R_d - |p - c| and n = (c - p)/|c - p|, from the wall (the antagonist) into
// the drum, with x_c = p. A straight edge cannot fit the concave arc, so only vertices touch it.

#include <cmath>
#include <cstdint>
#include <vector>

#include "cdbcm/contact/contact_point.hpp"
#include "cdbcm/contact/polygon_view.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::contact {

/// Appends one point per vertex with gap < alert_distance (m) to `out` and returns how many it appended;
/// feature = vertex index. `center` (m), `radius` (m) > 0. `out` is the caller's buffer, so that the
/// steady state allocates nothing. Throws input_error for a non-finite centre, a radius <= 0, a negative
/// alert distance or an invalid view.
inline int collide_polygon_drum(const polygon_view& poly, const geometry::vec2& center, double radius,
                                double alert_distance, std::vector<contact_point>& out) {
  detail::require_valid_view("polygon", poly);
  require_finite("center.x", center.x());
  require_finite("center.y", center.y());
  require_positive("radius", radius);
  require_non_negative("alert_distance", alert_distance);
  int appended = 0;
  for (std::size_t k = 0; k < poly.vertices.size(); ++k) {
    const geometry::vec2 to_center = center - poly.vertices[k];
    const double dist = to_center.norm();
    const double gap = radius - dist;
    // A vertex at the very centre has no normal; it is R_d away from the wall, far beyond any alert.
    if (!(gap < alert_distance) || !(dist > 0)) continue;
    out.push_back({poly.vertices[k], to_center / dist, gap, static_cast<std::uint32_t>(k)});
    ++appended;
  }
  return appended;
}

}  // namespace cdbcm::contact

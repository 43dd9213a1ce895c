#pragma once
// Polygon against a half-plane wall {x : (x - p0).n_w >= 0} (physics.md §3.3): platens, inclines,
// floors. The solid lies on the far side of the line and n_w points into the free space, so for each
// vertex p, g = (p - p0).n_w with normal n_w (the wall is the antagonist) and x_c = p. An edge lying
// along the plane gives its two end vertices, i.e. the two ends of the contact line.

#include <cmath>
#include <cstdint>
#include <vector>

#include "cdbcm/contact/contact_point.hpp"
#include "cdbcm/contact/polygon_view.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::contact {

/// Appends one point per vertex with gap < alert_distance (m) to `out` and returns how many it appended;
/// feature = vertex index. `p0` (m) is a point of the boundary line and `n_w` its unit normal. Throws
/// input_error for non-finite input, |n_w| differing from 1 by more than 1e-9, a negative alert
/// distance or an invalid view.
inline int collide_polygon_half_plane(const polygon_view& poly, const geometry::vec2& p0,
                                      const geometry::vec2& n_w, double alert_distance,
                                      std::vector<contact_point>& out) {
  detail::require_valid_view("polygon", poly);
  require_finite("p0.x", p0.x());
  require_finite("p0.y", p0.y());
  require_in_range("|n_w|", n_w.norm(), 1 - 1e-9, 1 + 1e-9);
  require_non_negative("alert_distance", alert_distance);
  int appended = 0;
  for (std::size_t k = 0; k < poly.vertices.size(); ++k) {
    const double gap = (poly.vertices[k] - p0).dot(n_w);
    if (!(gap < alert_distance)) continue;
    out.push_back({poly.vertices[k], n_w, gap, static_cast<std::uint32_t>(k)});
    ++appended;
  }
  return appended;
}

}  // namespace cdbcm::contact

#pragma once
// One contact point found by a narrow phase, in world coordinates at the intermediate
// configuration q_m (physics.md §0, §3). The frame is (t, n) with n pointing from the antagonist j
// to the candidate i and t = z x n = (-n_y, n_x); the gap is > 0 when the bodies are apart.

#include <cstdint>

#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::contact {

/// One contact point of a narrow phase: position, normal (from j to i) and gap at the
/// intermediate configuration, with a feature key for the warm start.
struct contact_point {
  geometry::vec2 position;  ///< x_c (m): the point on the candidate (incident) body
  geometry::vec2 normal;    ///< unit normal from the antagonist j to the candidate i
  double gap;               ///< signed gap along the normal (m), < 0 in overlap
  std::uint32_t feature;    ///< key within the pair, stable while the same features touch (warm start)
};

}  // namespace cdbcm::contact

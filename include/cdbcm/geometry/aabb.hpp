#pragma once
// Axis-aligned bounding box.

#include <algorithm>

#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::geometry {

/// Axis-aligned bounding box of a body or a set of points, used by the broad phase.
struct aabb {
  vec2 min{0, 0};  ///< lower-left corner (m)
  vec2 max{0, 0};  ///< upper-right corner (m)

  /// Width and height (m).
  vec2 extent() const { return max - min; }
  /// Centre of the box (m).
  vec2 center() const { return 0.5 * (min + max); }
  /// True if the two boxes overlap or touch.
  bool overlaps(const aabb& o) const {
    return min.x() <= o.max.x() && o.min.x() <= max.x() && min.y() <= o.max.y() && o.min.y() <= max.y();
  }
  /// True if p lies inside or on the box.
  bool contains(const vec2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
  /// The box grown by margin (m) on every side.
  aabb inflated(double margin) const { return {min.array() - margin, max.array() + margin}; }
};

}  // namespace cdbcm::geometry

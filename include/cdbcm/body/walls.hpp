#pragma once
// Kinematic boundaries with prescribed motion: the rotating drum and straight walls (plates).
//
// A wall is always the antagonist of its contacts; it enters the local problem only through
// the velocity of its material point at the contact, v_w(x_c) = V_w + Omega z x (x_c - c_w),
// taken at the end of the step in u+ and at its start in u- (physics: Moreau-Jean with driven
// degrees of freedom). Walls have no mass terms in the Delassus blocks.

#include <cstdint>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::body {

/// The inner circular wall of a drum turning about its centre at a constant rate.
struct drum_wall {
  geometry::vec2 center{0, 0};  ///< m
  double radius = 0.075;        ///< inner radius (m), > 0
  double omega = 0;             ///< angular velocity (rad/s), counter-clockwise > 0
  double angle = 0;             ///< current rotation angle (rad), advanced by omega * h

  /// Material velocity of the wall at point x (m/s): omega x (x - center).
  geometry::vec2 velocity_at(const geometry::vec2& x) const { return geometry::cross(omega, x - center); }

  /// Throws input_error naming the field if the centre or rate is not finite or the radius not > 0.
  void validate() const {
    require_finite("drum.center.x", center.x());
    require_finite("drum.center.y", center.y());
    require_positive("drum.radius", radius);
    require_finite("drum.omega", omega);
  }
};

/// A straight wall: the solid fills {x : (x - point).normal < 0}; normal points into the free
/// space. It translates at a constant velocity (a platen or a moving floor).
struct plane_wall {
  geometry::vec2 point{0, 0};     ///< a point of the wall line (m), advanced by velocity * h
  geometry::vec2 normal{0, 1};    ///< unit normal into the free space
  geometry::vec2 velocity{0, 0};  ///< m/s

  /// Material velocity of the wall (m/s), the same at every point.
  geometry::vec2 velocity_at(const geometry::vec2&) const { return velocity; }

  /// Throws input_error naming the field if a coordinate is not finite or the normal is not a unit vector.
  void validate() const {
    require_finite("plane.point.x", point.x());
    require_finite("plane.point.y", point.y());
    require_finite("plane.normal.x", normal.x());
    require_finite("plane.normal.y", normal.y());
    require_finite("plane.velocity.x", velocity.x());
    require_finite("plane.velocity.y", velocity.y());
    if (std::abs(normal.norm() - 1) > 1e-12)
      throw input_error("plane.normal",
                        "must be a unit vector, has norm " + cdbcm::detail::format_value(normal.norm()));
  }
};

}  // namespace cdbcm::body

#pragma once
// Rigid convex polygons in structure-of-arrays form, the state the Contact Dynamics step works on.
//
// Body b has coordinates q_b = (x_b, y_b, phi_b) about its centre of mass and velocities
// v_b = (v_x, v_y, omega). Shapes are stored once, in the body frame (centroid at the origin),
// in one flat vertex array; the world vertices at the configuration where contacts are detected
// are refreshed in place every step (no allocation once sized).
// Mass properties are per unit thickness: m = rho A (kg/m), I = rho J_G (kg m).
// A kinematic body has a prescribed velocity and zero inverse mass: contacts cannot move it.
//
// The velocity arrays have one extra, permanently still slot at index `size()`: the "ground"
// that walls use as their body, so that the solver's inner loop needs no branch for walls.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"

namespace cdbcm::body {

using body_index = std::uint32_t;

enum class motion : std::uint8_t {
  dynamic,    ///< moves under gravity and contact impulses
  kinematic,  ///< prescribed velocity, infinite mass
};

/// The velocity state and inverse inertia of one body, packed so that a contact update
/// touches one cache line per body.
struct body_velocity {
  double vx = 0;           ///< velocity of the centroid, x (m/s)
  double vy = 0;           ///< velocity of the centroid, y (m/s)
  double omega = 0;        ///< angular velocity, counter-clockwise (rad/s)
  double inv_mass = 0;     ///< 1/mass (1/(kg/m)); 0 for kinematic bodies and the ground slot
  double inv_inertia = 0;  ///< 1/moment of inertia about the centroid (1/(kg m)); 0 likewise
};

/// Whether impulses move the body: false for the ground slot and kinematic bodies (walls, drums),
/// whose inverse mass and inertia are exactly 0 by construction, never the result of arithmetic.
inline bool is_movable(const body_velocity& b) {
  return b.inv_mass != 0 || b.inv_inertia != 0;
}

/// Every body of a simulation in structure-of-arrays form: shapes (local vertices), mass
/// properties, positions and the packed velocity records the solver sweeps over. Index size() is
/// the ground slot that walls use in contact rows (zero velocity and inverse mass).
class body_store {
 public:
  /// Number of bodies (the ground slot is not counted).
  std::size_t size() const { return position_.size(); }
  /// Index of the immobile ground slot used by walls.
  body_index ground() const { return static_cast<body_index>(size()); }

  /// Adds a body whose outline is `shape` in world coordinates: its centroid becomes the position
  /// and its angle is 0. Density in kg/m^3 (> 0); velocity in m/s; omega in rad/s.
  body_index add(const geometry::convex_polygon& shape, double density, motion kind = motion::dynamic,
                 const geometry::vec2& velocity = {0, 0}, double omega = 0) {
    require_positive("body.density", density);
    require_finite("body.velocity.x", velocity.x());
    require_finite("body.velocity.y", velocity.y());
    require_finite("body.omega", omega);
    const auto index = static_cast<body_index>(size());
    const geometry::vec2 center = shape.centroid();
    vertex_offset_.push_back(static_cast<std::uint32_t>(local_vertices_.size()));
    vertex_count_.push_back(static_cast<std::uint32_t>(shape.size()));
    for (const auto& p : shape) local_vertices_.push_back(p - center);
    world_vertices_.resize(local_vertices_.size());
    world_normals_.resize(local_vertices_.size());
    position_.push_back(center);
    angle_.push_back(0);
    area_.push_back(shape.area());
    density_.push_back(density);
    bounding_radius_.push_back(shape.bounding_radius());
    kind_.push_back(kind);
    mass_.push_back(density * shape.area());
    inertia_.push_back(density * shape.polar_moment());
    body_velocity bv;
    bv.vx = velocity.x();
    bv.vy = velocity.y();
    bv.omega = omega;
    if (kind == motion::dynamic) {
      bv.inv_mass = 1.0 / mass_.back();
      bv.inv_inertia = 1.0 / inertia_.back();
    }
    if (velocity_.empty()) velocity_.emplace_back();  // ground slot
    velocity_.insert(velocity_.end() - 1, bv);
    update_world_geometry(index, center, 0.0);
    return index;
  }

  // --- state --------------------------------------------------------------------------------
  /// Centroid of body b (m).
  const geometry::vec2& position(body_index b) const { return position_[b]; }
  /// Rotation of body b from its local frame (rad).
  double angle(body_index b) const { return angle_[b]; }
  /// Velocity of the centroid of body b (m/s).
  geometry::vec2 velocity(body_index b) const { return {velocity_[b].vx, velocity_[b].vy}; }
  /// Angular velocity of body b (rad/s).
  double omega(body_index b) const { return velocity_[b].omega; }
  /// Whether body b is dynamic or kinematic.
  motion kind(body_index b) const { return kind_[b]; }
  /// True if body b moves under forces and impulses.
  bool is_dynamic(body_index b) const { return kind_[b] == motion::dynamic; }

  /// Places body b with its centroid at x (m) and rotation angle (rad); throws input_error on NaN.
  void set_position(body_index b, const geometry::vec2& x, double angle) {
    require_finite("body.position.x", x.x());
    require_finite("body.position.y", x.y());
    require_finite("body.angle", angle);
    position_[b] = x;
    angle_[b] = angle;
  }
  /// Sets the velocity (m/s) and angular velocity (rad/s) of body b; throws input_error on NaN.
  void set_velocity(body_index b, const geometry::vec2& v, double omega) {
    require_finite("body.velocity.x", v.x());
    require_finite("body.velocity.y", v.y());
    require_finite("body.omega", omega);
    velocity_[b].vx = v.x();
    velocity_[b].vy = v.y();
    velocity_[b].omega = omega;
  }

  // --- properties ---------------------------------------------------------------------------
  double mass(body_index b) const { return mass_[b]; }        ///< kg/m
  double inertia(body_index b) const { return inertia_[b]; }  ///< kg m, about the centroid
  double area(body_index b) const { return area_[b]; }        ///< m^2
  /// Areal density of body b (kg/m^3 times the unit thickness: kg/m per m^2).
  double density(body_index b) const { return density_[b]; }
  /// Largest centroid-to-vertex distance of body b (m).
  double bounding_radius(body_index b) const { return bounding_radius_[b]; }
  /// Vertices of body b in its local frame, centroid at the origin (m).
  std::span<const geometry::vec2> local_vertices(body_index b) const {
    return {local_vertices_.data() + vertex_offset_[b], vertex_count_[b]};
  }

  /// World vertices and outward edge normals as last computed by update_world_geometry().
  std::span<const geometry::vec2> world_vertices(body_index b) const {
    return {world_vertices_.data() + vertex_offset_[b], vertex_count_[b]};
  }
  /// Outward unit normals of body b's edges, edge k from vertex k to k+1.
  std::span<const geometry::vec2> world_normals(body_index b) const {
    return {world_normals_.data() + vertex_offset_[b], vertex_count_[b]};
  }

  /// The outline of body b at its current position as a polygon (allocates; for output and tests).
  geometry::convex_polygon world_polygon(body_index b) const {
    const geometry::mat2 rot = geometry::rotation(angle_[b]);
    std::vector<geometry::vec2> v;
    v.reserve(vertex_count_[b]);
    for (const auto& p : local_vertices(b)) v.push_back(rot * p + position_[b]);
    return geometry::convex_polygon(std::move(v));
  }

  /// Recomputes body b's world vertices and edge normals for the configuration (x, phi).
  void update_world_geometry(body_index b, const geometry::vec2& x, double phi) {
    const geometry::mat2 rot = geometry::rotation(phi);
    const std::uint32_t off = vertex_offset_[b], n = vertex_count_[b];
    for (std::uint32_t k = 0; k < n; ++k) world_vertices_[off + k] = rot * local_vertices_[off + k] + x;
    for (std::uint32_t k = 0; k < n; ++k) {
      const geometry::vec2 e = world_vertices_[off + (k + 1) % n] - world_vertices_[off + k];
      world_normals_[off + k] = geometry::edge_unit_normal(e);
    }
  }

  /// The packed velocity records, one per body plus the ground slot at index size().
  std::span<body_velocity> velocities() { return velocity_; }
  /// Read-only view of the velocity records (ground slot included).
  std::span<const body_velocity> velocities() const { return velocity_; }

  /// Centroids of every body, by index (m).
  std::span<const geometry::vec2> positions() const { return position_; }
  /// Rotation angles of every body, by index (rad).
  std::span<const double> angles() const { return angle_; }
  /// Bounding radii of every body, by index (m).
  std::span<const double> bounding_radii() const { return bounding_radius_; }

  /// Every array, for restart checkpoints (io/checkpoint.hpp).
  template <class Archive>
  void serialize(Archive& ar) {
    ar.io(position_);
    ar.io(angle_);
    ar.io(velocity_);
    ar.io(mass_);
    ar.io(inertia_);
    ar.io(area_);
    ar.io(density_);
    ar.io(bounding_radius_);
    ar.io(kind_);
    ar.io(vertex_offset_);
    ar.io(vertex_count_);
    ar.io(local_vertices_);
    ar.io(world_vertices_);
    ar.io(world_normals_);
  }

 private:
  std::vector<geometry::vec2> position_;
  std::vector<double> angle_;
  std::vector<body_velocity> velocity_;
  std::vector<double> mass_, inertia_, area_, density_, bounding_radius_;
  std::vector<motion> kind_;
  std::vector<std::uint32_t> vertex_offset_, vertex_count_;
  std::vector<geometry::vec2> local_vertices_, world_vertices_, world_normals_;
};

}  // namespace cdbcm::body

#pragma once
// Scene builders shared by tests, benchmarks and examples (not part of the installed library):
// a drum filled with unbreakable polygons placed on a lattice without overlap.

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/body/walls.hpp"
#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/simulation.hpp"

namespace cdbcm::scenarios {

struct drum_fill_spec {
  double drum_radius = 0.075;         ///< m
  double drum_rpm = 50;               ///< rotation speed (rev/min)
  int particles = 500;                ///< number of small polygons
  int particle_sides = 5;             ///< pentagons
  double d_min = 2e-3, d_max = 3e-3;  ///< circumscribed diameters (m), uniform by area fraction
  double particle_density = 2030;     ///< kg/m^3
  int balls = 0;                      ///< number of large polygons
  int ball_sides = 16;
  double ball_diameter = 15e-3;  ///< m
  double ball_density = 11000;   ///< kg/m^3
  std::uint64_t seed = 1;
};

/// Size drawn uniform by area fraction on [d_min, d_max]: number density ~ d^-2 in 2D.
inline double draw_size_by_area_fraction(rng& g, double d_min, double d_max) {
  return 1.0 / (1.0 / d_min - g.uniform() * (1.0 / d_min - 1.0 / d_max));
}

/// Adds a drum and the polygons of `spec` to `sim`, balls first, on two square lattices
/// filling the drum from the bottom up. Throws std::invalid_argument if they do not fit.
template <class Simulation>
void fill_drum(Simulation& sim, const drum_fill_spec& spec) {
  const double omega = spec.drum_rpm * 2 * std::numbers::pi / 60;
  sim.add_drum(body::drum_wall{{0, 0}, spec.drum_radius, omega, 0});
  rng g(spec.seed);
  struct slot_lattice {
    double pitch;
    std::vector<geometry::vec2> slots;
  };
  auto lattice = [&](double pitch, double margin) {
    slot_lattice l{pitch, {}};
    for (double y = -spec.drum_radius + margin; y < spec.drum_radius - margin; y += pitch)
      for (double x = -spec.drum_radius + margin; x < spec.drum_radius - margin; x += pitch)
        if (std::hypot(x, y) < spec.drum_radius - margin) l.slots.emplace_back(x, y);
    return l;
  };
  std::vector<geometry::vec2> ball_centres;
  if (spec.balls > 0) {
    const double pitch = spec.ball_diameter * 1.05;
    auto l = lattice(pitch, 0.5 * pitch);
    if (static_cast<int>(l.slots.size()) < spec.balls)
      throw std::invalid_argument("drum_fill: balls do not fit");
    for (int k = 0; k < spec.balls; ++k) {
      ball_centres.push_back(l.slots[k]);
      sim.add_body(
          geometry::regular_polygon(spec.ball_sides, spec.ball_diameter, g.uniform(0, 1), l.slots[k]),
          spec.ball_density);
    }
  }
  const double pitch = spec.d_max * 1.08;
  auto l = lattice(pitch, 0.5 * pitch);
  int placed = 0;
  for (const auto& s : l.slots) {
    if (placed == spec.particles) break;
    bool blocked = false;
    for (const auto& b : ball_centres)
      if ((s - b).norm() < 0.5 * (spec.ball_diameter + pitch) * 1.02) blocked = true;
    if (blocked) continue;
    const double d = draw_size_by_area_fraction(g, spec.d_min, spec.d_max);
    sim.add_body(geometry::regular_polygon(spec.particle_sides, d, g.uniform(0, 2 * std::numbers::pi), s),
                 spec.particle_density);
    ++placed;
  }
  if (placed < spec.particles) throw std::invalid_argument("drum_fill: particles do not fit in the drum");
}

/// Settings for drum-flow runs of unbreakable particles: h = 5e-4 s, alert distance 0.2 mm, skin
/// 0.5 mm, tolerance 1e-4 and at most 200 sweeps per step.
inline simulation_parameters drum_flow_parameters() {
  simulation_parameters p;
  p.time_step = 5e-4;
  p.alert_distance = 2e-4;
  p.verlet_skin = 5e-4;
  p.solver.tolerance = 1e-4;
  p.solver.max_iterations = 200;
  return p;
}

/// Angle (degrees) of the major axis of the area-weighted cloud of the centres of bodies
/// [first, last): for a drum filled to less than half, the bed is a circular segment whose major
/// axis is parallel to its free surface, so this is the free-surface angle.
inline double bed_angle_degrees(const body::body_store& b, std::size_t first, std::size_t last) {
  geometry::vec2 mean(0, 0);
  double total = 0;
  for (std::size_t k = first; k < last; ++k) {
    mean += b.area(k) * b.position(k);
    total += b.area(k);
  }
  mean /= total;
  geometry::mat2 cov = geometry::mat2::Zero();
  for (std::size_t k = first; k < last; ++k) {
    const geometry::vec2 d = b.position(k) - mean;
    cov += b.area(k) * d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<geometry::mat2> eig(cov);
  geometry::vec2 axis = eig.eigenvectors().col(1);
  if (axis.x() < 0) axis = -axis;
  return std::atan2(axis.y(), axis.x()) * 180 / std::numbers::pi;
}

}  // namespace cdbcm::scenarios

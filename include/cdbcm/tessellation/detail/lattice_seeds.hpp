#pragma once
// Seed placement of physics.md section 5.1: the nodes of a triangular lattice of random
// orientation and offset that fall inside the parent, each displaced by a uniform random point
// of a disk. The spacing a = d_cell sqrt(2/sqrt 3) makes the lattice's Voronoi cell a hexagon of
// area d_cell^2, so that a parent of area A receives about A / d_cell^2 seeds.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/vec.hpp"
#include "cdbcm/random.hpp"

namespace cdbcm::tessellation::detail {

/// Triangular-lattice spacing (m) whose hexagonal Voronoi cell has area d_cell^2 (m^2).
inline double lattice_spacing(double d_cell) {
  return d_cell * std::sqrt(2.0 / std::sqrt(3.0));
}

/// Target number of cells of a parent of area `area` (m^2): max(1, round(A / d_cell^2)).
inline std::size_t target_cell_count(double area, double d_cell) {
  const double n = std::round(area / (d_cell * d_cell));
  return n < 1 ? 1 : static_cast<std::size_t>(n);
}

/// Writes into `nodes` the nodes inside `parent` of the triangular lattice of spacing a (m)
/// with a uniform random orientation in [0, pi/3) (the lattice's symmetry period) and a
/// uniform random offset within one lattice cell, both drawn from g.
inline void triangular_lattice_nodes(const geometry::convex_polygon& parent, double a, rng& g,
                                     std::vector<geometry::vec2>& nodes) {
  nodes.clear();
  const double theta = g.uniform(0.0, std::numbers::pi / 3.0);
  const double u = g.uniform(), v = g.uniform();
  const geometry::vec2 e1 = a * geometry::vec2(std::cos(theta), std::sin(theta));
  const geometry::vec2 e2 =
      a * geometry::vec2(std::cos(theta + std::numbers::pi / 3.0), std::sin(theta + std::numbers::pi / 3.0));
  const geometry::vec2 center = parent.centroid();
  const geometry::vec2 origin = center + u * e1 + v * e2;
  // A point at distance r from `origin` has lattice coordinates |i|, |j| <= r / (a sin 60deg);
  // the parent lies within bounding_radius of its centroid, which is within 2a of `origin`.
  const double reach = parent.bounding_radius() + 2.0 * a;
  const int k = static_cast<int>(std::ceil(reach / (a * std::sqrt(3.0) / 2.0))) + 1;
  for (int j = -k; j <= k; ++j)
    for (int i = -k; i <= k; ++i) {
      const geometry::vec2 p = origin + static_cast<double>(i) * e1 + static_cast<double>(j) * e2;
      if ((p - center).squaredNorm() <= reach * reach && parent.contains(p)) nodes.push_back(p);
    }
}

/// Displaces each node (in order) by a uniform random point of the disk of radius `radius` (m),
/// redrawing up to `max_tries` times while the point is outside `parent` or closer than
/// `min_distance` (m) to a seed already placed; a node without an acceptable draw gets no seed.
/// With radius 0 every node is its own seed (lattice nodes are a apart, more than min_distance).
inline void perturb_seeds(const geometry::convex_polygon& parent, const std::vector<geometry::vec2>& nodes,
                          double radius, double min_distance, int max_tries, rng& g,
                          std::vector<geometry::vec2>& seeds) {
  seeds.clear();
  const double min2 = min_distance * min_distance;
  const auto acceptable = [&](const geometry::vec2& p) {
    if (!parent.contains(p)) return false;
    for (const auto& s : seeds)
      if ((s - p).squaredNorm() < min2) return false;
    return true;
  };
  for (const auto& node : nodes) {
    if (!(radius > 0)) {
      if (acceptable(node)) seeds.push_back(node);
      continue;
    }
    for (int t = 0; t < max_tries; ++t) {
      const double rho = radius * std::sqrt(g.uniform());
      const double phi = g.uniform(0.0, 2.0 * std::numbers::pi);
      const geometry::vec2 p = node + rho * geometry::vec2(std::cos(phi), std::sin(phi));
      if (acceptable(p)) {
        seeds.push_back(p);
        break;
      }
    }
  }
}

}  // namespace cdbcm::tessellation::detail

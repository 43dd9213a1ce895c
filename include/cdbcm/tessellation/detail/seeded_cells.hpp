#pragma once
// The pipeline shared by the lattice-seeded generators (voronoi, lattice): seeds of physics.md
// section 5.1, Voronoi cells by clipping, clean-up.

#include <cstdint>
#include <vector>

#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/tessellation/detail/cell_cleanup.hpp"
#include "cdbcm/tessellation/detail/lattice_seeds.hpp"
#include "cdbcm/tessellation/detail/voronoi_cells.hpp"

namespace cdbcm::tessellation::detail {
/// Redraws allowed per seed, and the smallest seed separation in lattice spacings: two seeds
/// closer than 0.05 a would give a sliver cell.
inline constexpr int max_seed_tries = 100;
inline constexpr double min_seed_separation = 0.05;

/// Cells of `parent` for the given seeds, cleaned; a parent with fewer than two seeds is one cell.
inline std::vector<geometry::convex_polygon> cells_from_seeds(const geometry::convex_polygon& parent,
                                                              const std::vector<geometry::vec2>& seeds,
                                                              double d_cell) {
  std::vector<geometry::convex_polygon> cells;
  if (seeds.size() < 2) {
    cells.push_back(parent);
    return cells;
  }
  voronoi_buffers vbuf;
  cell_loops loops;
  voronoi_cells(parent, seeds, vbuf, loops);
  cleanup_buffers cbuf;
  cells.reserve(loops.cell_count());
  clean_cells(parent, loops, d_cell, cbuf, cells);
  return cells;
}

/// Seeds for d_cell (m) and the displacement radius (m) from `seed`, per physics.md 5.1; none if
/// the parent's target cell count is one.
inline std::vector<geometry::vec2> lattice_seeds(const geometry::convex_polygon& parent, double d_cell,
                                                 double displacement, std::uint64_t seed) {
  std::vector<geometry::vec2> seeds;
  if (target_cell_count(parent.area(), d_cell) < 2) return seeds;
  rng g(seed);
  const double a = lattice_spacing(d_cell);
  std::vector<geometry::vec2> nodes;
  triangular_lattice_nodes(parent, a, g, nodes);
  perturb_seeds(parent, nodes, displacement, min_seed_separation * a, max_seed_tries, g, seeds);
  return seeds;
}
}  // namespace cdbcm::tessellation::detail

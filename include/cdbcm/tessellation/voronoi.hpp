#pragma once
// The Voronoi tessellation generator of physics.md section 5.1: seeds on a perturbed triangular
// lattice (heterogeneity alpha), cells by clipping the parent with the seeds' bisectors, then
// the clean-up that welds shared vertices and collapses tiny sides (detail/cell_cleanup.hpp).
//
// alpha sets the disorder: each lattice node is displaced uniformly in a disk of radius
// (1 - alpha) a, a = d_cell sqrt(2/sqrt 3) the lattice spacing. alpha = 1 gives regular hexagons
// away from the boundary, alpha = 0 strong disorder (the BCM papers' exact definition of alpha
// was not retrieved; this is our choice, see physics.md).

#include <cstdint>
#include <string_view>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/tessellation/detail/lattice_seeds.hpp"
#include "cdbcm/tessellation/detail/seeded_cells.hpp"

namespace cdbcm::tessellation {

/// The paper's tessellation: Voronoi cells of seeds on a perturbed hexagonal lattice of spacing
/// set by d_cell, clipped by the parent; alpha sets how far seeds are displaced (alpha = 1 regular,
/// alpha = 0 strongly disordered). Models TessellationGenerator.
struct voronoi {
  /// Requirement (2) of TessellationGenerator.
  static constexpr std::string_view name = "voronoi";

  /// Mean cell size (m): a parent of area A gets about A / d_cell^2 cells. > 0.
  double d_cell = 5e-4;
  /// Cell-shape heterogeneity (dimensionless) in [0, 1]: 1 near-regular hexagons, 0 strong disorder.
  double alpha = 0.5;

  /// Throws input_error naming "tessellation.d_cell" or "tessellation.alpha" if out of range.
  void validate() const {
    require_positive("tessellation.d_cell", d_cell);
    require_in_range("tessellation.alpha", alpha, 0.0, 1.0);
  }

  /// Cells tiling `parent` (see TessellationGenerator); the same seed gives the same cells.
  /// A parent of area below 1.5 d_cell^2 (target count 1), or that receives fewer than two
  /// seeds, is returned as a single cell. Throws input_error if a parameter is out of range.
  std::vector<geometry::convex_polygon> tessellate(const geometry::convex_polygon& parent,
                                                   std::uint64_t seed) const {
    validate();
    const double displacement = (1.0 - alpha) * detail::lattice_spacing(d_cell);
    return detail::cells_from_seeds(parent, detail::lattice_seeds(parent, d_cell, displacement, seed),
                                    d_cell);
  }
};

}  // namespace cdbcm::tessellation

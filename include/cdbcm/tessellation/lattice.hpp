#pragma once
// A regular tessellation generator: the Voronoi cells of an unperturbed triangular lattice, i.e.
// regular hexagons of area d_cell^2 clipped by the parent, with the lattice's orientation and
// offset drawn from the seed. It is the alpha = 1 limit of `voronoi` (same seeds for the same
// seed value), for crystal-like reference particles and for tests that need known cell shapes.

#include <cstdint>
#include <string_view>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/tessellation/detail/seeded_cells.hpp"

namespace cdbcm::tessellation {

/// Regular hexagonal cells of area d_cell^2 clipped by the parent (a perfectly ordered
/// reference against which the Voronoi disorder can be compared). Models TessellationGenerator.
struct lattice {
  /// Requirement (2) of TessellationGenerator.
  static constexpr std::string_view name = "lattice";

  /// Cell size (m): the interior cells are regular hexagons of area d_cell^2. > 0.
  double d_cell = 5e-4;

  /// Throws input_error naming "tessellation.d_cell" if it is not a finite positive number.
  void validate() const { require_positive("tessellation.d_cell", d_cell); }

  /// Cells tiling `parent` (see TessellationGenerator); the same seed gives the same cells. A
  /// parent of area below 1.5 d_cell^2, or holding fewer than two lattice nodes, is one cell.
  std::vector<geometry::convex_polygon> tessellate(const geometry::convex_polygon& parent,
                                                   std::uint64_t seed) const {
    validate();
    return detail::cells_from_seeds(parent, detail::lattice_seeds(parent, d_cell, 0.0, seed), d_cell);
  }
};

}  // namespace cdbcm::tessellation

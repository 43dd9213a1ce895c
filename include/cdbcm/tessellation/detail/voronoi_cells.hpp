#pragma once
// Voronoi cells of seeds inside a convex parent by successive half-plane clipping (physics.md
// section 5.1): C_i = P intersected with {x : (x - (s_i + s_j)/2) . (s_j - s_i) <= 0}, j != i.
// The other seeds are taken nearest first, and the loop stops as soon as the next bisector lies
// farther from s_i than every vertex of the current cell (it can no longer cut it): about the
// Voronoi neighbours and their neighbours are clipped, not all N - 1 seeds.

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "cdbcm/geometry/clip.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::tessellation::detail {

/// Vertex loops of several cells in one flat array: cell c is points[start[c], start[c] + size[c]).
struct cell_loops {
  std::vector<geometry::vec2> points;
  std::vector<std::uint32_t> start, size;
  void clear() {
    points.clear();
    start.clear();
    size.clear();
  }
  std::size_t cell_count() const { return start.size(); }
};

/// Buffers reused from cell to cell (and from parent to parent by a caller that keeps them).
struct voronoi_buffers {
  std::vector<geometry::vec2> cell, next;
  std::vector<std::pair<double, std::uint32_t>> order;
};

/// Appends to `out` the Voronoi cell of every seed, clipped to `parent`, as counter-clockwise
/// loops (a seed whose cell has no area, which the clip tolerances allow only for seeds closer
/// than about 1e-9 parent sizes to another, gets none). All clips share the parent's length
/// scale, so that their tolerances agree from cell to cell.
inline void voronoi_cells(const geometry::convex_polygon& parent, std::span<const geometry::vec2> seeds,
                          voronoi_buffers& buf, cell_loops& out) {
  const double scale = geometry::clip_length_scale(parent.vertices());
  const std::size_t n = seeds.size();
  for (std::size_t i = 0; i < n; ++i) {
    const geometry::vec2 s = seeds[i];
    buf.order.clear();
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) buf.order.emplace_back((seeds[j] - s).squaredNorm(), static_cast<std::uint32_t>(j));
    std::sort(buf.order.begin(), buf.order.end());

    buf.cell.assign(parent.begin(), parent.end());
    const auto farthest2 = [&] {
      double r2 = 0;
      for (const auto& p : buf.cell) r2 = std::max(r2, (p - s).squaredNorm());
      return r2;
    };
    double r2 = farthest2();
    bool empty = false;
    for (const auto& [d2, j] : buf.order) {
      // The bisector is at distance |s_j - s_i| / 2 from s_i: beyond the farthest vertex it
      // cannot cut, and neither can any later (farther) seed's.
      if (d2 > 4.0 * r2) break;
      if (!geometry::clip_half_plane_into(buf.cell, 0.5 * (s + seeds[j]), seeds[j] - s, buf.next, scale)) {
        empty = true;
        break;
      }
      std::swap(buf.cell, buf.next);
      r2 = farthest2();
    }
    if (empty) continue;
    out.start.push_back(static_cast<std::uint32_t>(out.points.size()));
    out.size.push_back(static_cast<std::uint32_t>(buf.cell.size()));
    out.points.insert(out.points.end(), buf.cell.begin(), buf.cell.end());
  }
}

}  // namespace cdbcm::tessellation::detail

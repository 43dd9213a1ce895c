#pragma once
// The interfaces of one parent's cells: the pairs of cells that share a whole side, found by the
// bitwise equality of the side's end points (the generators' vertex table guarantees that
// neighbours use identical coordinates). The BCM bonds are built from this list: one bond per
// shared side, with a point at each end (physics.md section 5.1, "Interfaces").

#include <algorithm>
#include <cstdint>
#include <span>
#include <tuple>
#include <vector>

#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::tessellation {

/// A side shared by cells cell_a < cell_b: from p to q counter-clockwise around cell_a (so from
/// q to p around cell_b), of length |q - p| (m).
struct shared_side {
  std::uint32_t cell_a = 0;  ///< the lower cell index
  std::uint32_t cell_b = 0;  ///< the higher cell index
  geometry::vec2 p{0, 0};    ///< first end point (m)
  geometry::vec2 q{0, 0};    ///< second end point (m)
  double length = 0;         ///< |q - p| (m)
};

/// Every pair of cells sharing a side with the same two end points, ordered by (cell_a, cell_b).
/// A side that appears once is free surface (on the parent's boundary) and is not listed. Cells
/// of one parent only: sides are matched exactly, not within a tolerance.
inline std::vector<shared_side> shared_sides(std::span<const geometry::convex_polygon> cells) {
  // Each side keyed by its lexicographically smaller and larger end point.
  struct side_key {
    double x0, y0, x1, y1;
    std::uint32_t cell, k;
    bool forward;  // the cell runs from the smaller end point to the larger one
  };
  std::vector<side_key> keys;
  std::size_t total = 0;
  for (const auto& c : cells) total += c.size();
  keys.reserve(total);
  for (std::uint32_t c = 0; c < cells.size(); ++c) {
    const auto& cell = cells[c];
    for (std::uint32_t k = 0; k < cell.size(); ++k) {
      const geometry::vec2& a = cell[k];
      const geometry::vec2& b = cell[(k + 1) % cell.size()];
      const bool forward = std::tie(a.x(), a.y()) < std::tie(b.x(), b.y());
      const geometry::vec2& lo = forward ? a : b;
      const geometry::vec2& hi = forward ? b : a;
      keys.push_back({lo.x(), lo.y(), hi.x(), hi.y(), c, k, forward});
    }
  }
  const auto point_order = [](const side_key& s) { return std::tie(s.x0, s.y0, s.x1, s.y1); };
  std::sort(keys.begin(), keys.end(), [&](const side_key& l, const side_key& r) {
    return std::tie(l.x0, l.y0, l.x1, l.y1, l.cell, l.k) < std::tie(r.x0, r.y0, r.x1, r.y1, r.cell, r.k);
  });
  std::vector<shared_side> out;
  for (std::size_t i = 0; i + 1 < keys.size();) {
    std::size_t j = i + 1;
    while (j < keys.size() && point_order(keys[j]) == point_order(keys[i])) ++j;
    // Exactly two cells, running the side in opposite directions, make an interface.
    if (j == i + 2 && keys[i].forward != keys[i + 1].forward && keys[i].cell != keys[i + 1].cell) {
      const side_key& a = keys[i].cell < keys[i + 1].cell ? keys[i] : keys[i + 1];
      const side_key& b = keys[i].cell < keys[i + 1].cell ? keys[i + 1] : keys[i];
      const auto& cell = cells[a.cell];
      const geometry::vec2 p = cell[a.k], q = cell[(a.k + 1) % cell.size()];
      out.push_back({a.cell, b.cell, p, q, (q - p).norm()});
    }
    i = j;
  }
  std::sort(out.begin(), out.end(), [](const shared_side& l, const shared_side& r) {
    return std::tie(l.cell_a, l.cell_b, l.p.x(), l.p.y()) < std::tie(r.cell_a, r.cell_b, r.p.x(), r.p.y());
  });
  return out;
}

}  // namespace cdbcm::tessellation

#pragma once
// Clean-up of the cells of one parent (physics.md section 5.1), turning independently clipped
// loops into a consistent tiling:
//  1. weld: every cell vertex goes into one per-parent vertex table, joining an entry within the
//     weld distance; cells then refer to table entries, so that neighbours share side end points
//     with bitwise identical coordinates. Parent corners are entered first, so that a cell corner
//     at a parent corner is exactly that corner;
//  2. collapse: every side shorter than delta_e = 0.02 d_cell has its two end points merged into
//     one table entry, so the change is made in every cell that uses them. The merged point is the
//     parent corner if one end point is a corner, a point of the parent side if an end point lies
//     on it (the midpoint if both do), else the midpoint; where a midpoint would bend a cell, an
//     end point is tried instead. Parent corners are never moved and boundary points never leave
//     the boundary, so the cells still cover the parent exactly. A collapse is refused if a cell
//     would turn non-convex, flat (a turn convex_polygon rejects), pinched (a vertex used twice)
//     or degenerate (area below 1e-6 d_cell^2 without vanishing); cells reduced to fewer than
//     three points (triangles that lose their short side) vanish, their area going to the
//     neighbours that now share the remaining side. Refusals are rare: in 40000 random parents
//     (pentagons and random hulls, alpha 0 to 1), 3 of 3.7 million sides stayed short, all next
//     to a corner of a random hull, where moving the point to the corner would make a
//     neighbour reflex. Seeds are at least 0.05 a apart, so no cell starts degenerate;
//  3. every remaining loop becomes a validated convex_polygon.
// Vertices are only ever merged, never removed from one cell alone, so a vertex that one cell
// shares with another stays in both: no T-junction is created.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "cdbcm/geometry/clip.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/detail/ring_cleanup.hpp"
#include "cdbcm/geometry/vec.hpp"
#include "cdbcm/tessellation/detail/voronoi_cells.hpp"

namespace cdbcm::tessellation::detail {

/// Tolerances of the clean-up, relative to d_cell.
inline constexpr double weld_relative = 1e-9;             // weld distance / d_cell
inline constexpr double short_side_relative = 0.02;       // delta_e / d_cell
inline constexpr double degenerate_area_relative = 1e-6;  // degenerate cell area / d_cell^2

/// One entry of the per-parent vertex table: a position and where it lies on the parent
/// (a corner index, else a side index, else -1 for both: an interior point).
struct table_vertex {
  geometry::vec2 p;
  int corner = -1;
  int side = -1;
};

struct cleanup_buffers {
  std::vector<table_vertex> table;
  std::vector<std::uint32_t> ids;  // cell c uses ids[start[c], start[c] + size[c])
  std::vector<std::uint32_t> start, size;
  std::vector<std::uint32_t> trial_ids;
  std::vector<geometry::vec2> trial_points;
};

/// Cleans the loops of one parent's cells (see the header comment) and appends the cells to
/// `cells`. d_cell (m) sets delta_e and the degenerate area; the weld distance is
/// max(1e-9 d_cell, 2e-9 L) with L the parent's clip length scale: two cells clipped
/// independently place a common vertex within rounding of each other, or, in nearly degenerate
/// configurations (four nearly cocircular seeds), within the clip's on-line band of 1e-9 L.
inline void clean_cells(const geometry::convex_polygon& parent, const cell_loops& loops, double d_cell,
                        cleanup_buffers& buf, std::vector<geometry::convex_polygon>& cells) {
  using geometry::vec2;
  const double scale = geometry::clip_length_scale(parent.vertices());
  const double weld = std::max(weld_relative * d_cell, 2.0 * geometry::clip_on_line_tolerance * scale);
  const double weld2 = weld * weld;
  const double short2 = (short_side_relative * d_cell) * (short_side_relative * d_cell);
  const double min_area = degenerate_area_relative * d_cell * d_cell;
  const int corners = static_cast<int>(parent.size());

  // 1. Weld into the vertex table (a linear search: a parent has tens of vertices, a 300-cell
  // disk a few thousand, still well below a millisecond).
  auto& table = buf.table;
  table.clear();
  for (int k = 0; k < corners; ++k) table.push_back({parent[static_cast<std::size_t>(k)], k, -1});
  const auto side_of = [&](const vec2& p) {
    for (int k = 0; k < corners; ++k) {
      const vec2& a = parent[static_cast<std::size_t>(k)];
      const vec2 e = parent.edge(static_cast<std::size_t>(k));
      if (std::abs(geometry::cross(e, p - a)) <= weld * e.norm()) return k;
    }
    return -1;
  };
  const auto table_index = [&](const vec2& p) {
    for (std::size_t t = 0; t < table.size(); ++t)
      if ((table[t].p - p).squaredNorm() <= weld2) return static_cast<std::uint32_t>(t);
    table.push_back({p, -1, side_of(p)});
    return static_cast<std::uint32_t>(table.size() - 1);
  };
  buf.ids.clear();
  buf.start.clear();
  buf.size.clear();
  for (std::size_t c = 0; c < loops.cell_count(); ++c) {
    const auto first = static_cast<std::uint32_t>(buf.ids.size());
    for (std::uint32_t k = 0; k < loops.size[c]; ++k) {
      const std::uint32_t id = table_index(loops.points[loops.start[c] + k]);
      if (buf.ids.size() > first && buf.ids.back() == id) continue;
      buf.ids.push_back(id);
    }
    while (buf.ids.size() > first + 1 && buf.ids.back() == buf.ids[first]) buf.ids.pop_back();
    buf.start.push_back(first);
    buf.size.push_back(static_cast<std::uint32_t>(buf.ids.size() - first));
  }

  // Where the merge of table entries u and w goes, or nullopt if it would move the parent.
  const auto merged = [&](std::uint32_t u, std::uint32_t w) -> std::optional<table_vertex> {
    const table_vertex& a = table[u];
    const table_vertex& b = table[w];
    const auto adjacent = [&](int corner, int side) {
      return side == corner || side == (corner + corners - 1) % corners;
    };
    if (a.corner >= 0 && b.corner >= 0) return std::nullopt;  // a parent side: keep it
    if (a.corner >= 0 || b.corner >= 0) {
      const table_vertex& c = a.corner >= 0 ? a : b;
      const table_vertex& o = a.corner >= 0 ? b : a;
      if (o.side >= 0 && !adjacent(c.corner, o.side)) return std::nullopt;
      return c;
    }
    if (a.side >= 0 && b.side >= 0) {
      if (a.side == b.side) return table_vertex{0.5 * (a.p + b.p), -1, a.side};
      // On two sides: their common corner, if they have one.
      const int k =
          (a.side + 1) % corners == b.side ? b.side : ((b.side + 1) % corners == a.side ? a.side : -1);
      if (k < 0) return std::nullopt;
      return table[static_cast<std::size_t>(k)];
    }
    if (a.side >= 0) return a;
    if (b.side >= 0) return b;
    return table_vertex{0.5 * (a.p + b.p), -1, -1};
  };

  // Loop of cell c with w renamed u, consecutive repeats removed, into trial_ids; false if a
  // vertex would then be used twice (the cell pinched into two).
  const auto renamed_loop = [&](std::size_t c, std::uint32_t u, std::uint32_t w) {
    auto& t = buf.trial_ids;
    t.clear();
    for (std::uint32_t k = 0; k < buf.size[c]; ++k) {
      std::uint32_t id = buf.ids[buf.start[c] + k];
      if (id == w) id = u;
      if (!t.empty() && t.back() == id) continue;
      t.push_back(id);
    }
    while (t.size() > 1 && t.back() == t.front()) t.pop_back();
    for (std::size_t x = 0; x < t.size(); ++x)
      for (std::size_t y = x + 1; y < t.size(); ++y)
        if (t[x] == t[y]) return false;
    return true;
  };
  const auto uses = [&](std::size_t c, std::uint32_t id) {
    for (std::uint32_t k = 0; k < buf.size[c]; ++k)
      if (buf.ids[buf.start[c] + k] == id) return true;
    return false;
  };

  // 2. Collapse short sides, one at a time, until a whole pass collapses nothing.
  // True if every cell using u or w stays valid (or vanishes) with both moved to p.
  const auto fits = [&](std::uint32_t u, std::uint32_t w, const vec2& p) {
    for (std::size_t c = 0; c < buf.start.size(); ++c) {
      if (buf.size[c] < 3 || !(uses(c, u) || uses(c, w))) continue;
      if (!renamed_loop(c, u, w)) return false;
      if (buf.trial_ids.size() < 3) continue;  // vanishes
      auto& pts = buf.trial_points;
      pts.clear();
      for (const auto id : buf.trial_ids) pts.push_back(id == u ? p : table[id].p);
      const std::size_t m = pts.size();
      for (std::size_t k = 0; k < m; ++k)
        if (geometry::detail::is_flat_turn(pts[(k + m - 1) % m], pts[k], pts[(k + 1) % m], true))
          return false;
      if (0.5 * geometry::detail::twice_signed_area(pts) < min_area) return false;
    }
    return true;
  };
  const auto try_collapse = [&](std::uint32_t u, std::uint32_t w) {
    auto target = merged(u, w);
    if (!target) return false;
    // A midpoint (two interior points, or two points of one parent side) may as well be either
    // end point: those are tried when the midpoint would bend a neighbouring cell.
    const bool free = table[u].corner < 0 && table[w].corner < 0 && (table[u].side == table[w].side);
    const vec2 candidates[3] = {target->p, table[u].p, table[w].p};
    bool found = false;
    for (int k = 0; k < (free ? 3 : 1) && !found; ++k)
      if (fits(u, w, candidates[k])) {
        target->p = candidates[k];
        found = true;
      }
    if (!found) return false;
    table[u] = *target;
    for (std::size_t c = 0; c < buf.start.size(); ++c) {
      if (buf.size[c] < 3 || !uses(c, w)) continue;
      renamed_loop(c, u, w);
      const auto count = static_cast<std::uint32_t>(buf.trial_ids.size());
      std::copy(buf.trial_ids.begin(), buf.trial_ids.end(), buf.ids.begin() + buf.start[c]);
      buf.size[c] = count < 3 ? 0 : count;
    }
    return true;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t c = 0; c < buf.start.size(); ++c) {
      std::uint32_t k = 0;
      while (k < buf.size[c]) {
        const std::uint32_t u = buf.ids[buf.start[c] + k];
        const std::uint32_t w = buf.ids[buf.start[c] + (k + 1) % buf.size[c]];
        if ((table[u].p - table[w].p).squaredNorm() < short2 && try_collapse(u, w)) {
          changed = true;
          k = 0;  // this cell's loop changed (it may have vanished): rescan it
          continue;
        }
        ++k;
      }
    }
  }

  // 3. The remaining cells, validated.
  for (std::size_t c = 0; c < buf.start.size(); ++c) {
    if (buf.size[c] < 3) continue;
    std::vector<vec2> v;
    v.reserve(buf.size[c]);
    for (std::uint32_t k = 0; k < buf.size[c]; ++k) v.push_back(table[buf.ids[buf.start[c] + k]].p);
    cells.emplace_back(std::move(v));
  }
}

}  // namespace cdbcm::tessellation::detail

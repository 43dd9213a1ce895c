#pragma once
// Property checks shared by the tessellation tests: the cells of one parent tile it exactly,
// neighbours share whole sides with identical end points, and no side is tiny.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <tuple>
#include <vector>

#include "../geometry/random_shapes.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/intersection.hpp"
#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/tessellation/shared_sides.hpp"

namespace cdbcm::tessellation::testing {

using geometry::convex_polygon;
using geometry::vec2;

/// Smallest distance from p to the parent's boundary (m).
inline double distance_to_boundary(const convex_polygon& parent, const vec2& p) {
  double d = INFINITY;
  for (std::size_t k = 0; k < parent.size(); ++k) {
    const vec2 a = parent[k], e = parent.edge(k);
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    d = std::min(d, (a + t * e - p).norm());
  }
  return d;
}

/// True if the segment p-q lies along one side of the parent (both ends within tol of its line
/// and within the side's extent).
inline bool on_parent_boundary(const convex_polygon& parent, const vec2& p, const vec2& q, double tol) {
  for (std::size_t k = 0; k < parent.size(); ++k) {
    const vec2 a = parent[k], e = parent.edge(k);
    const auto near = [&](const vec2& x) {
      const double t = (x - a).dot(e) / e.squaredNorm();
      return std::abs(geometry::cross(e, x - a)) <= tol * e.norm() && t >= -1e-9 && t <= 1 + 1e-9;
    };
    if (near(p) && near(q)) return true;
  }
  return false;
}

inline bool is_parent_corner(const convex_polygon& parent, const vec2& p) {
  for (const auto& c : parent)
    if (c == p) return true;
  return false;
}

/// Counters accumulated over many parents.
struct tiling_stats {
  std::size_t parents = 0, cells = 0, sides = 0, short_sides = 0;
  double target_cells = 0;  // sum of A / d_cell^2
};

/// Asserts every tiling property of `cells` for `parent` (see the header comment).
inline void check_tiling(const convex_polygon& parent, const std::vector<convex_polygon>& cells,
                         double d_cell, tiling_stats& stats) {
  REQUIRE(!cells.empty());
  const double area = parent.area();
  const double size = parent.bounding_box().extent().maxCoeff();

  // Area: the cells share their vertices exactly and boundary vertices lie on the parent's sides
  // to rounding, so the sum differs from the parent's area by rounding only, ~eps |x| * perimeter
  // per cell, i.e. ~1e-14 relative for parents within 10 sizes of the origin.
  double sum = 0;
  for (const auto& c : cells) sum += c.area();
  CHECK(std::abs(sum - area) <= 1e-12 * area);

  // Every cell is a valid convex polygon (convex_polygon validated it on construction), counter-
  // clockwise with positive area, and inside the parent (vertices at most rounding outside).
  for (const auto& c : cells) {
    CHECK(c.area() > 0);
    for (const auto& v : c) CHECK(parent.contains(v, 1e-12 * size));
  }

  // No overlap: pairwise intersection areas vanish to the intersection's rounding.
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto bi = cells[i].bounding_box();
    for (std::size_t j = i + 1; j < cells.size(); ++j) {
      const auto bj = cells[j].bounding_box();
      if ((bi.min.array() > bj.max.array()).any() || (bj.min.array() > bi.max.array()).any()) continue;
      CHECK(geometry::overlap_area(cells[i], cells[j]) <= 1e-12 * area);
    }
  }

  // Sides: each one appears in exactly two cells, run in opposite directions with bitwise the
  // same end points, or in exactly one cell and then along the parent's boundary.
  using key = std::tuple<double, double, double, double>;
  std::map<key, std::vector<std::pair<std::uint32_t, bool>>> uses;
  for (std::uint32_t c = 0; c < cells.size(); ++c)
    for (std::size_t k = 0; k < cells[c].size(); ++k) {
      const vec2 a = cells[c][k], b = cells[c][(k + 1) % cells[c].size()];
      const bool forward = std::tie(a.x(), a.y()) < std::tie(b.x(), b.y());
      const vec2 lo = forward ? a : b, hi = forward ? b : a;
      uses[key{lo.x(), lo.y(), hi.x(), hi.y()}].emplace_back(c, forward);
      ++stats.sides;
      const double len = (b - a).norm();
      // Sides between two parent corners are the parent's own; the clean-up never moves those.
      if (len < 0.02 * d_cell && !(is_parent_corner(parent, a) && is_parent_corner(parent, b)))
        ++stats.short_sides;
    }
  std::size_t interior = 0;
  const double boundary_tol = 1e-9 * size;
  for (const auto& [k, u] : uses) {
    const vec2 p(std::get<0>(k), std::get<1>(k)), q(std::get<2>(k), std::get<3>(k));
    const bool boundary = on_parent_boundary(parent, p, q, boundary_tol);
    if (u.size() == 1) {
      CHECK_MESSAGE(boundary, "a side used by one cell is not on the parent's boundary");
    } else {
      REQUIRE(u.size() == 2);
      CHECK(u[0].first != u[1].first);
      CHECK(u[0].second != u[1].second);
      CHECK_MESSAGE(!boundary, "a side on the parent's boundary is shared");
      ++interior;
    }
  }
  // shared_sides lists exactly those interior sides, with the right lengths and cell order.
  const auto shared = shared_sides(cells);
  CHECK(shared.size() == interior);
  for (const auto& s : shared) {
    CHECK(s.cell_a < s.cell_b);
    CHECK(s.length == (s.q - s.p).norm());
  }

  ++stats.parents;
  stats.cells += cells.size();
  stats.target_cells += area / (d_cell * d_cell);
}

/// A regular pentagon of circumscribed diameter in [2, 3] mm, random orientation and position.
inline convex_polygon random_pentagon(rng& g) {
  const double d = g.uniform(2e-3, 3e-3);
  return geometry::regular_polygon(5, d, g.uniform(0, 2 * std::numbers::pi),
                                   vec2(g.uniform(-1e-2, 1e-2), g.uniform(-1e-2, 1e-2)));
}

/// A random convex polygon (hull of random points) of size 1.5-4 mm within 10 sizes of the origin.
inline convex_polygon random_convex(rng& g) {
  return geometry::testing::random_fat_polygon(g, 1.5e-3, 4e-3, 10);
}

/// Coefficient of variation (std / mean) of the cells' areas.
inline double area_cv(const std::vector<convex_polygon>& cells) {
  double mean = 0;
  for (const auto& c : cells) mean += c.area();
  mean /= static_cast<double>(cells.size());
  double var = 0;
  for (const auto& c : cells) var += (c.area() - mean) * (c.area() - mean);
  var /= static_cast<double>(cells.size());
  return std::sqrt(var) / mean;
}

/// True if the two tessellations have bitwise the same cells.
inline bool same_cells(const std::vector<convex_polygon>& a, const std::vector<convex_polygon>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t c = 0; c < a.size(); ++c) {
    if (a[c].size() != b[c].size()) return false;
    for (std::size_t k = 0; k < a[c].size(); ++k)
      if (a[c][k] != b[c][k]) return false;
  }
  return true;
}

}  // namespace cdbcm::tessellation::testing

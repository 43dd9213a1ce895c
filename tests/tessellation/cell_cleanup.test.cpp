#include "cdbcm/tessellation/detail/cell_cleanup.hpp"

#include <doctest/doctest.h>

#include <initializer_list>
#include <vector>

#include "cdbcm/tessellation/shared_sides.hpp"

using cdbcm::geometry::convex_polygon;
using cdbcm::geometry::vec2;
namespace detail = cdbcm::tessellation::detail;

namespace {
constexpr double d = 5e-4;  // d_cell (m)

detail::cell_loops loops_of(std::initializer_list<std::vector<vec2>> cells) {
  detail::cell_loops loops;
  for (const auto& c : cells) {
    loops.start.push_back(static_cast<std::uint32_t>(loops.points.size()));
    loops.size.push_back(static_cast<std::uint32_t>(c.size()));
    for (const auto& p : c) loops.points.push_back(d * p);
  }
  return loops;
}

std::vector<convex_polygon> clean(const convex_polygon& parent, const detail::cell_loops& loops) {
  detail::cleanup_buffers buf;
  std::vector<convex_polygon> cells;
  detail::clean_cells(parent, loops, d, buf, cells);
  return cells;
}

double total_area(const std::vector<convex_polygon>& cells) {
  double a = 0;
  for (const auto& c : cells) a += c.area();
  return a;
}

const convex_polygon square{d * vec2(0, 0), d* vec2(2, 0), d* vec2(2, 2), d* vec2(0, 2)};
}  // namespace

TEST_SUITE("tessellation/cell_cleanup") {
  TEST_CASE("a short interior side collapses to its midpoint in all four cells using it") {
    // The square cut along its diagonals, with the centre split into two points 0.01 d apart
    // (the shape four nearly cocircular seeds give); one copy of P2 carries a rounding-sized error.
    const vec2 p1(1 - 0.005, 1), p2(1 + 0.005, 1), p2_rounded = p2 + vec2(1e-13, -1e-13);
    const auto cells = clean(square, loops_of({{{0, 0}, {2, 0}, p2, p1},
                                               {{2, 0}, {2, 2}, p2_rounded},
                                               {{2, 2}, {0, 2}, p1, p2},
                                               {{0, 2}, {0, 0}, p1}}));
    REQUIRE(cells.size() == 4);
    const vec2 centre = d * vec2(1, 1);
    for (const auto& c : cells) {
      REQUIRE(c.size() == 3);  // every cell is now a triangle on the centre
      bool has_centre = false;
      for (const auto& v : c) has_centre = has_centre || (v - centre).norm() <= 1e-15 * d;
      CHECK(has_centre);
    }
    // The centre is one table entry: bitwise the same in all cells, so four interfaces match.
    CHECK(cdbcm::tessellation::shared_sides(cells).size() == 4);
    CHECK(total_area(cells) == doctest::Approx(square.area()).epsilon(1e-14));
  }

  TEST_CASE("a short side from the boundary collapses onto the boundary point") {
    const vec2 q(1, 0), p(1, 0.01);
    const auto cells =
        clean(square, loops_of({{{0, 0}, q, p, {0, 2}}, {q, {2, 0}, {2, 2}, p}, {p, {2, 2}, {0, 2}}}));
    REQUIRE(cells.size() == 3);
    for (const auto& c : cells) {
      CHECK(c.size() == 3);
      bool has_q = false;
      for (const auto& v : c) has_q = has_q || v == d * q;
      CHECK(has_q);  // exactly the boundary point: it stays on the parent's side
    }
    // The short side was the interface of the left and right cells, which now touch at q only;
    // both still share a whole side with the top cell.
    CHECK(cdbcm::tessellation::shared_sides(cells).size() == 2);
    CHECK(total_area(cells) == doctest::Approx(square.area()).epsilon(1e-14));
  }

  TEST_CASE("a short side next to a parent corner collapses onto the corner, which does not move") {
    // The bottom side is cut 0.01 d from the corner (2, 0).
    const vec2 q(2 - 0.01, 0);
    const auto cells = clean(square, loops_of({{{0, 0}, q, {0, 2}}, {q, {2, 0}, {2, 2}, {0, 2}}}));
    REQUIRE(cells.size() == 2);
    for (const auto& c : cells)
      for (const auto& v : c) CHECK((v == square[0] || v == square[1] || v == square[2] || v == square[3]));
    CHECK(total_area(cells) == doctest::Approx(square.area()).epsilon(1e-14));
  }
}

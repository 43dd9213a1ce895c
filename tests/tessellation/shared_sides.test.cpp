#include "cdbcm/tessellation/shared_sides.hpp"

#include <doctest/doctest.h>

#include <vector>

using cdbcm::geometry::convex_polygon;
using cdbcm::tessellation::shared_sides;

TEST_SUITE("tessellation/shared_sides") {
  TEST_CASE("two squares side by side share one side, listed once with its end points") {
    const std::vector<convex_polygon> cells{{{0, 0}, {1, 0}, {1, 1}, {0, 1}},
                                            {{1, 0}, {2, 0}, {2, 1}, {1, 1}}};
    const auto s = shared_sides(cells);
    REQUIRE(s.size() == 1);
    CHECK(s[0].cell_a == 0);
    CHECK(s[0].cell_b == 1);
    // Counter-clockwise around cell 0, the shared side runs from (1, 0) to (1, 1).
    CHECK(s[0].p == cdbcm::geometry::vec2(1, 0));
    CHECK(s[0].q == cdbcm::geometry::vec2(1, 1));
    CHECK(s[0].length == 1.0);
  }

  TEST_CASE("four squares around a point: four interfaces, the diagonal pairs touch only at a vertex") {
    const std::vector<convex_polygon> cells{{{0, 0}, {1, 0}, {1, 1}, {0, 1}},
                                            {{1, 0}, {2, 0}, {2, 1}, {1, 1}},
                                            {{1, 1}, {2, 1}, {2, 2}, {1, 2}},
                                            {{0, 1}, {1, 1}, {1, 2}, {0, 2}}};
    const auto s = shared_sides(cells);
    REQUIRE(s.size() == 4);
    CHECK((s[0].cell_a == 0 && s[0].cell_b == 1));
    CHECK((s[1].cell_a == 0 && s[1].cell_b == 3));
    CHECK((s[2].cell_a == 1 && s[2].cell_b == 2));
    CHECK((s[3].cell_a == 2 && s[3].cell_b == 3));
  }

  TEST_CASE("a side matched only in part (a T-junction) is not an interface") {
    // The right square's side (1,0)-(1,2) is longer than the left one's (1,0)-(1,1).
    const std::vector<convex_polygon> cells{{{0, 0}, {1, 0}, {1, 1}, {0, 1}},
                                            {{1, 0}, {2, 0}, {2, 2}, {1, 2}}};
    CHECK(shared_sides(cells).empty());
  }

  TEST_CASE("no cells, no interfaces") {
    CHECK(shared_sides({}).empty());
  }
}

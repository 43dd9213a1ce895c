#include "cdbcm/contact/polygon_view.hpp"

#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "cdbcm/geometry/regular_polygon.hpp"

using cdbcm::geometry::vec2;

TEST_SUITE("contact/polygon_view") {
  TEST_CASE("edge normals of a CCW square point outwards") {
    const std::vector<vec2> v = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
    std::vector<vec2> n(4);
    cdbcm::contact::compute_edge_normals(v, n);
    CHECK(n[0] == vec2(0, -1));
    CHECK(n[1] == vec2(1, 0));
    CHECK(n[2] == vec2(0, 1));
    CHECK(n[3] == vec2(-1, 0));
  }

  TEST_CASE("transformed normals stay the unit outward normals of the transformed edges") {
    const auto p = cdbcm::geometry::regular_polygon(7, 1e-3, 0.2);
    const std::vector<vec2> v(p.vertices().begin(), p.vertices().end());
    std::vector<vec2> n(v.size()), wv(v.size()), wn(v.size()), check(v.size());
    cdbcm::contact::compute_edge_normals(v, n);
    cdbcm::contact::transform_polygon(v, n, {0.03, -0.02}, 2.1, wv, wn);
    cdbcm::contact::compute_edge_normals(wv, check);
    for (std::size_t k = 0; k < v.size(); ++k) {
      // Recomputed from world vertices 0.03 m away from the origin, edges 4e-4 m long: the
      // normal's direction is known to ~1e-17 / 4e-4 ~ 1e-13.
      CHECK((wn[k] - check[k]).norm() < 1e-12);
      CHECK((wv[k] - (cdbcm::geometry::rotation(2.1) * v[k] + vec2(0.03, -0.02))).norm() < 1e-17);
    }
  }

  TEST_CASE("size mismatches and zero-length edges are rejected") {
    const std::vector<vec2> v = {{0, 0}, {1, 0}, {1, 0}};
    std::vector<vec2> n(3), short_n(2);
    CHECK_THROWS_AS(cdbcm::contact::compute_edge_normals(v, n), cdbcm::input_error);
    CHECK_THROWS_AS(cdbcm::contact::compute_edge_normals(v, short_n), cdbcm::input_error);
  }
}

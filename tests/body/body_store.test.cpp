// The body store's world geometry: the vertices and outward unit normals the narrow phases read.
// The normals are checked on random shapes and poses because one compiler (GCC 12.2 with AVX-512VL,
// docs/decisions.md) once turned their loop into code that divided only the x component by the
// edge length: every contact test downstream then saw wrong axes.
#include "cdbcm/body/body_store.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"

using namespace cdbcm;
using geometry::vec2;

TEST_SUITE("body/body_store") {
  TEST_CASE("world normals are outward unit vectors orthogonal to their edges in every pose") {
    rng g(7);
    body::body_store store;
    for (int k = 0; k < 60; ++k) {
      const int sides = 3 + static_cast<int>(g.below(14));
      const double size = g.uniform(1e-4, 2e-2);
      const double angle = g.uniform(0, 2 * std::numbers::pi);
      const vec2 centre{g.uniform(-1, 1), g.uniform(-1, 1)};
      store.add(geometry::regular_polygon(sides, size, angle, centre), 2000);
    }
    int checked = 0;
    for (int pose = 0; pose < 20; ++pose) {
      for (body::body_index b = 0; b < store.size(); ++b) {
        const vec2 x{g.uniform(-5, 5), g.uniform(-5, 5)};
        const double phi = g.uniform(-10, 10);
        store.update_world_geometry(b, x, phi);
        const auto v = store.world_vertices(b);
        const auto n = store.world_normals(b);
        REQUIRE(n.size() == v.size());
        vec2 mean{0, 0};
        for (const auto& p : v) mean += p / static_cast<double>(v.size());
        for (std::size_t e = 0; e < v.size(); ++e) {
          const vec2 edge = v[(e + 1) % v.size()] - v[e];
          // Unit length to a few ulps; orthogonal to the edge to round-off of the edge length.
          CHECK(std::abs(n[e].norm() - 1) <= 4e-16);
          CHECK(std::abs(n[e].dot(edge)) <= 1e-14 * edge.norm());
          // Outward: the polygon's interior (its vertex mean) lies behind every edge.
          CHECK((mean - v[e]).dot(n[e]) < 0);
          ++checked;
        }
      }
    }
    CHECK(checked > 10000);
  }

  TEST_CASE("world vertices are the body-frame vertices rotated about the centroid and moved") {
    body::body_store store;
    const auto square = geometry::regular_polygon(4, 0.02, 0.0, {0.3, -0.1});
    const body::body_index b = store.add(square, 1000);
    const vec2 x{1.0, 2.0};
    const double phi = std::numbers::pi / 6;
    store.update_world_geometry(b, x, phi);
    const auto local = store.local_vertices(b);
    const auto world = store.world_vertices(b);
    for (std::size_t k = 0; k < local.size(); ++k) {
      const vec2 expected = geometry::rotation(phi) * local[k] + x;
      CHECK((world[k] - expected).norm() <= 1e-15);
      CHECK((world[k] - x).norm() == doctest::Approx(local[k].norm()).epsilon(1e-14));
    }
  }
}

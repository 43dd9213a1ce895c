// The drift projection of intact bonds (solver/drift_projection.hpp): positions only, in equal and
// opposite pairs, immovable bodies left where they are.
#include "cdbcm/solver/drift_projection.hpp"

#include <doctest/doctest.h>

#include <vector>

using namespace cdbcm;
using namespace cdbcm::solver;

namespace {
// A point at x_c between bodies i and j (centroids x_i, x_j) with normal n, its lever arms set.
contact_row row_between(body::body_index i, body::body_index j, geometry::vec2 xc, geometry::vec2 xi,
                        geometry::vec2 xj, geometry::vec2 n) {
  contact_row c;
  c.i = i;
  c.j = j;
  c.nx = n.x();
  c.ny = n.y();
  const geometry::vec2 t(-n.y(), n.x());
  c.rti = geometry::cross(xc - xi, t);
  c.rni = geometry::cross(xc - xi, n);
  c.rtj = geometry::cross(xc - xj, t);
  c.rnj = geometry::cross(xc - xj, n);
  return c;
}
}  // namespace

TEST_SUITE("solver/drift_projection") {
  TEST_CASE("two bodies: the asked relative displacement, shared by their masses, the centroid kept") {
    // Body 0 above body 1, joined by two points of an interface of width 1 (normal +y).
    const std::vector<body::body_velocity> mobility{{0, 0, 0, 1.0 / 2, 1.0 / 0.5},
                                                    {0, 0, 0, 1.0 / 3, 1.0 / 0.7}};
    std::vector<contact_row> rows{row_between(0, 1, {-0.5, 0}, {0, 0.5}, {0, -0.5}, {0, 1}),
                                  row_between(0, 1, {0.5, 0}, {0, 0.5}, {0, -0.5}, {0, 1})};
    // Close an opening of 1e-6 m at both points and a shear offset of 2e-7 m.
    const std::vector<drift_target> targets{{0, {2e-7, -1e-6}}, {1, {2e-7, -1e-6}}};
    drift_workspace w;
    project_drift(rows, targets, mobility, 30, w);
    const auto& moves = w.moves;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      contact_row c = rows[k];
      const laws::velocity2 u = relative_velocity(c, moves[c.i], moves[c.j]);
      CHECK(u.t == doctest::Approx(2e-7).epsilon(1e-9));
      CHECK(u.n == doctest::Approx(-1e-6).epsilon(1e-9));
    }
    // Equal and opposite position impulses keep the mass-weighted centroid: 2 dy_0 + 3 dy_1 = 0.
    CHECK(2 * moves[0].vy + 3 * moves[1].vy == doctest::Approx(0).scale(1e-6));
    CHECK(2 * moves[0].vx + 3 * moves[1].vx == doctest::Approx(0).scale(1e-6));
  }

  TEST_CASE("an immovable body stays: the other one takes the whole displacement") {
    const std::vector<body::body_velocity> mobility{{0, 0, 0, 1.0 / 2, 1.0 / 0.5}, {0, 0, 0, 0, 0}};
    std::vector<contact_row> rows{row_between(0, 1, {-0.5, 0}, {0, 0.5}, {0, -0.5}, {0, 1}),
                                  row_between(0, 1, {0.5, 0}, {0, 0.5}, {0, -0.5}, {0, 1})};
    const std::vector<drift_target> targets{{0, {0, -1e-6}}, {1, {0, -1e-6}}};
    drift_workspace w;
    project_drift(rows, targets, mobility, 30, w);
    const auto& moves = w.moves;
    CHECK(moves[1].vx == 0);
    CHECK(moves[1].vy == 0);
    CHECK(moves[1].omega == 0);
    CHECK(moves[0].vy == doctest::Approx(-1e-6).epsilon(1e-9));
    // Both cells immovable (a locked fragment's internal point): nothing moves, nothing blows up.
    const std::vector<body::body_velocity> locked{{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
    project_drift(rows, targets, locked, 30, w);
    CHECK(moves[0].vy == 0);
    CHECK(w.position_impulse[0].n == 0);
  }
}

#pragma once
// Helpers shared by the physics tests: tight solver settings, rectangles, contact sums.

#include <cmath>
#include <vector>

#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/simulation.hpp"

namespace cdbcm::testing {

/// Solver settings for analytic tests: converged far below the tolerances asserted.
inline simulation_parameters analytic_parameters(double h = 1e-3) {
  simulation_parameters p;
  p.time_step = h;
  p.alert_distance = 1e-4;
  p.verlet_skin = 1e-3;
  p.solver.tolerance = 1e-9;
  p.solver.max_iterations = 5000;
  p.solver.check_every = 1;
  return p;
}

/// Rectangle of width w and height h centred at c, rotated by angle (radians).
inline geometry::convex_polygon rectangle(double w, double h, const geometry::vec2& c = {0, 0},
                                          double angle = 0) {
  const geometry::mat2 r = geometry::rotation(angle);
  return geometry::convex_polygon(
      {r * geometry::vec2(-w / 2, -h / 2) + c, r * geometry::vec2(w / 2, -h / 2) + c,
       r * geometry::vec2(w / 2, h / 2) + c, r * geometry::vec2(-w / 2, h / 2) + c});
}

/// Sum over the last step's points between bodies a and b (either order) or, with b = ground,
/// between a and any wall, of the impulse projected on the direction `dir` acting on `a`.
template <class Sim>
double impulse_on(const Sim& sim, body::body_index a, body::body_index b, const geometry::vec2& dir) {
  double sum = 0;
  for (const auto& c : sim.contacts()) {
    const geometry::vec2 n(c.nx, c.ny), t(-c.ny, c.nx);
    const geometry::vec2 p = c.r_n * n + c.r_t * t;  // acts on the candidate i
    if (c.i == a && c.j == b) sum += p.dot(dir);
    if (c.i == b && c.j == a) sum -= p.dot(dir);
  }
  return sum;
}

/// Normal force (N/m, < 0 in tension) of bonded point number `end` among the last step's bond
/// points, in contacts() order (0 and 1 are the two points of the first live bond); NaN if none.
template <class Sim>
double bond_normal_force(const Sim& sim, int end) {
  int seen = 0;
  for (std::size_t k = 0; k < sim.contacts().size(); ++k)
    if (sim.contact_infos()[k].source == contact_source::bond && seen++ == end)
      return sim.contacts()[k].r_n / sim.parameters().time_step;
  return std::nan("");
}

}  // namespace cdbcm::testing

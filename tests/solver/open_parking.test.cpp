// Open points parked out of the sweep (solver/open_parking.hpp): a parked point that the solve
// closes is released and gets its impulse; one that stays open keeps none; the solution is the one
// of the solve that sweeps every point.
#include <doctest/doctest.h>

#include <cmath>

#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/sweep/partitioned.hpp"
#include "physics_support.hpp"

using namespace cdbcm;

namespace {
constexpr double side = 0.01;
constexpr double gap = 1e-5;  // between B and C, within the alert distance

// No gravity. A (heavy) moves up at 1 m/s into B, which touches it; C sits gap above B, at rest,
// and D sits gap to the right of B. At the start of the step B-C and B-D are open, unloaded and
// not closing, so both are parked. The A-B impulse sets B moving up at about 0.8 m/s, which closes
// B-C within the step (0.8 m/s > gap / h = 0.1 m/s): B-C must be released. B-D only slides.
template <class Config = default_config>
simulation<Config> column(bool park) {
  simulation_parameters p;
  p.time_step = 1e-4;
  p.gravity = {0, 0};
  p.alert_distance = 1e-4;
  p.verlet_skin = 1e-3;
  p.solver.tolerance = 1e-10;
  p.solver.max_iterations = 20000;
  p.solver.park_open = park;
  simulation<Config> sim(p);
  sim.add_body(testing::rectangle(side, side, {0, 0.5 * side}), 8000, {0, 1});
  sim.add_body(testing::rectangle(side, side, {0, 1.5 * side}), 2000);
  sim.add_body(testing::rectangle(side, side, {0, 2.5 * side + gap}), 2000);
  sim.add_body(testing::rectangle(side, side, {side + gap, 1.5 * side}), 2000);
  return sim;
}

// The same scene swept in parts (the partitioned order, P = 2): the parts are cut from the points
// swept, the parked ones are checked on one thread.
struct partitioned_config : default_config {
  using sweep_order = solver::sweep::partitioned;
};

template <class Sim>
double impulse_between(const Sim& sim, body::body_index a, body::body_index b) {
  double r = 0;
  for (const auto& c : sim.contacts())
    if ((c.i == a && c.j == b) || (c.i == b && c.j == a)) r += c.r_n;
  return r;
}
// One step of the column parked and swept with Config's sweep order: the parked solve releases the
// gap it closes and ends with the swept solve's impulses and motion.
template <class Config>
void expect_parked_solve_is_the_swept_one() {
  auto parked = column<Config>(true);
  auto swept = column<Config>(false);
  const step_report rp = parked.step();
  const step_report rs = swept.step();
  REQUIRE(rp.solve.converged);
  REQUIRE(rs.solve.converged);
  CHECK(rs.solve.parked_points == 0);
  CHECK(rs.solve.released_points == 0);
  // B-C (two points) released; B-D (two points) and the corner points of D with A and C stay
  // parked to the end.
  CHECK(rp.solve.released_points == 2);
  CHECK(rp.solve.parked_points >= 2);
  CHECK(impulse_between(parked, 1, 2) > 0);
  CHECK(impulse_between(parked, 1, 2) == doctest::Approx(impulse_between(swept, 1, 2)).epsilon(1e-6));
  CHECK(impulse_between(parked, 1, 3) == 0);
  // The same motion: every body's velocity as in the solve that sweeps every point. With a
  // unique solution (a column: the impulses are determined) and tolerance 1e-10, the two
  // Gauss-Seidel histories end within 1e-7 m/s of it.
  for (body::body_index b = 0; b < 4; ++b) {
    CAPTURE(b);
    CHECK(parked.bodies().velocity(b).x() ==
          doctest::Approx(swept.bodies().velocity(b).x()).scale(1).epsilon(1e-7));
    CHECK(parked.bodies().velocity(b).y() ==
          doctest::Approx(swept.bodies().velocity(b).y()).scale(1).epsilon(1e-7));
    CHECK(parked.bodies().omega(b) == doctest::Approx(swept.bodies().omega(b)).scale(1).epsilon(1e-5));
  }
  // C moves up with B, closing the gap within the step: u_n = -gap / h at the end.
  CHECK(parked.bodies().velocity(2).y() > 0.5);
}
}  // namespace

TEST_SUITE("solver/open_parking") {
  TEST_CASE("a parked point the solve closes is released and loaded; one that stays open keeps no impulse") {
    expect_parked_solve_is_the_swept_one<default_config>();
  }

  TEST_CASE(
      "in parts too: the parked point the solve closes is released, and the motion is the swept solve's") {
    REQUIRE(solver::sweep::sweeps_in_parts(column<partitioned_config>(true).sweep_order()));
    expect_parked_solve_is_the_swept_one<partitioned_config>();
  }
}

// Anderson acceleration of Gauss-Seidel (solver/anderson_acceleration.hpp, solver/contact_solver.hpp).
#include <doctest/doctest.h>

#include <cmath>

#include "cdbcm/error.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/sweep/partitioned.hpp"
#include "physics_support.hpp"

using namespace cdbcm;

namespace {
/// Ten 1 cm squares on the ground, the top one `ratio` times denser than the others, solved to a
/// 1e-9 tolerance: the velocity test at 1e-6 lets the heavy block's load wander by 0.3 % (its
/// velocity error is small next to the light squares' W R), at 1e-9 the load is right to 1e-5.
simulation<> heavy_topped_stack(solver::solver_method method, double ratio) {
  auto params = testing::analytic_parameters(1e-3);
  params.solver.tolerance = 1e-9;
  params.solver.max_iterations = 5000;
  params.solver.method = method;
  simulation<> sim(params);
  sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  const double a = 0.01;
  for (int k = 0; k < 10; ++k)
    sim.add_body(testing::rectangle(a, a, {0, (k + 0.5) * a}), k == 9 ? 2030 * ratio : 2030);
  return sim;
}

/// A brick wall: 4 rows of squares, every other row shifted by half a square, 3 per row, a
/// 100 times denser slab on top. Hyperstatic (two points per side, several supports per body).
simulation<> brick_wall(solver::solver_method method) {
  auto params = testing::analytic_parameters(1e-3);
  params.solver.tolerance = 1e-5;
  params.solver.max_iterations = 20000;
  params.solver.method = method;
  simulation<> sim(params);
  sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  const double a = 0.01;
  for (int row = 0; row < 4; ++row)
    for (int k = 0; k < 3; ++k)
      sim.add_body(testing::rectangle(a, a, {(k + 0.5 * (row % 2)) * a, (row + 0.5) * a}), 2030);
  sim.add_body(testing::rectangle(3.5 * a, a, {1.25 * a, 4.5 * a}), 2030 * 100);
  return sim;
}

double total_weight(const simulation<>& sim) {
  double w = 0;
  for (body::body_index b = 0; b < sim.bodies().size(); ++b) w += sim.bodies().mass(b) * 9.81;
  return w;
}
}  // namespace

TEST_SUITE("solver/anderson") {
  TEST_CASE(
      "a stack under a 1000 times heavier block: converged where Gauss-Seidel is not after 5000 sweeps") {
    auto reference = heavy_topped_stack(solver::solver_method::nlgs, 1000);
    CHECK_FALSE(reference.step().solve.converged);  // measured: not converged in 5000 sweeps

    auto sim = heavy_topped_stack(solver::solver_method::anderson, 1000);
    const step_report first = sim.step();
    // Measured: 359 sweeps (depth 5); 144 at the subspace test's 1e-6 tolerance.
    CHECK(first.solve.converged);
    CHECK(first.solve.iterations <= 1000);
    for (int step = 1; step < 30; ++step) {
      const step_report r = sim.step();
      CAPTURE(step);
      CHECK(r.solve.converged);
    }
    // The ground carries the whole weight: measured within 1e-5 at every step after the first.
    const double h = sim.parameters().time_step;
    CHECK(testing::impulse_on(sim, 0, sim.bodies().ground(), {0, 1}) / h ==
          doctest::Approx(total_weight(sim)).epsilon(1e-4));
  }

  TEST_CASE("a frictional brick wall under a heavy slab: every returned impulse inside its cone") {
    // Measured: with GCC -O2 every step converges, 1393 sweeps over 20 steps against 15 735 for
    // Gauss-Seidel; with -march=native -ffp-contract=fast step 10 cycles to the 20 000-sweep cap
    // (about 42 000 sweeps in all). Convergence of the mixing depends on the last bits of the
    // arithmetic here (docs/theory.md, "Anderson acceleration"), so only what holds in every build
    // is asserted: the returned state is a sweep's output, every impulse inside its law's envelope.
    auto sim = brick_wall(solver::solver_method::anderson);
    const double mu = sim.law().mu;
    for (int step = 0; step < 20; ++step) {
      const step_report r = sim.step();
      CAPTURE(step);
      CHECK(r.solve.iterations >= 1);
      for (const auto& p : sim.contacts()) {
        CHECK(p.r_n >= 0);
        CHECK(std::abs(p.r_t) <= mu * p.r_n * (1 + 1e-12) + 1e-300);
      }
    }
  }

  TEST_CASE("anderson needs no linear solver, and a depth out of range is refused, naming the field") {
    auto params = testing::analytic_parameters(1e-3);
    params.solver.method = solver::solver_method::anderson;
    CHECK_NOTHROW(simulation<>{params});
    params.solver.anderson_depth = 0;
    CHECK_THROWS_WITH_AS(simulation<>{params}, doctest::Contains("solver.anderson_depth"), input_error);
  }

  TEST_CASE("anderson mixes whole serial sweeps: a configuration with the partitioned order refuses it") {
    struct partitioned_config : default_config {
      using sweep_order = solver::sweep::partitioned;
    };
    auto params = testing::analytic_parameters(1e-3);
    params.solver.method = solver::solver_method::anderson;
    CHECK_THROWS_WITH_AS(simulation<partitioned_config>{params}, doctest::Contains("solver.method"),
                         input_error);
  }
}

// Subspace minimisation (solver/subspace_solve.hpp, solver/contact_solver.hpp): Gauss-Seidel
// sweeps alternated with a sparse least-squares solve on the branches they found.
#include <doctest/doctest.h>

#include <string>

#include "cdbcm/error.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/sparse_least_squares.hpp"
#include "physics_support.hpp"

using namespace cdbcm;

namespace {
struct subspace_config : default_config {
  using linear_solver = solver::sparse_least_squares;
};

/// Ten 1 cm squares on the ground, the top one 1000 times denser: the mass ratio that makes
/// Gauss-Seidel pass the heavy block's weight down one interface per sweep.
template <class Config>
simulation<Config> heavy_topped_stack(solver::solver_method method) {
  auto params = testing::analytic_parameters(1e-3);
  params.solver.tolerance = 1e-6;
  params.solver.max_iterations = 5000;
  params.solver.method = method;
  simulation<Config> sim(params);
  sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  const double a = 0.01;
  for (int k = 0; k < 10; ++k)
    sim.add_body(testing::rectangle(a, a, {0, (k + 0.5) * a}), k == 9 ? 2.03e6 : 2030);
  return sim;
}
}  // namespace

TEST_SUITE("solver/subspace") {
  TEST_CASE("a stack under a 1000 times heavier block: tens of sweeps instead of more than 5000") {
    auto reference = heavy_topped_stack<subspace_config>(solver::solver_method::nlgs);
    const step_report gs = reference.step();
    // Measured: 5000 sweeps, not converged (the 1e-6 tolerance on velocities).
    CHECK_FALSE(gs.solve.converged);
    CHECK(gs.solve.subspace_solves == 0);

    auto sim = heavy_topped_stack<subspace_config>(solver::solver_method::subspace);
    const step_report first = sim.step();
    // Measured: converged after 12 sweeps and one subspace solve (interval 10).
    CHECK(first.solve.converged);
    CHECK(first.solve.iterations <= 50);
    CHECK(first.solve.subspace_solves >= 1);
    for (int step = 1; step < 30; ++step) {
      const step_report r = sim.step();
      CAPTURE(step);
      CHECK(r.solve.converged);
    }
    // The ground carries the whole weight: measured within 2e-5 of it (the 1e-6 tolerance and
    // the impulse of the last step's residual motion); Gauss-Seidel capped at 5000 sweeps was
    // 0.6 % off after 30 steps.
    double weight = 0;
    for (body::body_index b = 0; b < sim.bodies().size(); ++b) weight += sim.bodies().mass(b) * 9.81;
    const double h = sim.parameters().time_step;
    CHECK(testing::impulse_on(sim, 0, sim.bodies().ground(), {0, 1}) / h ==
          doctest::Approx(weight).epsilon(1e-3));
  }

  TEST_CASE(
      "the subspace method needs a linear solver: the default configuration refuses it, naming the field") {
    auto params = testing::analytic_parameters(1e-3);
    params.solver.method = solver::solver_method::subspace;
    CHECK_THROWS_WITH_AS(simulation<>{params}, doctest::Contains("solver.method"), input_error);
    simulation<> sim(testing::analytic_parameters(1e-3));
    CHECK_THROWS_WITH_AS(sim.set_solver_parameters(params.solver), doctest::Contains("no linear_solver"),
                         input_error);
  }
}

#pragma once
// The step's contact solve by the method the parameters name (solver_parameters::method):
// nonlinear Gauss-Seidel alone (solver/nlgs.hpp); bursts of subspace_interval Gauss-Seidel
// sweeps each followed, while the tolerance is not met, by one subspace step
// (solver/subspace_solve.hpp); Gauss-Seidel sweeps in one order per step mixed by Anderson
// acceleration (solver/anderson_acceleration.hpp); or Gauss-Seidel sweeps with focused passes over
// the points that carry the residual (solver/focused_passes.hpp). Sweeps are counted against max_iterations,
// and convergence is always decided by Gauss-Seidel's own test on a sweep (a subspace or mixing step only
// moves the impulses), so every method stops on the same criterion.

#include <algorithm>
#include <functional>
#include <span>
#include <string>

#include "cdbcm/error.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/local_branch.hpp"
#include "cdbcm/solver/anderson_acceleration.hpp"
#include "cdbcm/solver/focused_passes.hpp"
#include "cdbcm/solver/linear_solver.hpp"
#include "cdbcm/solver/nlgs.hpp"
#include "cdbcm/solver/parameters.hpp"
#include "cdbcm/solver/step_problem.hpp"
#include "cdbcm/solver/subspace_solve.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"
#include "cdbcm/solver/sweep/parallel_concepts.hpp"

namespace cdbcm::solver {

/// Whether solver_method::subspace is available for a law and a configuration's linear solver.
template <class Law, class Linear>
inline constexpr bool subspace_available = laws::HasLinearBranch<Law>&& SparseLinearSolver<Linear>;

/// Throws input_error naming solver.method when the method is not available for Law, Linear and
/// the sweep order `order` (Anderson mixing needs a serial order: a run-time choice such as
/// sweep::selectable is checked by what it is now).
template <class Law, class Linear, class Sweep>
void require_method_available(const solver_parameters& params, const Sweep& order) {
  if (params.method == solver_method::subspace && !subspace_available<Law, Linear>)
    throw input_error("solver.method",
                      std::string("subspace needs a contact law with branch() (laws/local_branch.hpp) and a "
                                  "configuration with a linear_solver (solver/linear_solver.hpp); law ") +
                          std::string(Law::name) + " in this configuration has " +
                          (laws::HasLinearBranch<Law> ? "no linear_solver" : "no branch()"));
  if (params.method == solver_method::anderson && sweep::sweeps_in_parts(order))
    throw input_error("solver.method",
                      "anderson mixes whole sweeps of one serial order; this sweep order is a parallel one "
                      "(solver/sweep/partitioned.hpp): use nlgs with it");
  if (params.method == solver_method::focused && sweep::sweeps_in_parts(order))
    throw input_error(
        "solver.method",
        "focused passes follow the sweeps of one serial order; this sweep order is a parallel one "
        "(solver/sweep/partitioned.hpp): use nlgs with it");
}

/// The solver's state between steps: Gauss-Seidel's work arrays, the subspace step's and the
/// linear solver with its storage.
template <class Linear = no_linear_solver>
struct contact_solver {
  nlgs_workspace nlgs;  ///< Gauss-Seidel's work arrays (checkpointed: the order, the settled velocities)
  subspace_workspace subspace;  ///< the subspace step's work arrays
  anderson_workspace anderson;  ///< Anderson mixing's work arrays
  focus_workspace focus;        ///< the focused passes' work arrays
  Linear linear;                ///< the sparse solver and its storage
  /// When set, called with the assembled problem of every solve before it starts
  /// (solver/step_problem.hpp): a step written out for another solver, or studied offline. Costs
  /// nothing when empty; laws that are not Coulomb problems (CoulombExportable) are not passed.
  std::function<void(const step_problem&)> on_problem;

  /// Solves the points listed in `active` by params.method; the arguments are nlgs_solve's.
  template <laws::ContactLaw Law, sweep::SweepOrder Sweep>
  solve_report solve(std::span<contact_row> rows, std::span<const typename Law::point_state> states,
                     std::span<laws::contact_status> status, std::span<const std::uint32_t> active,
                     std::span<body::body_velocity> bodies, const Law& law, Sweep& order, double theta_h,
                     double time_step, const solver_parameters& params, double impulse_floor,
                     double velocity_floor) {
    if constexpr (CoulombExportable<Law>) {
      if (on_problem)
        on_problem(assemble_step_problem<Law>(rows, states, active, bodies, law, theta_h, time_step));
    }
    if constexpr (subspace_available<Law, Linear>) {
      if (params.method == solver_method::subspace)
        return solve_by_subspace(rows, states, status, active, bodies, law, order, theta_h, time_step, params,
                                 impulse_floor, velocity_floor);
    }
    require_method_available<Law, Linear>(params, order);
    if (params.method == solver_method::anderson)
      return anderson_solve<Law, Sweep>(rows, states, status, active, bodies, law, order, theta_h, time_step,
                                        params, impulse_floor, velocity_floor, nlgs, anderson);
    if (params.method == solver_method::focused)
      return focused_solve<Law, Sweep>(rows, states, status, active, bodies, law, order, theta_h, time_step,
                                       params, impulse_floor, velocity_floor, nlgs, focus);
    return nlgs_solve<Law, Sweep>(rows, states, status, active, bodies, law, order, theta_h, time_step,
                                  params, impulse_floor, velocity_floor, nlgs);
  }

 private:
  template <class Law, class Sweep>
  solve_report solve_by_subspace(std::span<contact_row> rows,
                                 std::span<const typename Law::point_state> states,
                                 std::span<laws::contact_status> status,
                                 std::span<const std::uint32_t> active, std::span<body::body_velocity> bodies,
                                 const Law& law, Sweep& order, double theta_h, double time_step,
                                 const solver_parameters& params, double impulse_floor,
                                 double velocity_floor) {
    solve_report total;
    total.active_points = static_cast<std::uint32_t>(active.size());
    if (active.empty()) return total;
    solver_parameters burst = params;
    int done = 0;
    for (;;) {
      burst.max_iterations = std::min(params.subspace_interval, params.max_iterations - done);
      burst.min_iterations = std::min(params.min_iterations, burst.max_iterations);
      const solve_report r = nlgs_solve<Law, Sweep>(rows, states, status, active, bodies, law, order, theta_h,
                                                    time_step, burst, impulse_floor, velocity_floor, nlgs);
      done += r.iterations;
      total.iterations = done;
      total.converged = r.converged;
      total.mean_change = r.mean_change;
      total.max_change = r.max_change;
      if (r.converged || done >= params.max_iterations) break;
      subspace_step(rows, states, std::span<const laws::contact_status>(status), active, bodies, law, theta_h,
                    time_step, linear, subspace);
      ++total.subspace_solves;
    }
    return total;
  }
};

}  // namespace cdbcm::solver

// Whole steps of the paper's drum with unbreakable particles: 750 pentagons (2-3 mm) and 25
// 16-gon balls of 15 mm at 50 rpm, mu = 0.4, no restitution. The scene is settled once, then
// each benchmark iteration is one time step.
#include <benchmark/benchmark.h>

#include "cdbcm/simulation.hpp"
#include "cdbcm_scenarios/drum_fill.hpp"

namespace {

cdbcm::simulation<>& settled_drum() {
  static cdbcm::simulation<>* sim = [] {
    cdbcm::simulation_parameters p;
    p.time_step = 1e-4;
    p.alert_distance = 5e-5;
    p.verlet_skin = 2.5e-4;
    p.solver.tolerance = 1e-4;
    p.solver.max_iterations = 1000;
    auto* s = new cdbcm::simulation<>(p, cdbcm::laws::signorini_coulomb{0.4});
    cdbcm::scenarios::drum_fill_spec spec;
    spec.particles = 750;
    spec.balls = 25;
    cdbcm::scenarios::fill_drum(*s, spec);
    for (int k = 0; k < 1000; ++k) s->step();  // 0.1 s: the charge has fallen onto the wall
    return s;
  }();
  return *sim;
}

void BM_drum_step_750_pentagons_25_balls(benchmark::State& state) {
  auto& sim = settled_drum();
  double contacts = 0, active = 0, iterations = 0, visits = 0, solve = 0, detect = 0, prepare = 0, steps = 0;
  for (auto _ : state) {
    const auto r = sim.step();
    contacts += r.contacts;
    active += r.solve.active_points;
    iterations += r.solve.iterations;
    visits += double(r.solve.active_points) * r.solve.iterations;
    solve += r.solve_seconds;
    detect += r.detection_seconds;
    prepare += r.prepare_seconds;
    steps += 1;
  }
  state.counters["contacts"] = contacts / steps;
  state.counters["active_points"] = active / steps;
  state.counters["iterations"] = iterations / steps;
  state.counters["ms_detect"] = 1e3 * detect / steps;
  state.counters["ms_prepare"] = 1e3 * prepare / steps;
  state.counters["ms_solve"] = 1e3 * solve / steps;
  // Solver time per point visit: the cost of one local solve plus its two body updates.
  state.counters["ns_per_contact_iteration"] = 1e9 * solve / std::max(1.0, visits);
  state.SetLabel("h = 1e-4 s, tol 1e-4");
}
BENCHMARK(BM_drum_step_750_pentagons_25_balls)->Unit(benchmark::kMillisecond);

// One nonlinear Gauss-Seidel sweep over the drum's active points, from a snapshot of a step's
// contacts: isolates the sweep kernel (local solve + two body updates per point).
void BM_nlgs_sweep_drum_contacts(benchmark::State& state) {
  auto& sim = settled_drum();
  sim.step();
  std::vector<cdbcm::solver::contact_row> rows(sim.contacts().begin(), sim.contacts().end());
  std::vector<cdbcm::laws::contact_status> status(sim.contact_statuses().begin(),
                                                  sim.contact_statuses().end());
  std::vector<std::uint32_t> active;
  for (std::uint32_t a = 0; a < rows.size(); ++a)
    if (status[a] != cdbcm::laws::contact_status::inactive) active.push_back(a);
  std::vector<cdbcm::laws::signorini_coulomb::point_state> states(rows.size());
  std::vector<cdbcm::body::body_velocity> bodies(sim.bodies().velocities().begin(),
                                                 sim.bodies().velocities().end());
  cdbcm::solver::solver_parameters params;
  params.tolerance = 1e-300;  // never converges: exactly max_iterations sweeps
  params.max_iterations = 1;
  params.min_iterations = 1;
  cdbcm::solver::nlgs_workspace work;
  cdbcm::solver::sweep::shuffled order;
  order.begin_step(1);
  for (auto _ : state) {
    auto r = cdbcm::solver::nlgs_solve(
        std::span(rows), std::span<const cdbcm::laws::signorini_coulomb::point_state>(states),
        std::span(status), std::span<const std::uint32_t>(active), std::span(bodies), sim.law(), order,
        0.5e-4, 1e-4, params, 1e-12, 1e-9, work);
    benchmark::DoNotOptimize(r);
  }
  state.counters["active_points"] = static_cast<double>(active.size());
  state.counters["ns_per_contact_iteration"] =
      benchmark::Counter(static_cast<double>(active.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_nlgs_sweep_drum_contacts)->Unit(benchmark::kMicrosecond);

}  // namespace

// Linear scaling of a BCM step with the number of cells (issue "Performance"): the packing of
// bcm/packing.bench.cpp at three sizes, about 1e3, 1e4 and 1e5 cells, with a fixed number of
// sweeps per step so that the cost per contact measures the work per contact and not how hard
// each size is to converge.
//
// Scene per size N (70, 700 and 7000 pentagons of 2-3 mm, no balls), built once per process:
//   1. scenarios::fill_drum with drum radius 0.075 m * sqrt(N / 750) (the same filling fraction
//      as the 750-pentagon packing), drum at rest, settled rigidly for 0.15 s (h = 5e-4 s, at
//      most 20 sweeps per step);
//   2. every pentagon cut into Voronoi cells (d_cell = 0.5 mm, alpha = 0.5) with
//      particle_set::add_particle into a simulation<> with laws::bonded_cell<> (the packing's
//      law, h = 1e-5 s), 2 warm-up steps of 20 sweeps.
// Measured steps: exactly 50 sweeps (min_iterations = max_iterations = check_every = 50).
// swept_points counts the points in the sweep (with rigid fragments, the reduced problem's),
// locked_fragments the fragments solved as one body.
// BM_bcm_scaling/<N>/<order>: order 0 = sweep::shuffled (serial default), 1 = sweep::partitioned
// with P = 2 on 2 OpenMP threads, 2 = sweep::forward (serial, storage order), 3 = partitioned
// with P = 2 unshuffled on 2 threads, 4 = sweep::block_shuffled (blocks of 16 points in storage
// order, shuffled every sweep), 5 = sweep::shuffled_per_step (one permutation per step), 6 =
// sweep::shuffled with rigid fragments (fragments.mode = rigid: every intact particle one rigid
// body, its bonds checked after the solve; the scene at rest keeps them all locked). Counters are means
// per measured step: cells, contacts, ms_per_step, ns_per_contact_step (wall time of step() / contacts),
// cpu_ns_per_contact_step (the same with the process CPU time, the sum over threads: the robust
// figure for one thread on a loaded machine), ns_per_contact_iteration (solve wall time /
// (active points * sweeps)), detection_ms, prepare_ms,
// solve_ms, setup_s (the scene's construction).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "cdbcm/bcm/particle_set.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/detail/openmp.hpp"
#include "cdbcm/solver/sweep/block_shuffled.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/solver/sweep/partitioned.hpp"
#include "cdbcm/solver/sweep/shuffled_per_step.hpp"
#include "cdbcm/tessellation/voronoi.hpp"
#include "cdbcm_scenarios/drum_fill.hpp"

namespace {

struct shuffled_config : cdbcm::default_config {
  using contact_law = cdbcm::laws::bonded_cell<>;
};
struct partitioned_config : shuffled_config {
  using sweep_order = cdbcm::solver::sweep::partitioned;
};
struct forward_config : shuffled_config {
  using sweep_order = cdbcm::solver::sweep::forward;
};
struct unshuffled_config : partitioned_config {};  // its own scene cache
struct block_config : shuffled_config {
  using sweep_order = cdbcm::solver::sweep::block_shuffled;
};
struct per_step_config : shuffled_config {
  using sweep_order = cdbcm::solver::sweep::shuffled_per_step;
};
struct rigid_config : shuffled_config {};  // its own scene cache, built with rigid fragments

constexpr int sweeps = 50;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the whole process (s): on a loaded machine the wall time of a one-thread step
// includes the time other processes held the core, its CPU time does not.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

cdbcm::simulation_parameters bcm_parameters(int cap) {
  cdbcm::simulation_parameters p;
  p.time_step = 1e-5;
  p.alert_distance = 5e-5;
  p.verlet_skin = 1.25e-4;
  p.solver.tolerance = 1e-12;  // never met: the sweep count is fixed by the cap
  p.solver.min_iterations = cap;
  p.solver.max_iterations = cap;
  p.solver.check_every = cap;
  return p;
}

cdbcm::laws::bonded_cell<> bcm_law() {
  return cdbcm::laws::bonded_cell<>{
      .c_n = 1e6, .beta = 1.0, .epsilon = 1e-6, .mu = 0.4, .friction = cdbcm::laws::signorini_coulomb{0.4}};
}

// The settled rigid bed of n pentagons (world polygons, densities).
struct rigid_bed {
  double drum_radius = 0;
  std::vector<cdbcm::geometry::convex_polygon> outlines;
  std::vector<double> densities;
  double seconds = 0;
};

rigid_bed settle(int n) {
  const auto t0 = std::chrono::steady_clock::now();
  cdbcm::scenarios::drum_fill_spec spec;
  spec.particles = n;
  spec.balls = 0;
  spec.drum_radius = 0.075 * std::sqrt(n / 750.0);
  auto params = cdbcm::scenarios::drum_flow_parameters();
  params.solver.max_iterations = 20;
  cdbcm::simulation<> sim(params, cdbcm::laws::signorini_coulomb{0.4});
  cdbcm::scenarios::fill_drum(sim, spec);
  sim.drums()[0].omega = 0;
  for (int k = 0; k < 300; ++k) sim.step();
  rigid_bed bed;
  bed.drum_radius = spec.drum_radius;
  for (cdbcm::body::body_index b = 0; b < sim.bodies().size(); ++b) {
    bed.outlines.push_back(sim.bodies().world_polygon(b));
    bed.densities.push_back(sim.bodies().density(b));
  }
  bed.seconds = seconds_since(t0);
  return bed;
}

// The parameters of a scene: rigid_config's with rigid fragments, every other config's with the
// cell-level solve these orders are measured on.
template <class Config>
cdbcm::simulation_parameters with_fragments(cdbcm::simulation_parameters p) {
  p.fragments.mode = std::is_same_v<Config, rigid_config> ? cdbcm::solver::fragment_mode::rigid
                                                          : cdbcm::solver::fragment_mode::cells;
  return p;
}

template <class Config>
struct scene {
  cdbcm::simulation<Config> sim;
  cdbcm::bcm::particle_set particles;
  double setup_seconds = 0;
  explicit scene(typename Config::sweep_order order)
      : sim(with_fragments<Config>(bcm_parameters(20)), bcm_law(), {}, order) {}
};

template <class Config>
std::unique_ptr<scene<Config>> build(int n, typename Config::sweep_order order) {
  static std::map<int, rigid_bed> beds;  // one settled bed per size for both orders
  if (!beds.count(n)) beds[n] = settle(n);
  const rigid_bed& bed = beds[n];
  const auto t0 = std::chrono::steady_clock::now();
  auto s = std::make_unique<scene<Config>>(order);
  s->sim.add_drum(cdbcm::body::drum_wall{{0, 0}, bed.drum_radius, 0, 0});
  const cdbcm::tessellation::voronoi cells{.d_cell = 5e-4, .alpha = 0.5};
  for (std::size_t k = 0; k < bed.outlines.size(); ++k)
    s->particles.add_particle(s->sim, bed.outlines[k], bed.densities[k], cells, 1000 + k);
  for (int k = 0; k < 2; ++k) s->sim.step();
  s->sim.set_solver_parameters(bcm_parameters(sweeps).solver);
  s->setup_seconds = bed.seconds + seconds_since(t0);
  return s;
}

// One scene per size and order, built on first use (1e5 cells take tens of seconds).
template <class Config>
scene<Config>& cached(int n, typename Config::sweep_order order) {
  static std::map<int, std::unique_ptr<scene<Config>>> scenes;
  auto& s = scenes[n];
  if (!s) s = build<Config>(n, order);
  return *s;
}

template <class Config>
void measure(benchmark::State& state, scene<Config>& s) {
  double wall = 0, cpu = 0, contacts = 0, visits = 0, solve = 0, detect = 0, prepare = 0, steps = 0;
  double swept = 0,
         locked = 0;  // points in the sweep (the reduced problem's with rigid fragments), locked fragments
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = process_cpu_seconds();
    const auto r = s.sim.step();
    wall += seconds_since(t0);
    cpu += process_cpu_seconds() - c0;
    contacts += r.contacts;
    // With rigid fragments the sweep visits the reduced problem's points only.
    const double in_sweep =
        r.fragments.reduced_points > 0 ? r.fragments.reduced_points : r.solve.active_points;
    visits += in_sweep * r.solve.iterations;
    swept += in_sweep;
    locked += r.fragments.locked;
    solve += r.solve_seconds;
    detect += r.detection_seconds;
    prepare += r.prepare_seconds;
    steps += 1;
    if (r.broken_points > 0) s.particles.update(s.sim);
  }
  state.counters["cells"] = static_cast<double>(s.sim.bodies().size());
  state.counters["contacts"] = contacts / steps;
  state.counters["swept_points"] = swept / steps;
  state.counters["locked_fragments"] = locked / steps;
  state.counters["ms_per_step"] = 1e3 * wall / steps;
  state.counters["ns_per_contact_step"] = 1e9 * wall / contacts;
  state.counters["cpu_ns_per_contact_step"] = 1e9 * cpu / contacts;  // all threads' CPU time
  state.counters["ns_per_contact_iteration"] = 1e9 * solve / visits;
  state.counters["detection_ms"] = 1e3 * detect / steps;
  state.counters["prepare_ms"] = 1e3 * prepare / steps;
  state.counters["solve_ms"] = 1e3 * solve / steps;
  state.counters["setup_s"] = s.setup_seconds;
  double load[1] = {0};
  state.counters["load_1min"] = getloadavg(load, 1) == 1 ? load[0] : -1;
}

void BM_bcm_scaling(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto order = state.range(1);
  if (order == 0) {
    measure(state, cached<shuffled_config>(n, {}));
    state.SetLabel("shuffled, 1 thread, 50 sweeps");
  } else if (order == 2) {
    measure(state, cached<forward_config>(n, {}));
    state.SetLabel("forward, 1 thread, 50 sweeps");
  } else if (order == 4) {
    measure(state, cached<block_config>(n, {}));
    state.SetLabel("block_shuffled 16, 1 thread, 50 sweeps");
  } else if (order == 5) {
    measure(state, cached<per_step_config>(n, {}));
    state.SetLabel("shuffled_per_step, 1 thread, 50 sweeps");
  } else if (order == 6) {
    measure(state, cached<rigid_config>(n, {}));
    state.SetLabel("shuffled, rigid fragments, 1 thread, 50 sweeps");
  } else {
    const int before = cdbcm::solver::detail::max_threads();
#if defined(_OPENMP)
    omp_set_num_threads(2);
#endif
    // Separate caches for the two flavours: one scene per (size, config) otherwise.
    if (order == 1)
      measure(state, cached<partitioned_config>(n, cdbcm::solver::sweep::partitioned{2}));
    else
      measure(state, cached<unshuffled_config>(n, cdbcm::solver::sweep::partitioned{2, false}));
#if defined(_OPENMP)
    omp_set_num_threads(before);
#endif
    (void)before;
    state.SetLabel(order == 1 ? "partitioned P = 2, 2 threads, 50 sweeps"
                              : "partitioned P = 2 unshuffled, 2 threads, 50 sweeps");
  }
}
BENCHMARK(BM_bcm_scaling)
    ->ArgsProduct({{70, 700, 7000}, {0, 1, 2, 3, 4, 5, 6}})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// BM_sweep_prefetch/<N>/<order>/<prefetch>: the scaling scenes of BM_bcm_scaling (orders 0
// shuffled, 2 forward, 4 block_shuffled, 6 shuffled with rigid fragments; the same cached scenes) with the
// sweep loop's prefetching off (0: solver_parameters::prefetch_above_bytes at its maximum), automatic (1: the
// default, on above 2 MiB of rows) or always on (2), so that the three are measured side by side in one
// process on the same scene, interleaved (`--benchmark_enable_random_interleaving=true
// --benchmark_repetitions=R`). The prefetch changes no result: the scenes at rest run the same
// steps in every variant.
template <class Config>
void measure_prefetch(benchmark::State& state, scene<Config>& s, std::int64_t prefetch) {
  auto solver = s.sim.parameters().solver;
  solver.prefetch_above_bytes =
      prefetch == 0 ? std::numeric_limits<std::size_t>::max() : (prefetch == 1 ? std::size_t{1} << 21 : 0);
  s.sim.set_solver_parameters(solver);
  measure(state, s);
  state.counters["prefetch"] = static_cast<double>(prefetch);
}

void BM_sweep_prefetch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto order = state.range(1);
  const auto prefetch = state.range(2);
  if (order == 0)
    measure_prefetch(state, cached<shuffled_config>(n, {}), prefetch);
  else if (order == 2)
    measure_prefetch(state, cached<forward_config>(n, {}), prefetch);
  else if (order == 4)
    measure_prefetch(state, cached<block_config>(n, {}), prefetch);
  else
    measure_prefetch(state, cached<rigid_config>(n, {}), prefetch);
  static const char* const names[] = {"off", "automatic", "always"};
  state.SetLabel(std::string(order == 0   ? "shuffled"
                             : order == 2 ? "forward"
                             : order == 4 ? "block_shuffled (16)"
                                          : "shuffled, rigid fragments") +
                 ", prefetch " + names[prefetch] + ", 1 thread, 50 sweeps");
}
BENCHMARK(BM_sweep_prefetch)
    ->ArgsProduct({{70, 700, 7000}, {0, 2, 4, 6}, {0, 1, 2}})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

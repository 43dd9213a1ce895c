// Whole steps of the Bonded Cell Method packing of issue "BCM benchmarks": the paper's drum
// (radius 0.075 m) with 750 breakable pentagons (2-3 mm, uniform by area fraction) cut into
// Voronoi cells (d_cell = 0.5 mm, alpha = 0.5, about 1.1e4 cells) and 25 rigid 16-gon balls of
// 15 mm. Law: laws::bonded_cell<> with C_n = 1 MPa, beta = 1, epsilon = 1e-6 m, mu = 0.4 (intact
// envelope and broken/frictional points, walls included), no restitution.
//
// Numerics of the BCM steps (physics.md section 6, recommended numerics): h = 1e-5 s,
// theta = 0.5, alert distance 5e-5 m, Verlet skin 1.25e-4 m, NLGS tolerance 1e-4 on the
// velocity-change norm, at most 1000 sweeps per step, shuffled sweeps.
//
// Scene (built once per process, static, shared by the cases):
//   1. scenarios::fill_drum with the drum benchmark's spec (750 pentagons, 25 balls) in a rigid
//      simulation<default_config> with scenarios::drum_flow_parameters() (h = 5e-4 s) but at most
//      50 sweeps per step, drum at rest, settled for 0.3 s;
//   2. at rest: a simulation<bcm_config> gets the drum (omega 0), every ball as a rigid body
//      (world polygon, density, velocity, omega) and every pentagon through
//      particle_set::add_particle (world polygon, density, velocity, omega: the cells inherit its
//      rigid motion); 3 warm-up BCM steps;
//   3. under shear: the settled rigid scene is driven at 50 rpm (omega 5.236 rad/s) for 0.2 s
//      (at most 50 sweeps) so that the bed flows, then copied the same way with the drum at
//      50 rpm; 5 warm-up BCM steps.
// The rigid phases and the warm-up BCM steps (at most 100 sweeps) are cheap so that the smoke run
// of the CI (--benchmark_min_time=0.001: one measured step per case) stays short; the measured
// steps use the 1000-sweep cap.
//
// Counters are means per measured step (of the last run of a case); stage times are wall clock.
// nlgs_iterations = sweeps per step, ns_per_contact_iteration = solve time / (active points *
// sweeps), final_e_mean/final_e_max = residuals of the last checked sweep (converged needs
// e_mean < 1e-4 and e_max < 16.666e-4). BM_bcm_packing_tessellation regenerates the 750 parents' cells
// (voronoi::tessellate only) and reports cells per second; the build_* counters time the whole
// construction of the at-rest packing (tessellation, bodies, bonds, exclusions).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "cdbcm/bcm/particle_set.hpp"
#include "cdbcm/io/checkpoint.hpp"
#include "cdbcm/io/vtk_writer.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/detail/openmp.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/solver/sweep/partitioned.hpp"
#include "cdbcm/tessellation/voronoi.hpp"
#include "cdbcm_scenarios/drum_fill.hpp"

namespace {

struct bcm_config : cdbcm::default_config {
  using contact_law = cdbcm::laws::bonded_cell<>;
};
using bcm_simulation = cdbcm::simulation<bcm_config>;

constexpr double drum_omega_50rpm = 50 * 2 * std::numbers::pi / 60;  // 5.236 rad/s
constexpr int balls = 25;
constexpr int rigid_settle_steps = 600;                      // 0.3 s at h = 5e-4 s
constexpr int rigid_shear_steps = 400;                       // 0.2 s at 50 rpm, at most 100 sweeps per step
constexpr int warm_up_at_rest = 3, warm_up_under_shear = 5;  // BCM steps, at most 100 sweeps each
const cdbcm::tessellation::voronoi cell_generator{.d_cell = 5e-4, .alpha = 0.5};

cdbcm::scenarios::drum_fill_spec packing_spec() {
  cdbcm::scenarios::drum_fill_spec spec;  // the drum benchmark's spec
  spec.particles = 750;
  spec.balls = balls;
  return spec;
}

// Wall-clock cost of the scene preparation (s), reported as counters.
struct scene_timings {
  double rigid_settle = 0, rigid_shear = 0;
  double settled_kinetic_energy = 0;  // J/m, of the rigid scene after settling
  double sheared_kinetic_energy = 0;  // J/m, of the rigid scene after 0.2 s at 50 rpm
};
scene_timings& timings() {
  static scene_timings t;
  return t;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The rigid drum after filling and 0.3 s of settling with the drum at rest.
const cdbcm::simulation<>& settled_rigid() {
  static const std::unique_ptr<cdbcm::simulation<>> sim = [] {
    auto s = std::make_unique<cdbcm::simulation<>>(cdbcm::scenarios::drum_flow_parameters(),
                                                   cdbcm::laws::signorini_coulomb{0.4});
    auto solver = s->parameters().solver;
    solver.max_iterations = 50;
    s->set_solver_parameters(solver);
    cdbcm::scenarios::fill_drum(*s, packing_spec());
    s->drums()[0].omega = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < rigid_settle_steps; ++k) s->step();
    timings().rigid_settle = seconds_since(t0);
    timings().settled_kinetic_energy = s->kinetic_energy();
    return s;
  }();
  return *sim;
}

// The settled rigid drum after 0.2 s at 50 rpm: a flowing bed.
const cdbcm::simulation<>& sheared_rigid() {
  static const std::unique_ptr<cdbcm::simulation<>> sim = [] {
    auto s = std::make_unique<cdbcm::simulation<>>(settled_rigid());
    s->drums()[0].omega = drum_omega_50rpm;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < rigid_shear_steps; ++k) s->step();
    timings().rigid_shear = seconds_since(t0);
    timings().sheared_kinetic_energy = s->kinetic_energy();
    return s;
  }();
  return *sim;
}

cdbcm::simulation_parameters bcm_parameters() {
  cdbcm::simulation_parameters p;
  p.time_step = 1e-5;
  p.alert_distance = 5e-5;
  p.verlet_skin = 1.25e-4;
  p.solver.tolerance = 1e-4;
  p.solver.max_iterations = 1000;
  p.fragments.mode = cdbcm::solver::fragment_mode::cells;  // this file measures the cell-level solve
  return p;
}

cdbcm::laws::bonded_cell<> bcm_law() {
  return cdbcm::laws::bonded_cell<>{
      .c_n = 1e6, .beta = 1.0, .epsilon = 1e-6, .mu = 0.4, .friction = cdbcm::laws::signorini_coulomb{0.4}};
}

struct packing {
  bcm_simulation sim;
  cdbcm::bcm::particle_set particles;
  std::vector<cdbcm::geometry::convex_polygon> outlines;  // the parents' world polygons
  double build_seconds = 0;                               // copy of the rigid scene into sim
  double warm_up_seconds = 0;                             // the warm-up BCM steps
  explicit packing(const cdbcm::simulation_parameters& p) : sim(p, bcm_law()) {}
};

// Copies the rigid scene into a BCM simulation: drum, balls as rigid bodies, pentagons cut into
// bonded cells that inherit their rigid motion; then `warm_up` steps at a 100-sweep cap.
std::unique_ptr<packing> make_packing(const cdbcm::simulation<>& rigid, double drum_omega, int warm_up) {
  auto pk = std::make_unique<packing>(bcm_parameters());
  const auto t0 = std::chrono::steady_clock::now();
  pk->sim.add_drum(cdbcm::body::drum_wall{{0, 0}, packing_spec().drum_radius, drum_omega, 0});
  const auto& b = rigid.bodies();
  for (cdbcm::body::body_index k = 0; k < b.size(); ++k) {
    if (k < balls) {
      pk->sim.add_body(b.world_polygon(k), b.density(k), b.velocity(k), b.omega(k));
    } else {
      pk->outlines.push_back(b.world_polygon(k));
      pk->particles.add_particle(pk->sim, pk->outlines.back(), b.density(k), cell_generator, 1000 + k,
                                 b.velocity(k), b.omega(k));
    }
  }
  pk->build_seconds = seconds_since(t0);
  auto warm = pk->sim.parameters().solver;
  warm.max_iterations = 100;
  pk->sim.set_solver_parameters(warm);
  const auto t1 = std::chrono::steady_clock::now();
  for (int k = 0; k < warm_up; ++k) pk->sim.step();
  pk->warm_up_seconds = seconds_since(t1);
  pk->particles.update(pk->sim);
  pk->sim.set_solver_parameters(bcm_parameters().solver);
  return pk;
}

packing& at_rest() {
  static const std::unique_ptr<packing> pk = make_packing(settled_rigid(), 0.0, warm_up_at_rest);
  return *pk;
}

packing& under_shear() {
  static const std::unique_ptr<packing> pk =
      make_packing(sheared_rigid(), drum_omega_50rpm, warm_up_under_shear);
  return *pk;
}

void set_scene_counters(benchmark::State& state, packing& pk) {
  state.counters["cells"] = static_cast<double>(pk.sim.bodies().size() - balls);
  state.counters["bonds"] = static_cast<double>(pk.sim.bond_count());
  state.counters["parents"] = static_cast<double>(pk.particles.parent_count());
  state.counters["setup_build_s"] = pk.build_seconds;
  state.counters["setup_warm_up_s"] = pk.warm_up_seconds;
  state.counters["setup_rigid_settle_s"] = timings().rigid_settle;
  state.counters["setup_rigid_shear_s"] = timings().rigid_shear;
  state.counters["settled_rigid_kinetic_J_per_m"] = timings().settled_kinetic_energy;
  state.counters["sheared_rigid_kinetic_J_per_m"] = timings().sheared_kinetic_energy;
}

void run_steps(benchmark::State& state, packing& pk) {
  auto& sim = pk.sim;
  double contacts = 0, bonded = 0, frictional = 0, active = 0, iterations = 0, converged = 0, visits = 0;
  double solve = 0, detect = 0, prepare = 0, wall = 0, steps = 0, broken = 0, e_mean = 0, e_max = 0;
  int max_iterations = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = sim.step();
    wall += seconds_since(t0);
    std::uint32_t nb = 0;
    for (const auto& info : sim.contact_infos()) nb += info.source == cdbcm::contact_source::bond;
    contacts += r.contacts;
    bonded += nb;
    frictional += r.contacts - nb;
    active += r.solve.active_points;
    iterations += r.solve.iterations;
    max_iterations = std::max(max_iterations, r.solve.iterations);
    converged += r.solve.converged ? 1 : 0;
    visits += double(r.solve.active_points) * r.solve.iterations;
    solve += r.solve_seconds;
    detect += r.detection_seconds;
    prepare += r.prepare_seconds;
    broken += r.broken_points;
    e_mean += r.solve.mean_change;
    e_max += r.solve.max_change;
    steps += 1;
  }
  if (broken > 0) pk.particles.update(sim);
  state.counters["ms_per_step"] = 1e3 * wall / steps;
  state.counters["contacts"] = contacts / steps;
  state.counters["bonded_points"] = bonded / steps;
  state.counters["frictional_points"] = frictional / steps;
  state.counters["active_points"] = active / steps;
  state.counters["nlgs_iterations"] = iterations / steps;  // sweeps ("iterations" is taken in the JSON)
  state.counters["nlgs_max_iterations"] = max_iterations;
  state.counters["converged_fraction"] = converged / steps;
  state.counters["final_e_mean"] = e_mean / steps;  // residuals of the last checked sweep
  state.counters["final_e_max"] = e_max / steps;
  state.counters["detection_ms"] = 1e3 * detect / steps;
  state.counters["prepare_ms"] = 1e3 * prepare / steps;
  state.counters["solve_ms"] = 1e3 * solve / steps;
  state.counters["ns_per_contact_iteration"] = 1e9 * solve / std::max(1.0, visits);
  state.counters["broken_points"] = broken;
  state.counters["steps"] = steps;
  set_scene_counters(state, pk);
  state.SetLabel("h = 1e-5 s, tol 1e-4, cap 1000");
}

void BM_bcm_packing_at_rest(benchmark::State& state) {
  run_steps(state, at_rest());
}
BENCHMARK(BM_bcm_packing_at_rest)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_bcm_packing_under_shear(benchmark::State& state) {
  run_steps(state, under_shear());
}
BENCHMARK(BM_bcm_packing_under_shear)->Unit(benchmark::kMillisecond)->UseRealTime();

// Fragments (union-find roots, areas, free perimeters, smallest enclosing circles) and the
// sample measures of the at-rest packing, per call.
void BM_bcm_fragment_analysis(benchmark::State& state) {
  auto& pk = at_rest();
  std::size_t fragments = 0;
  for (auto _ : state) {
    const auto f = pk.particles.fragments(pk.sim);
    const auto m = pk.particles.summarize(pk.sim, f);
    fragments = f.size();
    benchmark::DoNotOptimize(m);
  }
  state.counters["fragments"] = static_cast<double>(fragments);
  set_scene_counters(state, pk);
}
BENCHMARK(BM_bcm_fragment_analysis)->Unit(benchmark::kMillisecond);

// Cells generated per second by voronoi::tessellate on the 750 parents of the packing (one
// iteration = all 750), and the time of the whole construction of the at-rest packing.
void BM_bcm_packing_tessellation(benchmark::State& state) {
  auto& pk = at_rest();
  std::int64_t cells = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < pk.outlines.size(); ++k) {
      const auto c = cell_generator.tessellate(pk.outlines[k], 1000 + balls + k);
      cells += static_cast<std::int64_t>(c.size());
      benchmark::DoNotOptimize(c.data());
    }
  }
  state.SetItemsProcessed(cells);
  const double built_cells = static_cast<double>(pk.sim.bodies().size() - balls);
  state.counters["build_ms"] = 1e3 * pk.build_seconds;
  state.counters["build_cells_per_second"] = built_cells / pk.build_seconds;
  set_scene_counters(state, pk);
}
BENCHMARK(BM_bcm_packing_tessellation)->Unit(benchmark::kMillisecond);

}  // namespace

// ---- Parallel sweep order and the per-stage profile (docs/performance.md, "Parallel sweep") ----
// BM_bcm_packing_parallel_sweep/<cap>/<tolerance x 1e6>: one measured BCM step of the at-rest
// packing (its own copy, built and warmed up as above, then frozen as a checkpoint) with seven
// sweep orders, each restarted from the same checkpoint bytes: sweep::shuffled (the default),
// sweep::forward, sweep::partitioned with P = 2 parts on 1 and on 2 OpenMP threads, with P = 8
// parts on 2 threads, and with P = 2 unshuffled (storage order inside each part, the parallel
// counterpart of forward) on 1 and 2 threads. One benchmark iteration runs the seven once, in an
// order rotated every iteration (and across repetitions), so that the machine's load falls on
// all of them alike; the counters are medians over the iterations: <order>_solve_ms,
// <order>_sweeps, <order>_e_mean, <order>_e_max (residuals of the last checked sweep),
// <order>_ns_per_contact_iteration; the speed-ups of the solve: speedup_2threads_vs_shuffled,
// speedup_2threads_vs_1thread (the same parts, the same bits: a pure parallel speed-up;
// identical_1_vs_2_threads = 1 when the velocities after the two runs are bitwise equal),
// speedup_8parts_2threads_vs_shuffled, speedup_unshuffled_2threads_vs_1thread and
// speedup_unshuffled_2threads_vs_forward; boundary_fraction_2parts and _8parts, the share of the
// active points on the cuts (swept by one thread). Stage medians of the shuffled step:
// stage_detection_ms, stage_prepare_ms, stage_solve_ms, stage_update_ms (the rest of step():
// bonds, warm-start memory, energy, positions), stage_fragments_ms (particle_set::update and
// measure), stage_output_ms (a VTK frame of every cell written to a temporary directory plus a
// checkpoint serialized to memory). load_1min_start/end: the load average around the run.
struct shuffled_bcm_config : bcm_config {};
struct forward_bcm_config : bcm_config {
  using sweep_order = cdbcm::solver::sweep::forward;
};
struct partitioned_bcm_config : bcm_config {
  using sweep_order = cdbcm::solver::sweep::partitioned;
};

struct frozen_packing {
  std::string checkpoint;  // the simulation after its warm-up
  cdbcm::bcm::particle_set particles;
};
const frozen_packing& frozen_at_rest() {
  static const frozen_packing f = [] {
    const auto pk = make_packing(settled_rigid(), 0.0, warm_up_at_rest);
    cdbcm::io::checkpoint_writer w("bcm packing");
    pk->sim.serialize(w);
    return frozen_packing{w.contents(), pk->particles};
  }();
  return f;
}

template <class Config>
std::unique_ptr<cdbcm::simulation<Config>> thaw(const cdbcm::solver::solver_parameters& solver,
                                                typename Config::sweep_order sweep = {}) {
  auto p = bcm_parameters();
  auto s =
      std::make_unique<cdbcm::simulation<Config>>(p, bcm_law(), cdbcm::restitution::weighted_mean{}, sweep);
  cdbcm::io::checkpoint_reader r(frozen_at_rest().checkpoint, "bcm packing", "bcm packing");
  s->serialize(r);
  r.finish();
  s->set_solver_parameters(solver);  // after loading: the checkpoint checks the run's own settings
  return s;
}

void set_threads(int n) {
#if defined(_OPENMP)
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double load_1min() {
  double load[1] = {0};
  return getloadavg(load, 1) == 1 ? load[0] : -1;
}

void BM_bcm_packing_parallel_sweep(benchmark::State& state) {
  auto solver = bcm_parameters().solver;
  solver.max_iterations = static_cast<int>(state.range(0));
  solver.tolerance = 1e-6 * static_cast<double>(state.range(1));
  const auto& frozen = frozen_at_rest();
  const int threads_before = cdbcm::solver::detail::max_threads();
  state.counters["load_1min_start"] = load_1min();

  constexpr int variants = 7;
  const char* names[variants] = {"shuffled",
                                 "forward",
                                 "partitioned_1thread",
                                 "partitioned_2threads",
                                 "partitioned_8parts_2threads",
                                 "partitioned_unshuffled_1thread",
                                 "partitioned_unshuffled_2threads"};
  std::vector<double> solve[variants], sweeps[variants], e_mean[variants], e_max[variants],
      per_visit[variants];
  std::vector<double> detection, prepare, stage_solve, update, fragments, output;
  std::vector<double> speedup_vs_shuffled, speedup_vs_1thread, speedup_8parts_vs_shuffled,
      speedup_unshuffled_vs_1thread, speedup_unshuffled_vs_forward;
  double identical = 1, contacts = 0, boundary2 = 0, boundary8 = 0;
  const auto tmp = std::filesystem::temp_directory_path() / "cdbcm_bench_output";
  std::filesystem::create_directories(tmp);
  static int round = 0;  // carried over repetitions, so that the rotation goes on
  for (auto _ : state) {
    double solve_s[variants] = {};
    std::vector<cdbcm::body::body_velocity> after_1thread, after_2threads;
    for (int r = 0; r < variants; ++r) {
      const int v = (r + round) % variants;
      const auto record = [&](const cdbcm::step_report& rep) {
        solve_s[v] = rep.solve_seconds;
        solve[v].push_back(1e3 * rep.solve_seconds);
        sweeps[v].push_back(rep.solve.iterations);
        e_mean[v].push_back(rep.solve.mean_change);
        e_max[v].push_back(rep.solve.max_change);
        per_visit[v].push_back(1e9 * rep.solve_seconds /
                               std::max(1.0, double(rep.solve.active_points) * rep.solve.iterations));
        contacts = rep.contacts;
      };
      if (v == 0) {
        auto sim = thaw<shuffled_bcm_config>(solver);
        auto particles = frozen.particles;
        const auto t0 = std::chrono::steady_clock::now();
        const auto rep = sim->step();
        const double wall = seconds_since(t0);
        record(rep);
        detection.push_back(1e3 * rep.detection_seconds);
        prepare.push_back(1e3 * rep.prepare_seconds);
        stage_solve.push_back(1e3 * rep.solve_seconds);
        update.push_back(1e3 * (wall - rep.detection_seconds - rep.prepare_seconds - rep.solve_seconds));
        const auto t1 = std::chrono::steady_clock::now();
        particles.update(*sim);
        const auto measures = particles.measure(*sim);
        benchmark::DoNotOptimize(measures);
        fragments.push_back(1e3 * seconds_since(t1));
        const auto t2 = std::chrono::steady_clock::now();
        cdbcm::io::polygon_frame frame;
        const auto& b = sim->bodies();
        for (cdbcm::body::body_index k = 0; k < b.size(); ++k) {
          for (const auto& p : b.world_vertices(k)) {
            frame.x.push_back(p.x());
            frame.y.push_back(p.y());
          }
          frame.offsets.push_back(static_cast<std::uint32_t>(frame.x.size()));
        }
        cdbcm::io::write_vtp(tmp / "cells.vtp", frame);
        cdbcm::io::checkpoint_writer w("bcm packing");
        sim->serialize(w);
        benchmark::DoNotOptimize(w.size());
        output.push_back(1e3 * seconds_since(t2));
      } else if (v == 1) {
        record(thaw<forward_bcm_config>(solver)->step());
      } else {
        const std::uint32_t parts = v == 4 ? 8 : 2;
        set_threads(v == 2 || v == 5 ? 1 : 2);
        auto sim = thaw<partitioned_bcm_config>(solver, cdbcm::solver::sweep::partitioned{parts, v < 5});
        record(sim->step());
        set_threads(threads_before);
        const auto vel = sim->bodies().velocities();
        if (v == 2) after_1thread.assign(vel.begin(), vel.end());
        if (v == 3) after_2threads.assign(vel.begin(), vel.end());
        // Share of the points on the cut, swept by one thread.
        std::vector<std::uint32_t> active;
        for (std::uint32_t a = 0; a < sim->contacts().size(); ++a)
          if (sim->contact_statuses()[a] != cdbcm::laws::contact_status::inactive) active.push_back(a);
        cdbcm::solver::sweep::partitioned cut{parts};
        cut.partition(sim->contacts(), active, sim->bodies().velocities());
        (v == 4 ? boundary8 : boundary2) = double(cut.boundary(0).size()) / double(active.size());
      }
    }
    speedup_vs_shuffled.push_back(solve_s[0] / solve_s[3]);
    speedup_vs_1thread.push_back(solve_s[2] / solve_s[3]);
    speedup_8parts_vs_shuffled.push_back(solve_s[0] / solve_s[4]);
    speedup_unshuffled_vs_1thread.push_back(solve_s[5] / solve_s[6]);
    speedup_unshuffled_vs_forward.push_back(solve_s[1] / solve_s[6]);
    if (after_1thread.size() != after_2threads.size() ||
        std::memcmp(after_1thread.data(), after_2threads.data(),
                    after_1thread.size() * sizeof(cdbcm::body::body_velocity)) != 0)
      identical = 0;
    ++round;
  }
  std::filesystem::remove_all(tmp);
  for (int v = 0; v < variants; ++v) {
    const std::string n = names[v];
    state.counters[n + "_solve_ms"] = median(solve[v]);
    state.counters[n + "_sweeps"] = median(sweeps[v]);
    state.counters[n + "_e_mean"] = median(e_mean[v]);
    state.counters[n + "_e_max"] = median(e_max[v]);
    state.counters[n + "_ns_per_contact_iteration"] = median(per_visit[v]);
  }
  state.counters["speedup_2threads_vs_shuffled"] = median(speedup_vs_shuffled);
  state.counters["speedup_2threads_vs_1thread"] = median(speedup_vs_1thread);
  state.counters["speedup_8parts_2threads_vs_shuffled"] = median(speedup_8parts_vs_shuffled);
  state.counters["speedup_unshuffled_2threads_vs_1thread"] = median(speedup_unshuffled_vs_1thread);
  state.counters["speedup_unshuffled_2threads_vs_forward"] = median(speedup_unshuffled_vs_forward);
  state.counters["boundary_fraction_2parts"] = boundary2;
  state.counters["boundary_fraction_8parts"] = boundary8;
  state.counters["identical_1_vs_2_threads"] = identical;
  state.counters["stage_detection_ms"] = median(detection);
  state.counters["stage_prepare_ms"] = median(prepare);
  state.counters["stage_solve_ms"] = median(stage_solve);
  state.counters["stage_update_ms"] = median(update);
  state.counters["stage_fragments_ms"] = median(fragments);
  state.counters["stage_output_ms"] = median(output);
  state.counters["contacts"] = contacts;
  state.counters["openmp_threads_available"] = threads_before;
  state.counters["load_1min_end"] = load_1min();
  state.SetLabel("h = 1e-5 s, P = 2 parts, medians over rotated rounds");
}
// Cap 1000 and tolerance 1e-4 are the packing's own numerics (no order converges in 1000 sweeps
// from the warm-up state: equal sweep counts, compare the residuals); tolerance 2e-3 with cap
// 3000 measures the time to one residual (every order converges before the cap).
BENCHMARK(BM_bcm_packing_parallel_sweep)
    ->Args({1000, 100})
    ->Iterations(4)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK(BM_bcm_packing_parallel_sweep)
    ->Args({3000, 2000})
    ->Iterations(3)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

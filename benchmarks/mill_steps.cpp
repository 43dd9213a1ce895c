// Whole steps of a mill preset, timed by stage: the measuring program of docs/performance.md,
// "Rigid fragments". Builds and settles the preset's sample, starts the drum, then runs STEPS steps
// at tolerance 1e-4 and a 1000-sweep cap with plain Gauss-Seidel (numerics.solver=nlgs; another
// solver by numerics.solver=NAME), and prints per step the averages of the step_report
// counters (wall, solve, reduction, internal checks, detection, prepare; sweeps, unlocks, re-solves).
//
//   cdbcm_mill_steps PRESET cells|rigid STEPS [D_CELL] [GROUP.KEY=VALUE ...]
//
// D_CELL (m) overrides material.d_cell, e.g. 0.002 for one cell per pentagon (no bonds).
// GROUP.KEY=VALUE sets any numeric or string field of the mill config (docs/mill.md), e.g.
// balls.density=2500 or numerics.solver=subspace; solver.subspace_interval=N sets the sweeps
// between two subspace solves, solver.anderson_depth=N the sweeps Anderson mixing combines,
// solver.prefetch_above_bytes=N the rows' size above which the sweep loop prefetches (0: always;
// speed only, the same bits); solver.focus_sweeps=N and solver.focus_threshold=X set the passes of
// numerics.solver=focused (solver/focused_passes.hpp). The last line
// adds the distribution of sweeps per step (median, 90th and 99th percentiles, largest).
//
// Sweep orders compared on the same states: compare.sweeps=ORDER,ORDER,... (names of
// numerics.sweep) solves every step of the run again on a copy of the simulation in each listed
// order, from the same state and warm start, before the run's own step; the run itself continues in
// numerics.sweep's order. The orders' trajectories would diverge within a few hundred steps (a
// granular flow is chaotic), which makes whole runs in different orders compare different states.
// The last lines then give, per order, the mean and 99th percentile of the sweeps, the steps at the
// cap and the solve time per step. compare.merge_sides=0|1 adds such a copy solved in the run's
// order with side merging of the rigid-fragment solve off or on (solver/side_merge.hpp), and
// compare.park_open=0|1 one with open points swept or parked (solver/open_parking.hpp).
// compare.solve=METHOD/TOLERANCE/CAP[/EXTRAPOLATION] adds a copy solved by another solve (METHOD
// nlgs, focused, subspace or anderson; tolerance; sweep cap; focus_extrapolation, else the run's),
// to ask whether two solves break the same bonds from the same states: for every copy the last
// lines give the points it broke, its tensile share, how many of them the run broke in the same
// step (the same point of the same bond), its unlocks and re-solves, and the sum over the steps of
// the bonded points' plastic increments |d delta_t| + |d delta_n| (m), the copy's and the run's.
//
// Clusters of persistently sticking contacts: diagnose.sticking=K counts, after every step, the
// points that ended closed (R_n > 0) and sticking in each of the last K steps, joins the bodies
// they touch (a drum point joins its body to the drum), and prints the averages per step: such
// points, bodies held to the drum by them, clusters of two or more bodies not held (their count,
// mean and largest size), and balls in either (the candidate of docs/performance.md, "The dense
// bed": bodies moved as one rigid cluster).
//
// Steps written out for other solvers: export.fc2d=DIR writes the contact problem of every
// export.every-th step (default 100) as DIR/step_<N>.dat in the FC2D format (io/fc2d_writer.hpp,
// solver/step_problem.hpp; the first solve of the step, before any re-solve), the impulses its
// solve starts from as DIR/step_<N>.start.txt, those it ended with as DIR/step_<N>.final.txt
// (steps without bonds in the sweep), and one line per written step to DIR/index.csv
// (step, contacts, sweeps, converged) once the step is done.
//
// The charge over the run, to compare solvers on physics: the mean kinetic energy of the bodies,
// the drum's mean power (its work on the charge over the simulated time) and the mean angle of
// the charge's centre of mass about the drum axis, from straight below (its side tells the sense
// of rotation; its size is the bed's inclination, a proxy of the free-surface angle).
//
// Saved states, so that solvers are compared from the same flowing bed: state.save=FILE writes the
// state after the STEPS steps; state.load=FILE starts from it instead of settling (same PRESET and
// D_CELL; the file keeps the solver settings it was written with, and the measured steps use
// this command's).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <numeric>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "cdbcm/io/atomic_file.hpp"
#include "cdbcm/io/checkpoint.hpp"
#include "cdbcm/io/fc2d_writer.hpp"
#include "cdbcm/mill/mill_config.hpp"
#include "cdbcm/mill/sample_builder.hpp"

namespace {
/// compare.solve's METHOD/TOLERANCE/CAP[/EXTRAPOLATION] applied to the run's solver settings.
cdbcm::solver::solver_parameters parse_solve(const std::string& spec, cdbcm::solver::solver_parameters p) {
  using cdbcm::input_error;
  std::vector<std::string> part;
  for (std::size_t from = 0; from <= spec.size();) {
    const std::size_t slash = std::min(spec.find('/', from), spec.size());
    part.push_back(spec.substr(from, slash - from));
    from = slash + 1;
  }
  if (part.size() < 3 || part.size() > 4)
    throw input_error("compare.solve", "must be METHOD/TOLERANCE/CAP[/EXTRAPOLATION], got " + spec);
  using m = cdbcm::solver::solver_method;
  if (part[0] == "nlgs")
    p.method = m::nlgs;
  else if (part[0] == "focused")
    p.method = m::focused;
  else if (part[0] == "subspace")
    p.method = m::subspace;
  else if (part[0] == "anderson")
    p.method = m::anderson;
  else
    throw input_error("compare.solve", "method must be nlgs, focused, subspace or anderson, got " + part[0]);
  p.tolerance = std::stod(part[1]);
  p.max_iterations = std::stoi(part[2]);
  if (part.size() == 4) p.focus_extrapolation = std::stod(part[3]);
  p.validate();
  return p;
}

/// Sets the field named "group.key" of c from text; false if there is no such field.
bool set_field(cdbcm::mill::mill_config& c, std::string_view name, const std::string& text) {
  bool found = false;
  cdbcm::mill::for_each_field(c, [&](std::string_view group, std::string_view key, auto& field) {
    const std::string full = group.empty() ? std::string(key) : std::string(group) + "." + std::string(key);
    if (full != name) return;
    found = true;
    using T = std::remove_reference_t<decltype(field)>;
    if constexpr (std::is_same_v<T, std::string>)
      field = text;
    else if constexpr (std::is_floating_point_v<T>)
      field = std::stod(text);
    else
      field = static_cast<T>(std::stoll(text));
  });
  return found;
}

/// diagnose.sticking (file comment): how many steps each point has ended closed and sticking, and
/// the clusters such points make.
class sticking_clusters {
 public:
  template <class Sim>
  void record(const Sim& sim, const std::vector<cdbcm::body::body_index>& balls, int k) {
    using cdbcm::laws::contact_status;
    const auto rows = sim.contacts();
    const auto infos = sim.contact_infos();
    const auto status = sim.contact_statuses();
    const std::size_t n = sim.bodies().size();
    const std::size_t drum = n;  // the union-find node of every drum
    parent_.resize(n + 1);
    std::iota(parent_.begin(), parent_.end(), std::size_t{0});
    next_.clear();
    std::size_t closed_sticking = 0, persistent = 0;
    for (std::size_t a = 0; a < rows.size(); ++a) {
      if (status[a] != contact_status::stick || !(rows[a].r_n > 0)) continue;
      ++closed_sticking;
      const std::uint64_t key = infos[a].key.pair * 0x9E3779B97F4A7C15ull ^ infos[a].key.feature;
      const auto found = count_.find(key);
      const int c = (found == count_.end() ? 0 : found->second) + 1;
      next_[key] = c;
      if (c < k) continue;
      ++persistent;
      const auto source = infos[a].source;
      if (source == cdbcm::contact_source::drum)
        join(rows[a].i, drum);
      else if (source == cdbcm::contact_source::body_body)
        join(rows[a].i, rows[a].j);
    }
    count_.swap(next_);
    size_.assign(n + 1, 0);
    for (std::size_t b = 0; b < n; ++b) ++size_[find(b)];
    const std::size_t held = size_[find(drum)];
    std::size_t groups = 0, grouped = 0, largest = 0;
    for (std::size_t b = 0; b < n; ++b)
      if (find(b) == b && b != find(drum) && size_[b] >= 2) {
        ++groups;
        grouped += size_[b];
        largest = std::max(largest, size_[b]);
      }
    std::size_t balls_held = 0, balls_grouped = 0;
    for (const auto b : balls) {
      if (find(b) == find(drum))
        ++balls_held;
      else if (size_[find(b)] >= 2)
        ++balls_grouped;
    }
    ++steps_;
    points_ += static_cast<double>(rows.size());
    closed_sticking_ += static_cast<double>(closed_sticking);
    persistent_ += static_cast<double>(persistent);
    held_ += static_cast<double>(held);
    groups_ += static_cast<double>(groups);
    grouped_ += static_cast<double>(grouped);
    largest_ += static_cast<double>(largest);
    balls_held_ += static_cast<double>(balls_held);
    balls_grouped_ += static_cast<double>(balls_grouped);
    bodies_ = static_cast<double>(n);
  }

  void print(int k) const {
    const double s = std::max(1.0, static_cast<double>(steps_));
    std::printf(
        "sticking (K = %d steps): per step %.0f points, %.0f closed and sticking, %.0f of them in each of "
        "the "
        "last %d steps; of %.0f bodies %.1f held to the drum by them, %.1f in %.1f other clusters (mean size "
        "%.1f, largest %.1f); balls held %.2f, in other clusters %.2f\n",
        k, points_ / s, closed_sticking_ / s, persistent_ / s, k, bodies_, held_ / s, grouped_ / s,
        groups_ / s, groups_ > 0 ? grouped_ / groups_ : 0.0, largest_ / s, balls_held_ / s,
        balls_grouped_ / s);
  }

 private:
  std::size_t find(std::size_t b) {
    while (parent_[b] != b) b = parent_[b] = parent_[parent_[b]];
    return b;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }
  std::unordered_map<std::uint64_t, int> count_, next_;
  std::vector<std::size_t> parent_, size_;
  long steps_ = 0;
  double points_ = 0, closed_sticking_ = 0, persistent_ = 0, held_ = 0, groups_ = 0, grouped_ = 0,
         largest_ = 0, balls_held_ = 0, balls_grouped_ = 0, bodies_ = 0;
};
}  // namespace

int main(int argc, char** argv) {
  using namespace cdbcm;
  if (argc < 4) {
    std::fprintf(stderr, "usage: cdbcm_mill_steps PRESET cells|rigid STEPS [D_CELL] [GROUP.KEY=VALUE ...]\n");
    return 2;
  }
  try {
    mill::mill_config c = mill::preset(argv[1]);
    c.numerics.tolerance = 1e-4;
    c.numerics.max_iterations = 1000;
    // The reference solve unless numerics.solver=... is given: every measurement of
    // docs/performance.md compares against it (cdbcm-mill's default is "focused").
    c.numerics.solver = "nlgs";
    c.numerics.fragments = argv[2];
    const long steps = std::atol(argv[3]);
    if (steps <= 0) throw input_error("STEPS", std::string("must be a positive integer, got ") + argv[3]);
    int subspace_interval = 0, anderson_depth = 0, sticking_steps = 0, focus_sweeps = 0;
    double focus_threshold = 0;
    long long prefetch_above_bytes = -1;  // -1: the default
    std::string save_path, load_path, export_dir;
    long export_every = 100;
    std::vector<std::string> compared;  // compare.sweeps, then "merge_sides=N" for compare.merge_sides
    for (int k = 4; k < argc; ++k) {
      const std::string arg = argv[k];
      const std::size_t eq = arg.find('=');
      if (eq == std::string::npos) {
        c.material.d_cell = std::stod(arg);
      } else if (arg.substr(0, eq) == "state.save") {
        save_path = arg.substr(eq + 1);
      } else if (arg.substr(0, eq) == "export.fc2d") {
        export_dir = arg.substr(eq + 1);
      } else if (arg.substr(0, eq) == "export.every") {
        export_every = std::atol(arg.substr(eq + 1).c_str());
        if (export_every < 1)
          throw input_error("export.every", "must be at least 1, got " + arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "state.load") {
        load_path = arg.substr(eq + 1);
      } else if (arg.substr(0, eq) == "solver.subspace_interval") {
        subspace_interval = std::stoi(arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "solver.anderson_depth") {
        anderson_depth = std::stoi(arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "solver.focus_sweeps") {
        focus_sweeps = std::stoi(arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "solver.focus_threshold") {
        focus_threshold = std::stod(arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "solver.prefetch_above_bytes") {
        prefetch_above_bytes = std::stoll(arg.substr(eq + 1));
        if (prefetch_above_bytes < 0)
          throw input_error("solver.prefetch_above_bytes", "must be at least 0, got " + arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "diagnose.sticking") {
        sticking_steps = std::stoi(arg.substr(eq + 1));
        if (sticking_steps < 1)
          throw input_error("diagnose.sticking", "must be at least 1, got " + arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "compare.merge_sides") {
        compared.push_back("merge_sides=" + arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "compare.park_open") {
        compared.push_back("park_open=" + arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "compare.solve") {
        compared.push_back("solve=" + arg.substr(eq + 1));
      } else if (arg.substr(0, eq) == "compare.sweeps") {
        std::string list = arg.substr(eq + 1);
        for (std::size_t from = 0; from <= list.size();) {
          const std::size_t comma = std::min(list.find(',', from), list.size());
          compared.push_back(list.substr(from, comma - from));
          (void)solver::sweep::parse_sweep_kind(compared.back(), "compare.sweeps");
          from = comma + 1;
        }

      } else if (!set_field(c, arg.substr(0, eq), arg.substr(eq + 1))) {
        throw input_error(arg.substr(0, eq), "no such field of the mill config");
      }
    }
    c.validate();
    using clock = std::chrono::steady_clock;
    const auto t_build = clock::now();
    const std::string fingerprint = std::string(argv[1]) + " d_cell " + std::to_string(c.material.d_cell);
    auto sample = load_path.empty() ? mill::build_sample(c) : mill::build_sample(c, {}, false);
    auto& sim = sample.sim;
    if (!load_path.empty()) {
      io::checkpoint_reader in(load_path, fingerprint);
      // The solver settings are stored as their bytes, after their size: a file of another layout
      // is refused here rather than misread. The one older layout read is that of the builds before
      // focus_extrapolation, the record's last field: their bytes are this record's first ones, and
      // those builds did not extrapolate.
      std::uint64_t saved_size = 0;
      in.io(saved_size);
      constexpr std::size_t before_extrapolation = offsetof(solver::solver_parameters, focus_extrapolation);
      if (saved_size != sizeof(solver::solver_parameters) && saved_size != before_extrapolation)
        throw input_error("state.load", load_path + " holds solver settings of " +
                                            std::to_string(saved_size) + " bytes, this build's are " +
                                            std::to_string(sizeof(solver::solver_parameters)) +
                                            ": save the state again with this build");
      solver::solver_parameters saved;
      if (saved_size == sizeof(solver::solver_parameters)) {
        in.io(saved);
      } else {
        in.read_bytes(&saved, before_extrapolation);
        saved.focus_extrapolation = 0;
      }
      const solver::solver_parameters wanted = sim.parameters().solver;
      sim.set_solver_parameters(saved);
      in.io(sim);
      in.io(sample.particles);
      in.io(sample.balls);
      in.finish();
      sim.set_solver_parameters(wanted);
      std::printf("started from %s at t = %.4f s (step %llu)\n", load_path.c_str(), sim.time(),
                  static_cast<unsigned long long>(sim.step_count()));
    }
    if (subspace_interval > 0 || anderson_depth > 0 || prefetch_above_bytes >= 0 || focus_sweeps > 0 ||
        focus_threshold > 0) {
      solver::solver_parameters sp = sim.parameters().solver;
      if (focus_sweeps > 0) sp.focus_sweeps = focus_sweeps;
      if (focus_threshold > 0) sp.focus_threshold = focus_threshold;
      if (subspace_interval > 0) sp.subspace_interval = subspace_interval;
      if (anderson_depth > 0) sp.anderson_depth = anderson_depth;
      if (prefetch_above_bytes >= 0) sp.prefetch_above_bytes = static_cast<std::size_t>(prefetch_above_bytes);
      sim.set_solver_parameters(sp);
    }
    // Per compared order: sweeps per step, steps at the cap, solve time.
    struct shadow_record {
      solver::sweep::selectable order;
      int merge_sides = -1;  // 0 or 1 to solve the copy with side merging off or on; -1 as the run
      int park_open = -1;    // 0 or 1 to solve the copy with open points swept or parked; -1 as the run
      std::optional<solver::solver_parameters> solve_with;  // compare.solve: the copy's solver settings
      std::vector<int> sweeps;
      long capped = 0;
      double solve = 0;
      long broken = 0, tensile = 0, shared = 0, unlocks = 0, resolves = 0;
      double plastic = 0;  // sum over the steps of the bonded points' plastic slip and opening (m)
      std::vector<breakage_event> step_events;  // the copy's breakage events of the current step
    };
    std::vector<shadow_record> shadows;
    for (const std::string& name : compared) {
      shadow_record& shadow = shadows.emplace_back(
          shadow_record{sim.sweep_order(), -1, -1, std::nullopt, {}, 0, 0.0, 0, 0, 0, 0, 0, 0.0, {}});
      if (name.rfind("merge_sides=", 0) == 0)
        shadow.merge_sides = std::stoi(name.substr(12));
      else if (name.rfind("park_open=", 0) == 0)
        shadow.park_open = std::stoi(name.substr(10));
      else if (name.rfind("solve=", 0) == 0)
        shadow.solve_with = parse_solve(name.substr(6), sim.parameters().solver);
      else
        shadow.order = solver::sweep::selectable(solver::sweep::parse_sweep_kind(name, "compare.sweeps"),
                                                 static_cast<std::uint32_t>(c.numerics.sweep_block),
                                                 static_cast<std::uint32_t>(c.numerics.sweep_parts),
                                                 c.numerics.sweep_threads);
    }
    std::string export_index;
    if (!export_dir.empty()) std::filesystem::create_directories(export_dir);
    sticking_clusters clusters;
    std::vector<int> per_step;
    std::vector<double> per_step_equivalents;
    double kinetic_sum = 0, drum_work = 0, com_angle_sum = 0;
    double focus_visits = 0, extrapolations = 0;
    // At the steps that reach the cap: which of the two bounds failed, and by how much.
    std::vector<double> capped_mean, capped_max;
    std::printf("%s, fragments %s: %zu bodies, %zu bonds, built and settled in %.1f s\n", argv[1], argv[2],
                sim.bodies().size(), sim.bond_count(),
                std::chrono::duration<double>(clock::now() - t_build).count());
    std::fflush(stdout);
    double solve = 0, detection = 0, prepare = 0, check = 0, reduce = 0, reduced_points = 0, points = 0,
           merged_sides = 0, merged_points = 0, parked = 0, released = 0, glued_points = 0, locked = 0,
           locked_cells = 0;
    long sweeps = 0, subspace = 0, unlocks = 0, resolves = 0, checks = 0, capped = 0;
    const std::size_t events_at_start = sim.breakage_events().size();
    const auto t0 = clock::now();
    // The bonded points' plastic displacements at the start of the step, and the sum of their
    // increments |d delta_t| + |d delta_n| (m) over a step of sim or of a copy: how much the step's
    // solve made the interfaces yield, which decides later breakage as much as the breaks themselves.
    using law_type = std::remove_cvref_t<decltype(sim)>::law_type;
    std::vector<laws::velocity2> plastic_before;
    const auto plastic_increment = [&](const auto& after) {
      double sum = 0;
      for (std::uint32_t k = 0; k < after.bond_count(); ++k)
        for (int end = 0; end < 2; ++end) {
          const laws::velocity2 d = law_type::plastic_displacement(after.bond_point_state(k, end));
          const laws::velocity2& b = plastic_before[2 * k + static_cast<std::size_t>(end)];
          sum += std::abs(d.t - b.t) + std::abs(d.n - b.n);
        }
      return sum;
    };
    double run_plastic = 0;
    for (long s = 0; s < steps; ++s) {
      if (!shadows.empty()) {
        plastic_before.clear();
        for (std::uint32_t k = 0; k < sim.bond_count(); ++k)
          for (int end = 0; end < 2; ++end)
            plastic_before.push_back(law_type::plastic_displacement(sim.bond_point_state(k, end)));
      }
      for (shadow_record& shadow : shadows) {
        auto copy = sim;
        // A copy solved by another solve keeps the run's sweep order as it stands (its random
        // state included), so that compare.solve with the run's own settings repeats the run.
        if (!shadow.solve_with) copy.set_sweep_order(shadow.order);
        if (shadow.merge_sides >= 0) copy.set_merge_sides(shadow.merge_sides != 0);
        if (shadow.park_open >= 0) {
          solver::solver_parameters sp = copy.parameters().solver;
          sp.park_open = shadow.park_open != 0;
          copy.set_solver_parameters(sp);
        }
        if (shadow.solve_with) copy.set_solver_parameters(*shadow.solve_with);
        const std::size_t events_before = copy.breakage_events().size();
        const step_report q = copy.step();
        shadow.sweeps.push_back(q.solve.iterations);
        shadow.capped += !q.solve.converged;
        shadow.solve += q.solve_seconds;
        shadow.unlocks += q.fragments.unlocks;
        shadow.resolves += q.fragments.resolves;
        const auto events = copy.breakage_events().subspan(events_before);
        shadow.step_events.assign(events.begin(), events.end());
        shadow.broken += static_cast<long>(events.size());
        shadow.plastic += plastic_increment(copy);
        for (const breakage_event& e : events) shadow.tensile += e.mode == breakage_mode::tension;
      }
      const std::size_t run_events_before = sim.breakage_events().size();
      std::size_t exported = 0;
      std::vector<std::uint32_t> exported_rows;
      const bool exporting = !export_dir.empty() && s % export_every == 0;
      const std::string stem = export_dir + "/step_" + std::to_string(sim.step_count());
      if (exporting) {
        sim.contact_solver().on_problem = [&exported, &exported_rows, stem](const solver::step_problem& p) {
          if (exported++ > 0) return;  // a re-solve of the same step
          io::write_fc2d(stem + ".dat", p.problem);
          io::write_impulses(stem + ".start.txt", p.start);
          exported_rows = p.row;
        };
      }
      const std::uint64_t step_number = sim.step_count();
      const step_report r = sim.step();
      if (exporting) {
        sim.contact_solver().on_problem = nullptr;
        // The impulses the step's solve ended with, in the problem's contact order (the rows
        // after the step are the solve's own: no reduction without bonds).
        if (exported == 1 && r.fragments.reduced_points == 0) {
          std::vector<laws::impulse2> final_impulses;
          for (const std::uint32_t row : exported_rows)
            final_impulses.push_back({sim.contacts()[row].r_t, sim.contacts()[row].r_n});
          io::write_impulses(stem + ".final.txt", final_impulses);
        }
        export_index += std::to_string(step_number) + "," + std::to_string(r.solve.active_points) + "," +
                        std::to_string(r.solve.iterations) + "," + (r.solve.converged ? "1" : "0") + "\n";
        io::write_file_atomically(export_dir + "/index.csv",
                                  "step,contacts,sweeps,converged\n" + export_index);
      }
      if (r.broken_points > 0) sample.particles.update(sim);
      {
        // The copies' breakage against the run's, point by point: the same bond and the same point
        // (its position at the intermediate configuration, computed from the same state in both).
        const auto run_events = sim.breakage_events().subspan(run_events_before);
        if (!shadows.empty()) run_plastic += plastic_increment(sim);
        for (shadow_record& shadow : shadows)
          for (const breakage_event& e : shadow.step_events)
            shadow.shared += std::any_of(run_events.begin(), run_events.end(), [&](const breakage_event& f) {
              return f.bond == e.bond && f.position.x() == e.position.x() && f.position.y() == e.position.y();
            });
      }
      {
        // Bulk measures of the charge (file comment): kinetic energy, the drum's work, and the
        // angle of the centre of mass about the drum's axis (the origin), from straight below.
        kinetic_sum += sim.kinetic_energy();
        drum_work += r.wall_work;
        double m = 0, mx = 0, my = 0;
        for (body::body_index b = 0; b < sim.bodies().size(); ++b) {
          if (!sim.bodies().is_dynamic(b)) continue;
          m += sim.bodies().mass(b);
          mx += sim.bodies().mass(b) * sim.bodies().position(b).x();
          my += sim.bodies().mass(b) * sim.bodies().position(b).y();
        }
        if (m > 0) com_angle_sum += std::atan2(mx / m, -my / m) * 180 / 3.14159265358979323846;
      }
      if (sticking_steps > 0) clusters.record(sim, sample.balls, sticking_steps);
      solve += r.solve_seconds;
      detection += r.detection_seconds;
      prepare += r.prepare_seconds;
      check += r.fragments.check_seconds;
      reduce += r.fragments.reduce_seconds;
      sweeps += r.solve.iterations;
      {
        // Sweep-equivalents: the sweeps plus the focused passes' visits over the points swept. With
        // rigid fragments the passes sweep the reduced problem (its points less the parked ones),
        // not the cell-level points of the step.
        const double in_sweep = r.fragments.reduced_points > 0
                                    ? static_cast<double>(r.fragments.reduced_points)
                                    : static_cast<double>(r.solve.active_points);
        const double swept = std::max(1.0, in_sweep - r.solve.parked_points);
        const double equivalents = r.solve.iterations + static_cast<double>(r.solve.focus_visits) / swept;
        focus_visits += static_cast<double>(r.solve.focus_visits);
        extrapolations += r.solve.focus_extrapolations;
        per_step_equivalents.push_back(equivalents);
      }
      subspace += r.solve.subspace_solves;
      per_step.push_back(r.solve.iterations);
      if ((s + 1) % 5000 == 0) {
        std::fprintf(stderr, "step %ld of %ld, t = %.4f s\n", s + 1, steps, sim.time());
        std::fflush(stderr);
      }
      capped += !r.solve.converged;
      if (!r.solve.converged) {
        capped_mean.push_back(r.solve.mean_change / c.numerics.tolerance);
        capped_max.push_back(r.solve.max_change / c.numerics.tolerance);
      }
      unlocks += r.fragments.unlocks;
      reduced_points += r.fragments.reduced_points;
      glued_points += r.fragments.reduced_glued_points;
      locked += r.fragments.locked;
      locked_cells += r.fragments.locked_cells;
      merged_sides += r.fragments.merged_sides;
      merged_points += r.fragments.merged_points;
      points += r.solve.active_points;
      parked += r.solve.parked_points;
      released += r.solve.released_points;
      resolves += r.fragments.resolves;
      checks += r.fragments.checks;
    }
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    const std::size_t run_broken = sim.breakage_events().size() - events_at_start;
    const auto per = [&](double x) { return x / static_cast<double>(steps); };
    std::printf(
        "per step: wall %.5f s, solve %.5f s (reduction %.5f, checks %.5f), detection %.5f s, prepare %.5f "
        "s; "
        "sweeps %.1f, subspace solves %.2f, steps at the cap %ld of %ld; unlocks %ld, re-solves %ld; %.2f us "
        "per check; "
        "%zu breakage events\n",
        per(wall), per(solve), per(reduce), per(check), per(detection), per(prepare),
        per(static_cast<double>(sweeps)), per(static_cast<double>(subspace)), capped, steps, unlocks,
        resolves, checks > 0 ? 1e6 * check / static_cast<double>(checks) : 0.0, sim.breakage_events().size());
    if (!save_path.empty()) {
      io::checkpoint_writer out(fingerprint);
      out.io(std::uint64_t{sizeof(solver::solver_parameters)});
      out.io(sim.parameters().solver);
      out.io(sim);
      out.io(sample.particles);
      out.io(sample.balls);
      io::write_file_atomically(save_path, [&](std::ostream& os) { out.finish(os); });
      std::printf("state at t = %.4f s written to %s\n", sim.time(), save_path.c_str());
    }
    std::printf(
        "points per step: %.0f, of them in the reduced sweep (rigid fragments) %.0f, after %.0f merged sides "
        "took out %.0f; open points parked out of the sweep %.0f, released into it %.2f\n",
        per(points), per(reduced_points), per(merged_sides), per(merged_points), per(parked), per(released));
    std::printf(
        "charge over the run: kinetic energy %.6g J/m (mean of the steps), drum power %.6g W/m, centre of "
        "mass at %.3f degrees from straight below the axis\n",
        per(kinetic_sum), drum_work / (static_cast<double>(steps) * sim.parameters().time_step),
        per(com_angle_sum));
    if (focus_visits > 0) {
      std::vector<double> e = per_step_equivalents;
      std::sort(e.begin(), e.end());
      const auto at = [&](double q) {
        return e[std::min(e.size() - 1, static_cast<std::size_t>(q * e.size()))];
      };
      double mean = 0;
      for (const double x : e) mean += x / static_cast<double>(e.size());
      std::printf(
          "focused passes: %.0f visits per step; sweep-equivalents per step (sweeps plus the passes' visits "
          "over the points swept): mean %.1f, median %.1f, 99th percentile %.1f; chains extrapolated %.1f\n",
          per(focus_visits), mean, at(0.5), at(0.99), per(extrapolations));
    }
    if (locked > 0)
      std::printf(
          "rigid fragments per step: %.1f locked with %.0f cells; bonded points in the reduced sweep (cells "
          "of "
          "unlocked fragments and released regions) %.1f\n",
          per(locked), per(locked_cells), per(glued_points));
    if (sim.sweep_order().parallel()) {
      const auto& tuner = sim.sweep_order().thread_choice();
      std::printf(
          "partitioned sweep: %llu of %llu segments on more than one thread; %.1f ns per visit on one "
          "thread, %.1f on more (moving averages)\n",
          static_cast<unsigned long long>(tuner.parallel_segments()),
          static_cast<unsigned long long>(tuner.segments()), 1e9 * tuner.seconds_per_visit_one(),
          1e9 * tuner.seconds_per_visit_many());
    }
    if (sticking_steps > 0) clusters.print(sticking_steps);
    std::sort(per_step.begin(), per_step.end());
    const auto quantile = [&](double q) {
      return per_step[std::min(per_step.size() - 1,
                               static_cast<std::size_t>(q * static_cast<double>(per_step.size())))];
    };
    std::printf("sweeps per step: median %d, 90th percentile %d, 99th percentile %d, largest %d\n",
                quantile(0.5), quantile(0.9), quantile(0.99), per_step.back());
    if (!capped_mean.empty()) {
      const double max_bound = sim.parameters().solver.max_factor;
      const auto above = [](const std::vector<double>& v, double bound) {
        return std::count_if(v.begin(), v.end(), [&](double x) { return x >= bound; });
      };
      const auto median = [](std::vector<double> v) {
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        return v[v.size() / 2];
      };
      std::printf(
          "at the cap (%zu steps): e_mean above the tolerance in %ld, e_max above its bound in %ld; medians "
          "e_mean %.3g and e_max %.3g times the tolerance\n",
          capped_mean.size(), static_cast<long>(above(capped_mean, 1.0)),
          static_cast<long>(above(capped_max, max_bound)), median(capped_mean), median(capped_max));
    }
    for (std::size_t k = 0; k < shadows.size(); ++k) {
      std::vector<int>& v = shadows[k].sweeps;
      double mean = 0;
      for (const int x : v) mean += x;
      mean /= static_cast<double>(v.size());
      std::sort(v.begin(), v.end());
      const auto q = [&](double f) {
        return v[std::min(v.size() - 1, static_cast<std::size_t>(f * static_cast<double>(v.size())))];
      };
      std::printf(
          "same states, order %s: sweeps per step mean %.1f, median %d, 99th percentile %d; steps at the cap "
          "%ld of "
          "%zu; solve %.5f s per step\n",
          compared[k].c_str(), mean, q(0.5), q(0.99), shadows[k].capped, v.size(),
          shadows[k].solve / static_cast<double>(v.size()));
      const shadow_record& sh = shadows[k];
      std::printf(
          "same states, %s: broken points %ld (tension share %.3f), of them broken by the run in the same "
          "step %ld; the run broke %zu; unlocks %ld, re-solves %ld; plastic increments %.6g m, the run's "
          "%.6g m\n",
          compared[k].c_str(), sh.broken, sh.broken > 0 ? static_cast<double>(sh.tensile) / sh.broken : 0.0,
          sh.shared, run_broken, sh.unlocks, sh.resolves, sh.plastic, run_plastic);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdbcm_mill_steps: %s\n", e.what());
    return 2;
  }
  return 0;
}

// Whole steps of a mill preset, timed by stage: the measuring program of docs/performance.md,
// "Rigid fragments". Builds and settles the preset's sample, starts the drum, then runs STEPS steps
// at tolerance 1e-4 and a 1000-sweep cap, and prints per step the averages of the step_report
// counters (wall, solve, reduction, internal checks, detection, prepare; sweeps, unlocks, re-solves).
//
//   cdbcm_mill_steps PRESET cells|rigid STEPS [D_CELL]
//
// D_CELL (m) overrides material.d_cell, e.g. 0.002 for one cell per pentagon (no bonds).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "cdbcm/mill/mill_config.hpp"
#include "cdbcm/mill/sample_builder.hpp"

int main(int argc, char** argv) {
  using namespace cdbcm;
  if (argc < 4 || argc > 5) {
    std::fprintf(stderr, "usage: cdbcm_mill_steps PRESET cells|rigid STEPS [D_CELL]\n");
    return 2;
  }
  try {
    mill::mill_config c = mill::preset(argv[1]);
    c.numerics.tolerance = 1e-4;
    c.numerics.max_iterations = 1000;
    c.numerics.fragments = argv[2];
    const long steps = std::atol(argv[3]);
    if (steps <= 0) throw input_error("STEPS", std::string("must be a positive integer, got ") + argv[3]);
    if (argc == 5) c.material.d_cell = std::atof(argv[4]);
    c.validate();
    using clock = std::chrono::steady_clock;
    const auto t_build = clock::now();
    auto sample = mill::build_sample(c);
    auto& sim = sample.sim;
    std::printf("%s, fragments %s: %zu bodies, %zu bonds, built and settled in %.1f s\n", argv[1], argv[2],
                sim.bodies().size(), sim.bond_count(),
                std::chrono::duration<double>(clock::now() - t_build).count());
    std::fflush(stdout);
    double solve = 0, detection = 0, prepare = 0, check = 0, reduce = 0;
    long sweeps = 0, unlocks = 0, resolves = 0, checks = 0, capped = 0;
    const auto t0 = clock::now();
    for (long s = 0; s < steps; ++s) {
      const step_report r = sim.step();
      if (r.broken_points > 0) sample.particles.update(sim);
      solve += r.solve_seconds;
      detection += r.detection_seconds;
      prepare += r.prepare_seconds;
      check += r.fragments.check_seconds;
      reduce += r.fragments.reduce_seconds;
      sweeps += r.solve.iterations;
      capped += !r.solve.converged;
      unlocks += r.fragments.unlocks;
      resolves += r.fragments.resolves;
      checks += r.fragments.checks;
    }
    const double wall = std::chrono::duration<double>(clock::now() - t0).count();
    const auto per = [&](double x) { return x / static_cast<double>(steps); };
    std::printf(
        "per step: wall %.5f s, solve %.5f s (reduction %.5f, checks %.5f), detection %.5f s, prepare %.5f "
        "s; "
        "sweeps %.1f, steps at the cap %ld of %ld; unlocks %ld, re-solves %ld; %.2f us per check; "
        "%zu breakage events\n",
        per(wall), per(solve), per(reduce), per(check), per(detection), per(prepare),
        per(static_cast<double>(sweeps)), capped, steps, unlocks, resolves,
        checks > 0 ? 1e6 * check / static_cast<double>(checks) : 0.0, sim.breakage_events().size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdbcm_mill_steps: %s\n", e.what());
    return 2;
  }
  return 0;
}

// Delassus-level NLGS on the FC2D suite (Siconos' 2D test problems, tests/data/fc2d):
//  - BM_fc2d_solve/<file>/<order>: one full solve from zero impulses to natural-map error
//    1e-5, with the solver-quality counters (sweeps, error, contacts, converged);
//  - BM_fc2d_sweep/<order>/<update>: one sweep over the 2020-contact granular problem,
//    reported as ns of thread CPU time per contact visit ("ns_per_contact_iteration"; CPU
//    rather than wall time, so that a loaded shared machine does not inflate it).
#include <benchmark/benchmark.h>
#include <time.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cdbcm/io/fc2d_reader.hpp"
#include "cdbcm/solver/delassus_nlgs.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"

namespace {

namespace solver = cdbcm::solver;

std::filesystem::path data_dir() {
#ifdef CDBCM_SOURCE_DIR
  return std::filesystem::path(CDBCM_SOURCE_DIR) / "tests" / "data" / "fc2d";
#else
  // benchmarks/solver/<this file> -> repository root
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "tests" / "data" /
         "fc2d";
#endif
}

const char* const suite[] = {
    "FC2D_SliderCrankLagrangian00000",     "FC2D_SliderCrankLagrangian00001",
    "FrictionContactProblem00031",         "FrictionContactProblem00071",
    "FrictionContactProblem00374",         "FrictionContactProblem00394",
    "fc2d_granularflowonwall_00667_00000", "fc2d_granularflowonwall_02020_00213",
};

double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

template <class Order>
void solve_file(benchmark::State& state, const std::string& name) {
  const auto file = cdbcm::io::read_fc2d(data_dir() / (name + ".dat"));
  solver::delassus_nlgs<Order> nlgs(file.problem);
  solver::delassus_nlgs_result result;
  for (auto _ : state) {
    result = nlgs.solve();
    benchmark::DoNotOptimize(result.r.data());
  }
  state.counters["iterations"] = result.iterations;
  state.counters["error"] = result.error;
  state.counters["contacts"] = static_cast<double>(file.problem.contacts());
  state.counters["converged"] = result.converged ? 1 : 0;
}

template <class Order>
void one_sweep(benchmark::State& state, solver::velocity_update update) {
  const auto file = cdbcm::io::read_fc2d(data_dir() / "fc2d_granularflowonwall_02020_00213.dat");
  solver::delassus_nlgs_options options;
  options.update = update;
  solver::delassus_nlgs<Order> nlgs(file.problem, options);
  nlgs.reset();
  for (int k = 0; k < 200; ++k)
    nlgs.sweep();  // past the transient: the mix of open and closed contacts settles
  const double start = thread_cpu_ns();
  for (auto _ : state) {
    nlgs.sweep();
    benchmark::DoNotOptimize(nlgs.impulses().data());
  }
  const double ns = thread_cpu_ns() - start;
  const double visits =
      static_cast<double>(state.iterations()) * static_cast<double>(file.problem.contacts());
  state.counters["ns_per_contact_iteration"] = ns / visits;
  state.counters["contacts"] = static_cast<double>(file.problem.contacts());
}

[[maybe_unused]] const bool registered = [] {
  for (const char* name : suite) {
    const std::string n = name;
    benchmark::RegisterBenchmark(("BM_fc2d_solve/" + n + "/shuffled").c_str(), [n](benchmark::State& s) {
      solve_file<solver::sweep::shuffled>(s, n);
    })->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_fc2d_solve/" + n + "/forward").c_str(), [n](benchmark::State& s) {
      solve_file<solver::sweep::forward>(s, n);
    })->Unit(benchmark::kMicrosecond);
  }
  using solver::velocity_update;
  benchmark::RegisterBenchmark("BM_fc2d_sweep/shuffled/incremental", [](benchmark::State& s) {
    one_sweep<solver::sweep::shuffled>(s, velocity_update::incremental);
  });
  benchmark::RegisterBenchmark("BM_fc2d_sweep/shuffled/row_recompute", [](benchmark::State& s) {
    one_sweep<solver::sweep::shuffled>(s, velocity_update::row_recompute);
  });
  benchmark::RegisterBenchmark("BM_fc2d_sweep/forward/incremental", [](benchmark::State& s) {
    one_sweep<solver::sweep::forward>(s, velocity_update::incremental);
  });
  benchmark::RegisterBenchmark("BM_fc2d_sweep/forward/row_recompute", [](benchmark::State& s) {
    one_sweep<solver::sweep::forward>(s, velocity_update::row_recompute);
  });
  benchmark::RegisterBenchmark("BM_fc2d_sweep/alternating/incremental", [](benchmark::State& s) {
    one_sweep<solver::sweep::alternating>(s, velocity_update::incremental);
  });
  return true;
}();

}  // namespace

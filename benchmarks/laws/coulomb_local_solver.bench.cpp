// Cost of one exact 2x2 Signorini-Coulomb local solve, over a fixed set of random problems
// mixing open, sticking and sliding cases.
#include "cdbcm/laws/coulomb_local_solver.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <numeric>
#include <vector>

#include "cdbcm/random.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"
#include "cdbcm/solver/sweep/shuffled_per_step.hpp"

namespace {
struct problem {
  double w_tt, w_tn, w_nn, b_t, b_n, mu;
};

// n random problems, mu = 0.4: W diagonal in [0.5, 2], W_tn in [-0.3, 0.3], b_t in [-1, 1] and
// b_n in [-1, 0.3], so that about a fifth are open and the rest stick or slide.
std::vector<problem> random_problems(std::size_t n) {
  cdbcm::rng g(1);
  std::vector<problem> problems(n);
  for (auto& p : problems) {
    p.w_tt = g.uniform(0.5, 2);
    p.w_nn = g.uniform(0.5, 2);
    p.w_tn = g.uniform(-0.3, 0.3);
    p.b_t = g.uniform(-1, 1);
    p.b_n = g.uniform(-1, 0.3);
    p.mu = 0.4;
  }
  return problems;
}

void BM_coulomb_local_solve(benchmark::State& state) {
  const std::vector<problem> problems = random_problems(1024);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& p = problems[k++ & 1023];
    auto s = cdbcm::laws::solve_coulomb_local(p.w_tt, p.w_tn, p.w_nn, p.b_t, p.b_n, p.mu);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_coulomb_local_solve);
}  // namespace

// The same solves visited in the order of a sweep: BM_coulomb_local_solve_order/<mode> runs sweeps
// over 2000 problems of random_problems, mode 0 in a fresh shuffled permutation before every sweep
// (sweep::shuffled), 1 in one permutation kept (sweep::shuffled_per_step), 2 in storage order. The data and
// the memory touched are the same in the three modes; only the sequence of the solve's branch outcomes
// differs between sweeps, so the difference between modes 0 and 1 is what the branch predictor cannot learn
// from a fresh order (docs/performance.md, "Sweep orders"). Each solve feeds the next through b_t, as in a
// sweep where points share bodies. Counter ns_per_visit excludes the arrange() calls (counted in
// ns_arrange_per_visit).
namespace {
void BM_coulomb_local_solve_order(benchmark::State& state) {
  const int n = 2000;
  const std::vector<problem> problems = random_problems(n);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  cdbcm::solver::sweep::shuffled fresh;
  cdbcm::solver::sweep::shuffled_per_step kept;
  fresh.begin_step(1);
  kept.begin_step(1);
  const auto mode = state.range(0);
  double feed = 0, arrange = 0, total = 0;
  int sweep = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    if (mode == 0) fresh.arrange(order, sweep);
    if (mode == 1) kept.arrange(order, sweep);
    const auto t1 = std::chrono::steady_clock::now();
    for (const std::uint32_t i : order) {
      const problem& p = problems[i];
      const auto s =
          cdbcm::laws::solve_coulomb_local(p.w_tt, p.w_tn, p.w_nn, p.b_t + 1e-9 * feed, p.b_n, p.mu);
      feed += 1e-12 * s.r.t + static_cast<int>(s.status);
    }
    const auto t2 = std::chrono::steady_clock::now();
    arrange += std::chrono::duration<double>(t1 - t0).count();
    total += std::chrono::duration<double>(t2 - t0).count();
    ++sweep;
  }
  benchmark::DoNotOptimize(feed);
  const double visits = static_cast<double>(state.iterations()) * n;
  state.counters["ns_per_visit"] = 1e9 * (total - arrange) / visits;
  state.counters["ns_arrange_per_visit"] = 1e9 * arrange / visits;
  state.SetLabel(mode == 0   ? "fresh permutation every sweep"
                 : mode == 1 ? "one permutation kept"
                             : "storage order");
}
BENCHMARK(BM_coulomb_local_solve_order)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
}  // namespace

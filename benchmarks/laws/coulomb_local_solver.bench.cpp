// Cost of one exact 2x2 Signorini-Coulomb local solve, over a fixed set of random problems
// mixing open, sticking and sliding cases.
#include "cdbcm/laws/coulomb_local_solver.hpp"

#include <benchmark/benchmark.h>

#include <vector>

#include "cdbcm/random.hpp"

namespace {
struct problem {
  double w_tt, w_tn, w_nn, b_t, b_n, mu;
};

void BM_coulomb_local_solve(benchmark::State& state) {
  cdbcm::rng g(1);
  std::vector<problem> problems(1024);
  for (auto& p : problems) {
    p.w_tt = g.uniform(0.5, 2);
    p.w_nn = g.uniform(0.5, 2);
    p.w_tn = g.uniform(-0.3, 0.3);
    p.b_t = g.uniform(-1, 1);
    p.b_n = g.uniform(-1, 0.3);
    p.mu = 0.4;
  }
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

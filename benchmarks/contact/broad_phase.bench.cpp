// Broad-phase rebuild cost against the number of bodies, on a mill-like scene: polydisperse cells
// (R 0.3-0.5 mm) on a jittered lattice at ~0.7 area fraction and 1% balls of R = 7.5 mm (20x larger),
// search distance alert + skin = 50 + 200 um. Also the Verlet update that only checks displacements.
#include "cdbcm/contact/broad_phase.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "cdbcm/random.hpp"

namespace {

using cdbcm::geometry::vec2;

struct scene {
  std::vector<vec2> centres;
  std::vector<double> radii;
};

scene mill_like(std::size_t n) {
  cdbcm::rng g(n);
  scene s;
  const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double spacing = 0.85e-3;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k % side) * spacing + g.uniform(-1e-4, 1e-4);
    const double y = static_cast<double>(k / side) * spacing + g.uniform(-1e-4, 1e-4);
    s.centres.emplace_back(x, y);
    s.radii.push_back(g.uniform(0.3e-3, 0.5e-3));
  }
  for (std::size_t k = 0; k < n / 100; ++k) s.radii[g.below(static_cast<std::uint32_t>(n))] = 7.5e-3;
  return s;
}

constexpr double search = 50e-6 + 200e-6;

void BM_broad_phase_rebuild(benchmark::State& state) {
  const scene s = mill_like(static_cast<std::size_t>(state.range(0)));
  cdbcm::contact::broad_phase bp;
  bp.find_pairs(s.centres, s.radii, search);  // reach the buffer capacities first
  for (auto _ : state) {
    const auto& pairs = bp.find_pairs(s.centres, s.radii, search);
    benchmark::DoNotOptimize(pairs.data());
  }
  state.counters["pairs"] = static_cast<double>(bp.pairs().size());
  state.counters["large"] = static_cast<double>(bp.large_count());
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_broad_phase_rebuild)->RangeMultiplier(10)->Range(1000, 100000)->Complexity(benchmark::oN);

void BM_verlet_update_kept(benchmark::State& state) {
  const scene s = mill_like(static_cast<std::size_t>(state.range(0)));
  cdbcm::contact::verlet_list list(50e-6, 200e-6);
  list.update(s.centres, s.radii);
  for (auto _ : state) benchmark::DoNotOptimize(list.update(s.centres, s.radii));
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_verlet_update_kept)->RangeMultiplier(10)->Range(1000, 100000)->Complexity(benchmark::oN);

}  // namespace

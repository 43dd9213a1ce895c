// Smallest enclosing circle (randomized Welzl) of n random points in a disk: expected O(n), which
// the Complexity fit shows. The copying variant includes one allocation and copy per call; the
// in-place variant keeps reshuffling one scratch buffer, which is as random a start as any.
#include "cdbcm/geometry/enclosing_circle.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cdbcm/random.hpp"

namespace {
using cdbcm::geometry::vec2;

std::vector<vec2> disk_points(std::size_t n) {
  cdbcm::rng g(4);
  std::vector<vec2> pts(n);
  for (auto& p : pts) {
    const double r = 1e-3 * std::sqrt(g.uniform()), phi = g.uniform(0, 2 * std::numbers::pi);
    p = vec2(0.1, 0.05) + r * vec2(std::cos(phi), std::sin(phi));
  }
  return pts;
}

void BM_smallest_enclosing_circle(benchmark::State& state) {
  const auto pts = disk_points(static_cast<std::size_t>(state.range(0)));
  std::uint64_t seed = 0;
  for (auto _ : state) {
    auto c = cdbcm::geometry::smallest_enclosing_circle(pts, seed++);
    benchmark::DoNotOptimize(c);
  }
  state.SetComplexityN(state.range(0));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_smallest_enclosing_circle)->Arg(16)->Arg(256)->Arg(4096)->Complexity(benchmark::oN);

void BM_smallest_enclosing_circle_in_place(benchmark::State& state) {
  const auto pts = disk_points(static_cast<std::size_t>(state.range(0)));
  auto scratch = pts;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    auto c = cdbcm::geometry::smallest_enclosing_circle_in_place(scratch, seed++);
    benchmark::DoNotOptimize(c);
  }
  state.SetComplexityN(state.range(0));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_smallest_enclosing_circle_in_place)->Arg(16)->Arg(256)->Arg(4096)->Complexity(benchmark::oN);
}  // namespace

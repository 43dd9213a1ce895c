// Cells generated per second by the tessellation generators for the paper's parents: regular
// pentagons of 2.5 mm (random orientation) at d_cell = 0.5 mm, about 15 cells each, including
// seed placement, clipping, clean-up and the validated convex_polygon of every cell; and the
// interface listing of those cells.
#include "cdbcm/tessellation/voronoi.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/tessellation/lattice.hpp"
#include "cdbcm/tessellation/shared_sides.hpp"

namespace {
std::vector<cdbcm::geometry::convex_polygon> pentagons() {
  cdbcm::rng g(1);
  std::vector<cdbcm::geometry::convex_polygon> p;
  for (int k = 0; k < 64; ++k)
    p.push_back(cdbcm::geometry::regular_polygon(5, 2.5e-3, g.uniform(0, 2 * std::numbers::pi)));
  return p;
}

template <class Generator>
void tessellate_pentagons(benchmark::State& state, const Generator& gen) {
  const auto parents = pentagons();
  std::uint64_t seed = 0;
  std::int64_t cells = 0;
  for (auto _ : state) {
    const auto c = gen.tessellate(parents[seed & 63], seed);
    ++seed;
    cells += static_cast<std::int64_t>(c.size());
    benchmark::DoNotOptimize(c.data());
  }
  state.SetItemsProcessed(cells);
  state.counters["cells_per_parent"] = static_cast<double>(cells) / static_cast<double>(state.iterations());
}

void BM_voronoi_pentagon_2_5mm(benchmark::State& state) {
  tessellate_pentagons(state, cdbcm::tessellation::voronoi{.d_cell = 5e-4, .alpha = 0.5});
}
BENCHMARK(BM_voronoi_pentagon_2_5mm);

void BM_lattice_pentagon_2_5mm(benchmark::State& state) {
  tessellate_pentagons(state, cdbcm::tessellation::lattice{.d_cell = 5e-4});
}
BENCHMARK(BM_lattice_pentagon_2_5mm);

void BM_shared_sides_pentagon_2_5mm(benchmark::State& state) {
  const auto cells = cdbcm::tessellation::voronoi{.d_cell = 5e-4, .alpha = 0.5}.tessellate(pentagons()[0], 1);
  for (auto _ : state) {
    auto s = cdbcm::tessellation::shared_sides(cells);
    benchmark::DoNotOptimize(s.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cells.size()));
}
BENCHMARK(BM_shared_sides_pentagon_2_5mm);
}  // namespace

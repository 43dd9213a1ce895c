// Cost of one half-plane clip of a 16-gon (the paper's ball shape, and the size of a Voronoi cell
// after a few cuts), through the allocation-free buffer variant and through the convex_polygon
// variant (which validates and computes mass properties of its result), over a fixed set of
// random lines that cut the polygon; and of a whole Voronoi cell of a 15-cell pentagon.
#include "cdbcm/geometry/clip.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"

namespace {
using cdbcm::geometry::vec2;

struct line {
  vec2 point, normal;
};

std::vector<line> random_lines(double radius) {
  cdbcm::rng g(1);
  std::vector<line> lines(1024);
  for (auto& l : lines) {
    const double phi = g.uniform(0, 2 * std::numbers::pi), r = radius * g.uniform(-0.9, 0.9);
    l.normal = vec2(std::cos(phi), std::sin(phi));
    l.point = r * l.normal;
  }
  return lines;
}

void BM_clip_16gon_buffer(benchmark::State& state) {
  const auto ball = cdbcm::geometry::regular_polygon(16, 1.0);
  const auto lines = random_lines(0.5);
  std::vector<vec2> out;
  out.reserve(64);
  std::size_t k = 0;
  for (auto _ : state) {
    const line& l = lines[k++ & 1023];
    const bool kept = cdbcm::geometry::clip_half_plane_into(ball.vertices(), l.point, l.normal, out);
    benchmark::DoNotOptimize(kept);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_clip_16gon_buffer);

void BM_clip_16gon_polygon(benchmark::State& state) {
  const auto ball = cdbcm::geometry::regular_polygon(16, 1.0);
  const auto lines = random_lines(0.5);
  std::size_t k = 0;
  for (auto _ : state) {
    const line& l = lines[k++ & 1023];
    auto piece = cdbcm::geometry::clip_half_plane(ball, l.point, l.normal);
    benchmark::DoNotOptimize(piece);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_clip_16gon_polygon);

// One cell of a Voronoi tessellation of a 2.5 mm pentagon into 15 cells (physics.md 5.1): 14
// successive bisector clips on ping-pong buffers.
void BM_voronoi_cell_15(benchmark::State& state) {
  cdbcm::rng g(2);
  const auto parent = cdbcm::geometry::regular_polygon(5, 2.5e-3, 0.3);
  std::vector<vec2> seeds;
  while (seeds.size() < 15) {
    const vec2 s{g.uniform(-1.25e-3, 1.25e-3), g.uniform(-1.25e-3, 1.25e-3)};
    if (parent.contains(s)) seeds.push_back(s);
  }
  const double scale = cdbcm::geometry::clip_length_scale(parent.vertices());
  std::vector<vec2> cell, next;
  cell.reserve(64);
  next.reserve(64);
  std::size_t i = 0;
  for (auto _ : state) {
    cell.assign(parent.begin(), parent.end());
    for (std::size_t j = 0; j < seeds.size(); ++j) {
      if (j == i) continue;
      cdbcm::geometry::clip_half_plane_into(cell, 0.5 * (seeds[i] + seeds[j]), seeds[j] - seeds[i], next,
                                            scale);
      std::swap(cell, next);
    }
    benchmark::DoNotOptimize(cell.data());
    i = (i + 1) % seeds.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_voronoi_cell_15);
}  // namespace

// Cost of the intersection of two convex polygons through Boost.Geometry's overlay, against the
// same result by clipping one polygon by the 16 sides of the other: a ball (16-gon) overlapping
// a pentagonal particle, over a fixed set of random relative positions.
#include "cdbcm/geometry/intersection.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/clip.hpp"
#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"

namespace {
using cdbcm::geometry::convex_polygon;
using cdbcm::geometry::vec2;

std::vector<convex_polygon> pentagons_near_ball() {
  cdbcm::rng g(3);
  std::vector<convex_polygon> out;
  for (int k = 0; k < 256; ++k) {
    const double phi = g.uniform(0, 2 * std::numbers::pi), r = g.uniform(0, 8e-3);
    out.push_back(
        cdbcm::geometry::regular_polygon(5, 2.5e-3, g.uniform(0, 7), r * vec2(std::cos(phi), std::sin(phi))));
  }
  return out;
}

void BM_intersect_boost_16gon_pentagon(benchmark::State& state) {
  const auto ball = cdbcm::geometry::regular_polygon(16, 15e-3);
  const auto pentagons = pentagons_near_ball();
  std::size_t k = 0;
  for (auto _ : state) {
    auto common = cdbcm::geometry::intersect(ball, pentagons[k++ & 255]);
    benchmark::DoNotOptimize(common);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_intersect_boost_16gon_pentagon);

void BM_intersect_by_clipping_16gon_pentagon(benchmark::State& state) {
  const auto ball = cdbcm::geometry::regular_polygon(16, 15e-3);
  const auto pentagons = pentagons_near_ball();
  std::vector<vec2> cur, next;
  cur.reserve(64);
  next.reserve(64);
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& p = pentagons[k++ & 255];
    cur.assign(p.begin(), p.end());
    for (std::size_t e = 0; e < ball.size() && !cur.empty(); ++e) {
      cdbcm::geometry::clip_half_plane_into(cur, ball[e], ball.edge_normal(e), next);
      std::swap(cur, next);
    }
    benchmark::DoNotOptimize(cur.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_intersect_by_clipping_16gon_pentagon);
}  // namespace

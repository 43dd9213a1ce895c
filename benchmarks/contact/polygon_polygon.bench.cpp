// Cost of one polygon/polygon narrow-phase call at mill sizes (cells 0.8 mm, balls 15 mm, alert
// 50 um), over fixed sets of random pairs: touching pentagons, a pentagon touching a 16-gon ball,
// and pentagons that are Verlet neighbours but apart (the early SAT exit).
#include "cdbcm/contact/polygon_polygon.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"

namespace {

using cdbcm::geometry::vec2;

struct owned_polygon {
  std::vector<vec2> vertices, normals;
  cdbcm::contact::polygon_view view() const { return {vertices, normals}; }
};

owned_polygon make(int sides, double diameter, double angle, const vec2& center) {
  const auto p = cdbcm::geometry::regular_polygon(sides, diameter, angle, center);
  owned_polygon out{{p.vertices().begin(), p.vertices().end()}, std::vector<vec2>(p.size())};
  cdbcm::contact::compute_edge_normals(out.vertices, out.normals);
  return out;
}

constexpr double alert = 50e-6;

/// 256 pairs (a fixed sides_a-gon at the origin, a sides_b-gon around it) whose manifold count is
/// non-zero when `touching`, zero otherwise.
std::vector<std::pair<owned_polygon, owned_polygon>> pairs(int sides_a, double d_a, int sides_b, double d_b,
                                                           bool touching) {
  cdbcm::rng g(17);
  std::vector<std::pair<owned_polygon, owned_polygon>> out;
  while (out.size() < 256) {
    const double dir = g.uniform(0, 2 * std::numbers::pi);
    const double reach = 0.5 * (d_a + d_b) * g.uniform(0.75, 1.05);
    auto a = make(sides_a, d_a, g.uniform(0, 7), {0, 0});
    auto b = make(sides_b, d_b, g.uniform(0, 7), reach * vec2(std::cos(dir), std::sin(dir)));
    const auto m = cdbcm::contact::collide_polygons(a.view(), b.view(), alert);
    if ((m.count > 0) == touching && (touching || m.count == 0)) out.emplace_back(std::move(a), std::move(b));
  }
  return out;
}

void run(benchmark::State& state, const std::vector<std::pair<owned_polygon, owned_polygon>>& set) {
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& [a, b] = set[k++ & 255];
    auto m = cdbcm::contact::collide_polygons(a.view(), b.view(), alert);
    benchmark::DoNotOptimize(m);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_collide_pentagon_pentagon_touching(benchmark::State& state) {
  run(state, pairs(5, 0.8e-3, 5, 0.8e-3, true));
}
BENCHMARK(BM_collide_pentagon_pentagon_touching);

void BM_collide_pentagon_16gon_touching(benchmark::State& state) {
  run(state, pairs(5, 0.8e-3, 16, 15e-3, true));
}
BENCHMARK(BM_collide_pentagon_16gon_touching);

void BM_collide_pentagon_pentagon_apart(benchmark::State& state) {
  run(state, pairs(5, 0.8e-3, 5, 0.8e-3, false));
}
BENCHMARK(BM_collide_pentagon_pentagon_apart);

}  // namespace

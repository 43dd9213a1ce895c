#include "cdbcm/contact/broad_phase.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "cdbcm/random.hpp"

using cdbcm::contact::body_pair;
using cdbcm::contact::broad_phase;
using cdbcm::contact::verlet_list;
using cdbcm::geometry::vec2;

// Counts every allocation of this test binary, to check that rebuilds reuse their buffers.
namespace {
std::size_t allocations = 0;
}
void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace {

struct scene {
  std::vector<vec2> centres;
  std::vector<double> radii;
};

/// n bodies in a square box at about `fill` area fraction, radii uniform in [0.5, 1.5] r0 (r0 = 1 m),
/// and `large` bodies 20 times the mean radius.
scene random_scene(cdbcm::rng& g, std::size_t n, std::size_t large, double fill = 0.5) {
  scene s;
  const double area = static_cast<double>(n) * 3.14159 * 1.08 / fill + static_cast<double>(large) * 1256;
  const double side = std::sqrt(area);
  for (std::size_t k = 0; k < n + large; ++k) {
    s.centres.push_back(vec2{g.uniform(-side / 2, side / 2), g.uniform(0, side)});
    s.radii.push_back(g.uniform(0.5, 1.5));
  }
  // Scatter the large ones over the index range so that they pair with lower and higher indices.
  for (std::size_t k = 0; k < large; ++k) s.radii[g.below(static_cast<std::uint32_t>(n + large))] = 20.0;
  return s;
}

std::vector<body_pair> brute_force(const scene& s, double d) {
  std::vector<body_pair> out;
  const auto n = static_cast<std::uint32_t>(s.centres.size());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) {
      const double reach = s.radii[i] + s.radii[j] + d;
      if ((s.centres[i] - s.centres[j]).squaredNorm() < reach * reach) out.emplace_back(i, j);
    }
  return out;
}

}  // namespace

TEST_SUITE("contact/broad_phase") {
  TEST_CASE("random polydisperse scenes with 20x larger bodies: exactly the brute-force pairs, sorted") {
    cdbcm::rng g(42);
    broad_phase bp;
    for (int trial = 0; trial < 4; ++trial) {
      const scene s = random_scene(g, 1000, 10);
      for (const double d : {0.0, 0.05, 0.5, 3.0}) {
        const auto& found = bp.find_pairs(s.centres, s.radii, d);
        const auto expected = brute_force(s, d);
        CHECK(bp.large_count() >= 10);
        REQUIRE(found.size() == expected.size());
        CHECK(found == expected);
        // Not the all-pairs test in disguise: the grid tested a small fraction of the N^2/2 pairs.
        CHECK(bp.tests() < 1010 * 1009 / 20);
      }
    }
  }

  TEST_CASE("broad size distributions, dense and sparse scenes, degenerate layouts") {
    cdbcm::rng g(7);
    broad_phase bp;
    SUBCASE("log-uniform radii over three decades: half the bodies are large") {
      scene s;
      for (int k = 0; k < 800; ++k) {
        s.centres.push_back(vec2{g.uniform(0, 300), g.uniform(0, 300)});
        s.radii.push_back(std::pow(10.0, g.uniform(-1, 2)));
      }
      CHECK(bp.find_pairs(s.centres, s.radii, 0.3) == brute_force(s, 0.3));
      CHECK(bp.large_count() > 100);
    }
    SUBCASE("a few bodies spread over a huge area: the grid stays small") {
      scene s;
      for (int k = 0; k < 200; ++k) {
        s.centres.push_back(vec2{g.uniform(-1e6, 1e6), g.uniform(-1e3, 1e3)});
        s.radii.push_back(g.uniform(0.5, 1.5) * (k % 3 == 0 ? 1e3 : 1.0));
      }
      s.centres[5] = s.centres[6] + vec2(1, 0);
      CHECK(bp.find_pairs(s.centres, s.radii, 0.1) == brute_force(s, 0.1));
      CHECK(bp.cell_size() > 1e3);
    }
    SUBCASE("all bodies on one line, all at one point, zero radii") {
      scene line, point, zero;
      for (int k = 0; k < 300; ++k) {
        line.centres.emplace_back(0.7 * k, 0);
        line.radii.push_back(0.5);
        point.centres.emplace_back(1, 2);
        point.radii.push_back(k % 2 ? 0.0 : 1.0);
        zero.centres.push_back(vec2{g.uniform(0, 10), g.uniform(0, 10)});
        zero.radii.push_back(0);
      }
      CHECK(bp.find_pairs(line.centres, line.radii, 0.0) == brute_force(line, 0.0));
      CHECK(bp.pairs().size() == 299);
      CHECK(bp.find_pairs(point.centres, point.radii, 0.0) == brute_force(point, 0.0));
      CHECK(bp.find_pairs(zero.centres, zero.radii, 0.0).empty());
      CHECK(bp.find_pairs(zero.centres, zero.radii, 0.5) == brute_force(zero, 0.5));
    }
    SUBCASE("no body, one body, two bodies") {
      scene s;
      CHECK(bp.find_pairs(s.centres, s.radii, 1).empty());
      s.centres.emplace_back(0, 0);
      s.radii.push_back(1);
      CHECK(bp.find_pairs(s.centres, s.radii, 1).empty());
      s.centres.emplace_back(2.5, 0);
      s.radii.push_back(1);
      CHECK(bp.find_pairs(s.centres, s.radii, 0.4).empty());
      REQUIRE(bp.find_pairs(s.centres, s.radii, 0.6).size() == 1);
      CHECK(bp.pairs()[0] == body_pair{0, 1});
    }
  }

  TEST_CASE("the pair filter removes exactly the excluded pairs") {
    cdbcm::rng g(9);
    const scene s = random_scene(g, 600, 5);
    broad_phase bp;
    bp.set_pair_filter([](std::uint32_t i, std::uint32_t j) { return (i + j) % 3 != 0; });
    auto expected = brute_force(s, 0.2);
    std::erase_if(expected, [](const body_pair& p) { return (p.first + p.second) % 3 == 0; });
    CHECK(bp.find_pairs(s.centres, s.radii, 0.2) == expected);
  }

  TEST_CASE("no allocation once the buffers have grown: rebuilds and kept updates") {
    cdbcm::rng g(12);
    scene s = random_scene(g, 2000, 20);
    broad_phase bp;
    // Warm-up at both search distances: the larger one has more pairs, the smaller one more cells.
    bp.find_pairs(s.centres, s.radii, 0.3);
    bp.find_pairs(s.centres, s.radii, 0.2);
    verlet_list list(0.1, 0.2);
    list.update(s.centres, s.radii);
    const std::size_t before = allocations;
    bp.find_pairs(s.centres, s.radii, 0.3);
    bp.find_pairs(s.centres, s.radii, 0.2);
    CHECK_FALSE(list.update(s.centres, s.radii));
    list.request_rebuild();
    CHECK(list.update(s.centres, s.radii));
    CHECK(allocations == before);
  }

  TEST_CASE("invalid input is rejected with the field named") {
    broad_phase bp;
    std::vector<vec2> c = {{0, 0}, {1, 0}};
    std::vector<double> r = {1, 1}, r1 = {1};
    auto message = [&](auto f) {
      try {
        f();
      } catch (const cdbcm::input_error& e) {
        return std::string(e.what());
      }
      return std::string();
    };
    CHECK(message([&] { bp.find_pairs(c, r1, 0); }).find("radii") != std::string::npos);
    CHECK(message([&] { bp.find_pairs(c, r, -1); }).find("search_distance") != std::string::npos);
    r[1] = -1;
    CHECK(message([&] { bp.find_pairs(c, r, 0); }).find("radii[1]") != std::string::npos);
    r[1] = 1;
    c[0].x() = NAN;
    CHECK(message([&] { bp.find_pairs(c, r, 0); }).find("centres[0]") != std::string::npos);
    CHECK_THROWS_AS(broad_phase(cdbcm::contact::broad_phase_settings{.large_radius_factor = 0}),
                    cdbcm::input_error);
  }
}

TEST_SUITE("contact/broad_phase") {
  TEST_CASE("moves below skin/2 keep the list, a move beyond skin/2 rebuilds it") {
    cdbcm::rng g(5);
    scene s = random_scene(g, 500, 3);
    const double alert = 0.1, skin = 0.4;
    verlet_list list(alert, skin);
    CHECK(list.update(s.centres, s.radii));
    CHECK(list.rebuild_count() == 1);
    CHECK(list.pairs() == brute_force(s, alert + skin));
    const auto built = list.pairs();

    // Every body moves by 0.98 skin/2 in a random direction: kept.
    const std::vector<vec2> start = s.centres;
    for (auto& x : s.centres) {
      const double a = g.uniform(0, 6.3);
      x += 0.98 * skin / 2 * vec2(std::cos(a), std::sin(a));
    }
    CHECK_FALSE(list.update(s.centres, s.radii));
    CHECK_FALSE(list.rebuilt_last_update());
    CHECK(list.rebuild_count() == 1);
    CHECK(list.pairs() == built);

    // Displacements count from the last rebuild, not from the last update: back and forth stays.
    s.centres = start;
    CHECK_FALSE(list.update(s.centres, s.radii));

    // One body 1.02 skin/2 away from where it was at the rebuild: rebuilt.
    s.centres[17] += vec2(0, 1.02 * skin / 2);
    CHECK(list.update(s.centres, s.radii));
    CHECK(list.rebuilt_last_update());
    CHECK(list.rebuild_count() == 2);
    CHECK(list.pairs() == brute_force(s, alert + skin));
    CHECK_FALSE(list.update(s.centres, s.radii));
  }

  TEST_CASE("forced rebuilds: body count, request, distances, radius growth, pair filter, update limit") {
    cdbcm::rng g(6);
    scene s = random_scene(g, 200, 2);
    verlet_list list(0.1, 0.2);
    CHECK(list.update(s.centres, s.radii));
    CHECK_FALSE(list.update(s.centres, s.radii));
    list.request_rebuild();
    CHECK(list.update(s.centres, s.radii));

    s.centres.emplace_back(0, 0);
    s.radii.push_back(1);
    CHECK(list.update(s.centres, s.radii));
    CHECK(list.pairs() == brute_force(s, 0.3));

    CHECK_FALSE(list.update(s.centres, s.radii, 0.1, 0.2));
    CHECK(list.update(s.centres, s.radii, 0.15, 0.2));
    CHECK(list.alert_distance() == 0.15);
    CHECK(list.update(s.centres, s.radii, 0.15, 0.3));
    CHECK_FALSE(list.update(s.centres, s.radii, 0.15, 0.3));

    // Growth of a bounding radius uses up the skin like a displacement.
    s.radii[3] += 0.1;
    CHECK_FALSE(list.update(s.centres, s.radii));
    s.radii[3] += 0.06;
    CHECK(list.update(s.centres, s.radii));

    list.set_pair_filter([](std::uint32_t i, std::uint32_t) { return i != 0; });
    CHECK(list.update(s.centres, s.radii));
    CHECK(std::none_of(list.pairs().begin(), list.pairs().end(),
                       [](const body_pair& p) { return p.first == 0; }));

    list.set_max_updates_between_rebuilds(3);
    const std::size_t before = list.rebuild_count();
    for (int k = 0; k < 9; ++k) list.update(s.centres, s.radii);
    CHECK(list.rebuild_count() == before + 3);
  }

  TEST_CASE("random motion bounded by the rule: no pair within the alert distance is ever missed") {
    cdbcm::rng g(8);
    scene s = random_scene(g, 400, 4, 0.6);
    const double alert = 0.05, skin = 0.3;
    verlet_list list(alert, skin);
    std::vector<vec2> velocity(s.centres.size());
    for (auto& v : velocity) v = vec2{g.uniform(-1, 1), g.uniform(-1, 1)};
    const double dt = 0.01;  // |v| dt <= 0.014: many updates between rebuilds
    std::size_t missing = 0, checked = 0;
    for (int step = 0; step < 200; ++step) {
      for (std::size_t k = 0; k < s.centres.size(); ++k) {
        s.centres[k] += dt * velocity[k];
        velocity[k] += vec2{g.uniform(-0.3, 0.3), g.uniform(-0.3, 0.3)};
        velocity[k] = velocity[k].cwiseMax(vec2(-1, -1)).cwiseMin(vec2(1, 1));
      }
      list.update(s.centres, s.radii);
      const auto& pairs = list.pairs();
      for (const auto& p : brute_force(s, alert)) {
        ++checked;
        if (!std::binary_search(pairs.begin(), pairs.end(), p)) ++missing;
      }
    }
    CHECK(missing == 0);
    CHECK(checked > 10000);
    // The list was reused: bodies move at most 0.014 per step, skin/2 = 0.15 lasts >= 10 steps.
    CHECK(list.rebuild_count() <= 21);
    CHECK(list.rebuild_count() >= 2);
  }
}

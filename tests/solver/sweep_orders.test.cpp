#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/solver/sweep/block_shuffled.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/solver/sweep/selectable.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"
#include "cdbcm/solver/sweep/shuffled_per_step.hpp"

using namespace cdbcm::solver;

namespace {

// Inputs an order may receive: what the previous sweep left, its reverse, and any permutation
// (a caller may hand a fresh or a reshuffled index list).
std::vector<std::vector<std::uint32_t>> inputs() {
  std::vector<std::uint32_t> up(50);
  std::iota(up.begin(), up.end(), 0u);
  std::vector<std::uint32_t> down(up.rbegin(), up.rend());
  std::vector<std::uint32_t> mixed = up;
  cdbcm::rng g(3);
  for (std::size_t k = mixed.size(); k > 1; --k)
    std::swap(mixed[k - 1], mixed[g.below(static_cast<std::uint32_t>(k))]);
  return {up, down, mixed, {}, {7}};
}

bool same_elements(std::vector<std::uint32_t> a, std::vector<std::uint32_t> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

// The start of each run of consecutive ascending values in v.
std::vector<std::size_t> run_starts(const std::vector<std::uint32_t>& v) {
  std::vector<std::size_t> starts;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (k == 0 || v[k] != v[k - 1] + 1) starts.push_back(k);
  return starts;
}

}  // namespace

TEST_SUITE("solver/sweep orders") {
  TEST_CASE("forward: ascending order from any input") {
    for (auto v : inputs()) {
      sweep::forward order;
      for (int sweep = 0; sweep < 3; ++sweep) {
        order.arrange(v, sweep);
        CHECK(std::is_sorted(v.begin(), v.end()));
      }
    }
  }

  TEST_CASE("alternating: ascending on even sweeps, descending on odd ones, from any input") {
    for (const auto& input : inputs()) {
      for (const int first : {0, 1}) {
        auto v = input;
        sweep::alternating order;
        for (int sweep = first; sweep < first + 4; ++sweep) {
          CAPTURE(sweep);
          order.arrange(v, sweep);
          if (sweep % 2 == 0)
            CHECK(std::is_sorted(v.begin(), v.end()));
          else
            CHECK(std::is_sorted(v.begin(), v.end(), [](auto a, auto b) { return a > b; }));
          auto sorted = v;
          std::sort(sorted.begin(), sorted.end());
          auto expected = input;
          std::sort(expected.begin(), expected.end());
          CHECK(sorted == expected);  // a permutation of the input, nothing lost
        }
      }
    }
  }

  TEST_CASE("block_shuffled: blocks of storage order, the blocks in a new order every sweep") {
    for (const auto& input : inputs()) {
      auto v = input;
      sweep::block_shuffled order(8);
      order.begin_step(11);
      std::vector<std::vector<std::uint32_t>> seen;
      for (int sweep = 0; sweep < 4; ++sweep) {
        order.arrange(v, sweep);
        CHECK(same_elements(v, input));
        // Every block of the sorted input appears whole and ascending: the values k*8 .. k*8+7
        // (the last block shorter) are consecutive in v.
        for (std::size_t k = 0; input.size() == 50 && k < v.size(); ++k) {
          const std::uint32_t value = v[k];
          if (value % 8 != 0) {
            REQUIRE(k > 0);
            CHECK(v[k - 1] == value - 1);
          }
        }
        seen.push_back(v);
      }
      if (input.size() == 50) {
        // 7 blocks: four sweeps in the same block order would have probability (1/5040)^3.
        CHECK((seen[0] != seen[1] || seen[1] != seen[2] || seen[2] != seen[3]));
        CHECK(run_starts(seen[0]).size() <= 7);
      }
    }
  }

  TEST_CASE("block_shuffled: the same seed gives the same orders, another seed others") {
    std::vector<std::uint32_t> up(200);
    std::iota(up.begin(), up.end(), 0u);
    const auto orders = [&](std::uint64_t seed) {
      sweep::block_shuffled order(16);
      order.begin_step(seed);
      auto v = up;
      std::vector<std::uint32_t> all;
      for (int sweep = 0; sweep < 3; ++sweep) {
        order.arrange(v, sweep);
        all.insert(all.end(), v.begin(), v.end());
      }
      return all;
    };
    CHECK(orders(5) == orders(5));
    CHECK(orders(5) != orders(6));
  }

  TEST_CASE("block_shuffled: a block as large as the problem is the forward order") {
    auto v = inputs()[2];
    sweep::block_shuffled order(1000);
    order.begin_step(1);
    order.arrange(v, 0);
    CHECK(std::is_sorted(v.begin(), v.end()));
    order.arrange(v, 1);
    CHECK(std::is_sorted(v.begin(), v.end()));
  }

  TEST_CASE("shuffled_per_step: one permutation per solve, kept by the later sweeps") {
    std::vector<std::uint32_t> up(50);
    std::iota(up.begin(), up.end(), 0u);
    sweep::shuffled_per_step order;
    order.begin_step(9);
    auto v = up;
    order.arrange(v, 0);
    CHECK(same_elements(v, up));
    CHECK(v != up);  // a 50-point permutation equal to the identity: probability 1/50!
    const auto first = v;
    for (int sweep = 1; sweep < 4; ++sweep) {
      order.arrange(v, sweep);
      CHECK(v == first);
    }
    // A new step with the same seed and the same starting list gives the same permutation.
    order.begin_step(9);
    auto w = up;
    order.arrange(w, 0);
    CHECK(w == first);
  }

  TEST_CASE("selectable: each kind gives bitwise the permutations of the order it names") {
    std::vector<std::uint32_t> up(64);
    std::iota(up.begin(), up.end(), 0u);
    const auto run = [&](auto order) {
      auto v = up;
      std::vector<std::uint32_t> all;
      for (std::uint64_t step = 0; step < 2; ++step) {
        order.begin_step(100 + step);
        for (int sweep = 0; sweep < 3; ++sweep) {
          order.arrange(v, sweep);
          all.insert(all.end(), v.begin(), v.end());
        }
      }
      return all;
    };
    using sweep::sweep_kind;
    CHECK(run(sweep::selectable{}) == run(sweep::shuffled{}));
    CHECK(run(sweep::selectable(sweep_kind::shuffled)) == run(sweep::shuffled{}));
    CHECK(run(sweep::selectable(sweep_kind::forward)) == run(sweep::forward{}));
    CHECK(run(sweep::selectable(sweep_kind::alternating)) == run(sweep::alternating{}));
    CHECK(run(sweep::selectable(sweep_kind::block_shuffled, 4)) == run(sweep::block_shuffled(4)));
    CHECK(run(sweep::selectable(sweep_kind::shuffled_per_step)) == run(sweep::shuffled_per_step{}));
    CHECK(run(sweep::selectable(sweep_kind::block_shuffled, 4)) != run(sweep::shuffled{}));
  }

  TEST_CASE("selectable: names parse to their kinds, a wrong name is refused naming the field") {
    for (std::size_t k = 0; k < sweep::sweep_kind_names.size(); ++k) {
      const auto kind = sweep::parse_sweep_kind(sweep::sweep_kind_names[k]);
      CHECK(static_cast<std::size_t>(kind) == k);
      CHECK(sweep::to_string(kind) == sweep::sweep_kind_names[k]);
    }
    try {
      (void)sweep::parse_sweep_kind("random", "numerics.sweep");
      FAIL("no throw");
    } catch (const cdbcm::input_error& e) {
      CHECK(e.field() == "numerics.sweep");
      const std::string what = e.what();
      CHECK(what.find("\"random\"") != std::string::npos);
      CHECK(what.find("\"block_shuffled\"") != std::string::npos);
    }
  }
}

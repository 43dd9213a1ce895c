#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "cdbcm/random.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/solver/sweep/forward.hpp"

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
}

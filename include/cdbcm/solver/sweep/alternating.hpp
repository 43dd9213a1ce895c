#pragma once
// Forward on even sweeps, backward on odd ones (LMGC90's "reverse" option): a symmetric
// Gauss-Seidel that cancels the propagation bias of a fixed direction at no random cost.

#include <algorithm>

#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver::sweep {

struct alternating {
  static constexpr std::string_view name = "alternating";
  void begin_step(std::uint64_t) {}
  void arrange(std::span<std::uint32_t> indices, int sweep) {
    if (sweep % 2 == 0)
      std::sort(indices.begin(), indices.end());
    else
      std::sort(indices.begin(), indices.end(), [](auto a, auto b) { return a > b; });
  }
};

static_assert(SweepOrder<alternating>);

}  // namespace cdbcm::solver::sweep

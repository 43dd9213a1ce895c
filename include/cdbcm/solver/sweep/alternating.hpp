#pragma once
// Forward on even sweeps, backward on odd ones (LMGC90's "reverse" option): a symmetric
// Gauss-Seidel that cancels the propagation bias of a fixed direction at no random cost.

#include <algorithm>

#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver::sweep {

/// Ascending indices in even sweeps, descending in odd ones (symmetric Gauss-Seidel), which
/// halves the directional bias of a fixed order. Models SweepOrder.
struct alternating {
  /// Requirement (2) of SweepOrder.
  static constexpr std::string_view name = "alternating";
  /// Requirement (3): nothing random.
  void begin_step(std::uint64_t) {}
  /// Requirement (4): ascending in even sweeps, descending in odd ones.
  // Each sweep leaves the indices in the opposite order to the next one's: reversing is O(n),
  // where sorting again would cost O(n log n) comparisons.
  void arrange(std::span<std::uint32_t> indices, int sweep) {
    const auto descending = [](auto a, auto b) { return a > b; };
    const bool forward = sweep % 2 == 0;
    const auto wanted = [&](auto a, auto b) { return forward ? a < b : a > b; };
    if (std::is_sorted(indices.begin(), indices.end(), wanted)) return;
    if (forward ? std::is_sorted(indices.begin(), indices.end(), descending)
                : std::is_sorted(indices.begin(), indices.end()))
      std::reverse(indices.begin(), indices.end());
    else
      std::sort(indices.begin(), indices.end(), wanted);
  }
};

static_assert(SweepOrder<alternating>);

}  // namespace cdbcm::solver::sweep

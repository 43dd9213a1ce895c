#pragma once
// Contacts in storage order in every sweep: the cheapest order, and the reference for tests.

#include <algorithm>
#include <numeric>

#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver::sweep {

/// Index order in every sweep (what Siconos' NSGS does by default). Models SweepOrder.
struct forward {
  /// Requirement (2) of SweepOrder.
  static constexpr std::string_view name = "forward";
  /// Requirement (3): nothing random.
  void begin_step(std::uint64_t) {}
  /// Requirement (4): ascending indices.
  // The indices usually arrive sorted (left so by the previous sweep): checking is O(n), while
  // re-sorting a sorted array still costs O(n log n) comparisons: 9.4 us for 2020 indices, as
  // much as the rest of a Delassus sweep over the 2020-contact FC2D file.
  void arrange(std::span<std::uint32_t> indices, int) {
    if (!std::is_sorted(indices.begin(), indices.end())) std::sort(indices.begin(), indices.end());
  }
};

static_assert(SweepOrder<forward>);

}  // namespace cdbcm::solver::sweep

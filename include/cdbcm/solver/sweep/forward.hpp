#pragma once
// Contacts in storage order in every sweep: the cheapest order, and the reference for tests.

#include <algorithm>
#include <numeric>

#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver::sweep {

struct forward {
  static constexpr std::string_view name = "forward";
  void begin_step(std::uint64_t) {}
  void arrange(std::span<std::uint32_t> indices, int) { std::sort(indices.begin(), indices.end()); }
};

static_assert(SweepOrder<forward>);

}  // namespace cdbcm::solver::sweep

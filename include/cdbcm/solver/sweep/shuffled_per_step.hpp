#pragma once
// One seeded random permutation per time step, kept for all the sweeps of that step: no
// directional bias across steps, and the sweeps after the first revisit the points in the same
// order, which Acary, Bremond and Huber's benchmark of frictional-contact solvers (INRIA RR-9118)
// finds converges better on rigid granular sets than a fresh shuffle every sweep.

#include <cstdint>

#include "cdbcm/random.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver::sweep {

/// A fresh seeded random permutation at the first sweep of each solve, the same order for the
/// others (models SweepOrder).
struct shuffled_per_step {
  /// Requirement (2) of SweepOrder.
  static constexpr std::string_view name = "shuffled_per_step";

  /// Requirement (3): the step's permutation comes from this seed.
  void begin_step(std::uint64_t seed) { generator_.reseed(seed); }

  /// Requirement (4): a Fisher-Yates shuffle at sweep 0; later sweeps keep the order, which the
  /// solver leaves in `indices` between sweeps.
  void arrange(std::span<std::uint32_t> indices, int sweep) {
    if (sweep != 0) return;
    for (std::size_t k = indices.size(); k > 1; --k) {
      const std::uint32_t j = generator_.below(static_cast<std::uint32_t>(k));
      std::swap(indices[k - 1], indices[j]);
    }
  }

 private:
  rng generator_{0};
};

static_assert(SweepOrder<shuffled_per_step>);

}  // namespace cdbcm::solver::sweep

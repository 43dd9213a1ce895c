#pragma once
// One seeded random permutation per time step, kept for all the sweeps of that step: no
// directional bias across steps, and the sweeps after the first revisit the points in the same
// order, which Acary, Bremond and Huber's benchmark of frictional-contact solvers (INRIA RR-9118)
// finds converges better on rigid granular sets than a fresh shuffle every sweep.

#include <cstdint>

#include "cdbcm/solver/sweep/concepts.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"

namespace cdbcm::solver::sweep {

/// A fresh seeded random permutation at the first sweep of each solve, the same order for the
/// others (models SweepOrder): `shuffled`'s permutation of the first sweep, kept.
struct shuffled_per_step {
  /// Requirement (2) of SweepOrder.
  static constexpr std::string_view name = "shuffled_per_step";

  /// Requirement (3): the step's permutation comes from this seed.
  void begin_step(std::uint64_t seed) { first_.begin_step(seed); }

  /// Requirement (4): shuffled's Fisher-Yates shuffle at sweep 0; later sweeps keep the order,
  /// which the solver leaves in `indices` between sweeps.
  void arrange(std::span<std::uint32_t> indices, int sweep) {
    if (sweep == 0) first_.arrange(indices, 0);
  }

 private:
  shuffled first_;
};

static_assert(SweepOrder<shuffled_per_step>);

}  // namespace cdbcm::solver::sweep

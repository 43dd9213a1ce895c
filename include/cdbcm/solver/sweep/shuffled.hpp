#pragma once
// A fresh seeded random permutation before every sweep (Siconos' shuffle-each-loop, LMGC90's
// scramble): the paper-reproducing default, free of any directional bias.

#include "cdbcm/random.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver::sweep {

/// A fresh seeded random permutation before every sweep, the default (models SweepOrder).
struct shuffled {
  /// Requirement (2) of SweepOrder.
  static constexpr std::string_view name = "shuffled";

  /// Requirement (3): the step's permutations all come from this seed.
  void begin_step(std::uint64_t seed) { generator_.reseed(seed); }

  /// Requirement (4): a Fisher-Yates shuffle of indices.
  void arrange(std::span<std::uint32_t> indices, int) {
    // Fisher-Yates with our own bounded generator, identical on every platform.
    for (std::size_t k = indices.size(); k > 1; --k) {
      const std::uint32_t j = generator_.below(static_cast<std::uint32_t>(k));
      std::swap(indices[k - 1], indices[j]);
    }
  }

 private:
  rng generator_{0};
};

static_assert(SweepOrder<shuffled>);

}  // namespace cdbcm::solver::sweep

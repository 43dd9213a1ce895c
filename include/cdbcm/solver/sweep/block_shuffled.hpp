#pragma once
// Blocks of consecutive points in storage order, the blocks in a fresh seeded random order before
// every sweep: the shuffled default's freedom from directional bias at the scale of the bed, with
// the memory access of the storage order inside each block (the rows of a block are contiguous,
// and so, mostly, are their bodies, since detection stores a body's points together).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "cdbcm/random.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver::sweep {

/// Consecutive runs of `block` points in storage order, the runs shuffled afresh every sweep
/// (models SweepOrder). block = 1 is a full shuffle of the points (not the same permutations as
/// `shuffled`), block >= the number of points is the forward order.
class block_shuffled {
 public:
  /// Requirement (2) of SweepOrder.
  static constexpr std::string_view name = "block_shuffled";
  /// Points per block of the default: 16 consecutive rows are a few kB, enough for the prefetcher
  /// to stream them, and 1/16 of the draws of a full shuffle. On the 1e5-cell packing it keeps most
  /// of the storage order's locality (docs/performance.md, "Sweep orders"); larger blocks tend to
  /// the forward order.
  static constexpr std::uint32_t default_block = 16;

  /// Blocks of default_block points.
  block_shuffled() = default;
  /// Blocks of `block` points (>= 1; 0 is taken as 1).
  explicit block_shuffled(std::uint32_t block) : block_(std::max<std::uint32_t>(block, 1)) {}

  /// Points per block.
  [[nodiscard]] std::uint32_t block() const { return block_; }

  /// Requirement (3): the step's block orders all come from this seed.
  void begin_step(std::uint64_t seed) { generator_.reseed(seed); }

  /// Requirement (4). At sweep 0 the points are taken in ascending (storage) order and kept;
  /// every sweep then writes the blocks of that order in a fresh Fisher-Yates order of the blocks.
  /// O(n) per sweep. The two arrays grow with the largest problem seen and are reused, so the
  /// order allocates only while the scene grows.
  void arrange(std::span<std::uint32_t> indices, int sweep) {
    const auto n = static_cast<std::uint32_t>(indices.size());
    if (sweep == 0 || sorted_.size() != n) {
      if (!std::is_sorted(indices.begin(), indices.end())) std::sort(indices.begin(), indices.end());
      sorted_.assign(indices.begin(), indices.end());
    }
    const std::uint32_t blocks = (n + block_ - 1) / block_;
    block_order_.resize(blocks);
    for (std::uint32_t b = 0; b < blocks; ++b) block_order_[b] = b;
    for (std::uint32_t k = blocks; k > 1; --k)
      std::swap(block_order_[k - 1], block_order_[generator_.below(k)]);
    std::uint32_t out = 0;
    for (const std::uint32_t b : block_order_) {
      const std::uint32_t first = b * block_, last = std::min(n, first + block_);
      std::copy(sorted_.begin() + first, sorted_.begin() + last, indices.begin() + out);
      out += last - first;
    }
  }

 private:
  std::uint32_t block_ = default_block;
  rng generator_{0};
  std::vector<std::uint32_t> sorted_;       // the step's points in storage order
  std::vector<std::uint32_t> block_order_;  // this sweep's order of the blocks
};

static_assert(SweepOrder<block_shuffled>);

}  // namespace cdbcm::solver::sweep

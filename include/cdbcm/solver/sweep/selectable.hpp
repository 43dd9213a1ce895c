#pragma once
// A sweep order chosen at run time among the shipped serial orders, so that a program (cdbcm-mill's
// numerics.sweep) or a study compares orders by changing one setting instead of one type. Each
// choice delegates to the order it names: `selectable(sweep_kind::shuffled)` gives bitwise the
// permutations of `shuffled`. It models ParallelSweepOrder as well, with the optional parallel()
// that says whether it is the partitioned order now (solver/sweep/partitioned.hpp, P parts on up to
// P OpenMP threads): nonlinear Gauss-Seidel then sweeps the parts concurrently, and the serial
// orders run the serial loop exactly as their own types do.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "cdbcm/error.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/solver/sweep/block_shuffled.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/solver/sweep/parallel_concepts.hpp"
#include "cdbcm/solver/sweep/partitioned.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"
#include "cdbcm/solver/sweep/shuffled_per_step.hpp"

namespace cdbcm::solver::sweep {

/// The orders a selectable order can be.
enum class sweep_kind : std::uint8_t {
  shuffled,           ///< a fresh random permutation every sweep (sweep/shuffled.hpp), the default
  forward,            ///< storage order (sweep/forward.hpp)
  alternating,        ///< storage order forward, then backward (sweep/alternating.hpp)
  block_shuffled,     ///< blocks of storage order, shuffled every sweep (sweep/block_shuffled.hpp)
  shuffled_per_step,  ///< one random permutation per solve (sweep/shuffled_per_step.hpp)
  partitioned,        ///< P parts swept concurrently, then the boundary (sweep/partitioned.hpp)
};

/// The names of the kinds, in the enum's order (what cdbcm-mill's numerics.sweep accepts).
inline constexpr std::array<std::string_view, 6> sweep_kind_names = {
    shuffled::name,       forward::name,           alternating::name,
    block_shuffled::name, shuffled_per_step::name, partitioned::name};

/// The name of a kind.
inline std::string_view to_string(sweep_kind k) {
  return sweep_kind_names[static_cast<std::size_t>(k)];
}

/// The kind named `text`; throws input_error(field, ...) listing the names otherwise.
inline sweep_kind parse_sweep_kind(std::string_view text, const std::string& field = "sweep") {
  return static_cast<sweep_kind>(require_one_of(field, sweep_kind_names, text));
}

/// One of the shipped orders, chosen at run time (models SweepOrder and ParallelSweepOrder).
class selectable {
 public:
  /// Requirement (2) of SweepOrder; kind() says which order it is.
  static constexpr std::string_view name = "selectable";

  /// The shuffled default.
  selectable() = default;
  /// The order of kind k; `block` is block_shuffled's points per block and `parts` the
  /// partitioned order's P (each ignored by the other kinds). P = 0 takes the number of OpenMP
  /// threads, which makes the trajectory depend on it (sweep/partitioned.hpp). `threads` is the
  /// partitioned order's thread count: 0 chosen by measurement, n >= 1 fixed (time only).
  explicit selectable(sweep_kind k, std::uint32_t block = block_shuffled::default_block,
                      std::uint32_t parts = 2, int threads = 0)
      : kind_(k), blocks_(block), parts_(parts, true, threads) {}

  /// Which order this is.
  [[nodiscard]] sweep_kind kind() const { return kind_; }
  /// Requirement (10) of ParallelSweepOrder: whether this is the partitioned order.
  [[nodiscard]] bool parallel() const { return kind_ == sweep_kind::partitioned; }

  /// Requirement (3), delegated.
  void begin_step(std::uint64_t seed) {
    with_order([&](auto& order) { order.begin_step(seed); });
  }

  /// Requirement (4), delegated (one switch per sweep, not per point); for the partitioned kind
  /// its serial fallback, a seeded shuffle of every point.
  void arrange(std::span<std::uint32_t> indices, int sweep) {
    with_order([&](auto& order) { order.arrange(indices, sweep); });
  }

  /// Requirements (5)-(8) of ParallelSweepOrder, the partitioned order's; called only while
  /// parallel() is true.
  void partition(std::span<const contact_row> rows, std::span<const std::uint32_t> active,
                 std::span<const body::body_velocity> bodies) {
    parts_.partition(rows, active, bodies);
  }
  /// Requirement (6).
  [[nodiscard]] std::uint32_t parts() const { return parts_.parts(); }
  /// Requirement (7).
  std::span<const std::uint32_t> part(std::uint32_t k, int sweep) { return parts_.part(k, sweep); }
  /// Requirement (8).
  std::span<const std::uint32_t> boundary(int sweep) { return parts_.boundary(sweep); }
  /// Optional requirement (12): the partitioned order's boundary parts.
  [[nodiscard]] std::uint32_t boundary_parts() const { return parts_.boundary_parts(); }
  /// Optional requirement (12).
  std::span<const std::uint32_t> boundary_part(std::uint32_t q, int sweep) {
    return parts_.boundary_part(q, sweep);
  }
  /// Optional requirement (11): the partitioned order's thread count per segment.
  thread_tuner& thread_choice() { return parts_.thread_choice(); }
  /// The same, to read its measurements.
  const thread_tuner& thread_choice() const { return parts_.thread_choice(); }

 private:
  // Calls f with the order kind_ names.
  template <class F>
  void with_order(F&& f) {
    switch (kind_) {
      case sweep_kind::shuffled:
        return f(shuffled_);
      case sweep_kind::forward:
        return f(forward_);
      case sweep_kind::alternating:
        return f(alternating_);
      case sweep_kind::block_shuffled:
        return f(blocks_);
      case sweep_kind::shuffled_per_step:
        return f(per_step_);
      case sweep_kind::partitioned:
        return f(parts_);
    }
  }

  sweep_kind kind_ = sweep_kind::shuffled;
  shuffled shuffled_;
  forward forward_;
  alternating alternating_;
  block_shuffled blocks_;
  shuffled_per_step per_step_;
  partitioned parts_{2};
};

static_assert(SweepOrder<selectable>);
static_assert(ParallelSweepOrder<selectable>);

}  // namespace cdbcm::solver::sweep

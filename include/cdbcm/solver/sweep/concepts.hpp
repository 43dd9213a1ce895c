#pragma once
// The SweepOrder policy concept: the order in which nonlinear Gauss-Seidel visits the contact
// points in each sweep. A fixed geometric order biases force networks and which bond fails
// first (docs/theory.md, "Sweep order"), hence the shuffled default.

#include <concepts>
#include <cstdint>
#include <span>
#include <string_view>

namespace cdbcm::solver::sweep {

/// The order in which nonlinear Gauss-Seidel visits the contact points in each sweep.
/// Requirements:
///  (1) S is copyable and default constructible.
///  (2) S::name is a static constexpr std::string_view.
///  (3) order.begin_step(seed) is called once per time step with a seed derived from the run seed
///      and the step index; everything random must come from it (bitwise reproducibility).
///  (4) order.arrange(indices, sweep) is called before sweep number `sweep` (0-based) of the step
///      with indices holding a permutation of the points to visit; it reorders it in place and
///      may not allocate. Within one solve the points may grow between two sweeps (an open point
///      released into the sweep, solver/open_parking.hpp, is appended): an order that keeps
///      state from an earlier sweep must accept a longer sequence.
template <class S>
concept SweepOrder = std::copyable<S> && std::default_initializable<S> && requires {
  { S::name } -> std::convertible_to<std::string_view>;
} && requires(S& order, std::span<std::uint32_t> indices, std::uint64_t seed, int sweep) {
  order.begin_step(seed);
  order.arrange(indices, sweep);
};

}  // namespace cdbcm::solver::sweep

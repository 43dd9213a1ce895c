#pragma once
// The ParallelSweepOrder refinement of SweepOrder: a policy that splits the active points of a
// step into parts sharing no movable body, so that nonlinear Gauss-Seidel (solver/nlgs.hpp,
// which dispatches on this concept) sweeps the parts concurrently and then, on one thread, the
// boundary points that join two parts. SweepOrder alone cannot do this: arrange() sees only
// indices, not the bodies a point couples.

#include <concepts>
#include <cstdint>
#include <span>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver::sweep {

/// A SweepOrder whose points can be swept by several threads at once.
/// Requirements, besides SweepOrder's (1)-(4):
///  (5) order.partition(rows, active, bodies) is called once per step, after begin_step and before
///      the first sweep, with the step's rows, the active point indices and the body velocities
///      (a body with zero inverse mass and zero inverse inertia is immovable: the solver never
///      writes it, so points sharing only such a body do not conflict).
///  (6) order.parts() is the number P >= 1 of parts of the last partition.
///  (7) order.part(k, sweep), k in [0, P), is called once per sweep and part, possibly for
///      different k at the same time, and returns the points of part k in the order to visit
///      them; no movable body is touched by points of two different parts; it may not allocate.
///  (8) order.boundary(sweep) is called once per sweep after every part and returns the active
///      points that are in no part; every active point is in exactly one part or the boundary.
///  (9) The partition and the orders depend only on the inputs, the seed and P, never on the
///      number of threads that run the parts, so that a trajectory is reproducible for a given P.
/// Optional:
/// (10) order.parallel() -> bool, for an order chosen at run time (sweep/selectable.hpp): false
///      means this order is a serial one now, and the solver uses arrange() as for a SweepOrder.
///      Without the member the order always sweeps in parts.
/// (11) order.thread_choice() -> sweep::thread_tuner& (sweep/thread_tuner.hpp): the solver asks it
///      for the thread count of each segment of a solve and reports the time the segment took.
///      Without the member every available thread is used.
/// (12) order.boundary_parts() -> std::uint32_t Q and order.boundary_part(q, sweep), q in [0, Q):
///      the boundary split once more into Q sets that share no movable body with each other,
///      swept concurrently after the parts and before boundary(sweep), which then returns only
///      the points in none of them. Without the members the whole boundary is boundary(sweep).
template <class S>
concept ParallelSweepOrder = SweepOrder<S> &&
    requires(S& order, const S& c, std::span<const contact_row> rows, std::span<const std::uint32_t> active,
             std::span<const body::body_velocity> bodies, std::uint32_t k, int sweep) {
  order.partition(rows, active, bodies);
  { c.parts() } -> std::convertible_to<std::uint32_t>;
  { order.part(k, sweep) } -> std::convertible_to<std::span<const std::uint32_t>>;
  { order.boundary(sweep) } -> std::convertible_to<std::span<const std::uint32_t>>;
};

/// Whether `order` splits its boundary into concurrent sets (optional requirement (12)).
template <class S>
concept SplitsBoundary = requires(S& order, const S& c, std::uint32_t q, int sweep) {
  { c.boundary_parts() } -> std::convertible_to<std::uint32_t>;
  { order.boundary_part(q, sweep) } -> std::convertible_to<std::span<const std::uint32_t>>;
};

/// Whether `order` sweeps in parts: a ParallelSweepOrder whose optional parallel() (requirement
/// (10)) is absent or true.
template <class S>
[[nodiscard]] constexpr bool sweeps_in_parts(const S& order) {
  if constexpr (!ParallelSweepOrder<S>) {
    (void)order;
    return false;
  } else if constexpr (requires {
                         { order.parallel() } -> std::convertible_to<bool>;
                       }) {
    return order.parallel();
  } else {
    (void)order;
    return true;
  }
}

}  // namespace cdbcm::solver::sweep

#pragma once
// Partitioned Gauss-Seidel for a few cores: once per step the movable bodies are cut into P
// parts of about equal numbers of points, along a breadth-first order of the contact graph
// started from a peripheral body, so that the parts are compact and the cut between them is one
// front of the graph (O(sqrt N) points in a 2D packing: 2.5 % of them in the 1.1e4-cell packing
// with P = 2, 12 % with P = 8). Points between bodies of one part (or one part and an immovable
// body such as the walls' ground slot) belong to that part; the parts share no movable body and
// are swept concurrently; the points across the cuts form the boundary, swept after the parts.
// The boundary is cut once more in the same way, into P boundary parts over the bodies its points
// join (the cut is a front of the graph, so a breadth-first order runs along it and its own cut is
// a handful of points): the boundary parts share no movable body and are swept concurrently too,
// and only the points across this second cut (the remainder) are swept by one thread. In the
// 1.1e4-cell mill's reduced problem with P = 2 the boundary is 4.3-4.5 % of the points; swept by
// one thread it capped two threads at 1.90 times one. Inside each part, boundary part and the
// remainder the points are shuffled afresh every sweep, with one generator per set seeded from the
// step seed (the paper's shuffled sweeps, per set), or kept in storage order with shuffle = false.
//
// A colouring of points by their two bodies would need at least as many colours, hence
// barriers, as the largest number of points on one body: about 190 on a 15 mm ball among
// 0.5 mm cells, i.e. 190 synchronisations per sweep with a handful of points each. The parts,
// the boundary parts and the remainder need three per sweep.
//
// Determinism: the parts, their orders and the way nlgs_solve combines the convergence sums
// (part 0, 1, ..., P-1, boundary part 0, ..., P-1, then the remainder) depend only on P and the
// seed: a run is bitwise identical for a given P whatever the number of threads (OMP_NUM_THREADS), with or
// without OpenMP. Different P give different (equally valid) Gauss-Seidel orders.
//
// A solver that knows only SweepOrder (solver/delassus_nlgs.hpp) calls arrange(), which is a
// seeded shuffle of all the points (forward order with shuffle = false): the serial fallback.

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/detail/openmp.hpp"
#include "cdbcm/solver/sweep/parallel_concepts.hpp"
#include "cdbcm/solver/sweep/thread_tuner.hpp"

namespace cdbcm::solver::sweep {

/// Partitioned Gauss-Seidel (models ParallelSweepOrder): P parts of the contact graph sharing no
/// movable body, swept concurrently, then the boundary points on one thread (see the file comment).
class partitioned {
 public:
  /// Requirement (2) of SweepOrder.
  static constexpr std::string_view name = "partitioned";

  /// P = 0 (see the next constructor).
  partitioned() = default;
  /// parts = P, the number of parts; up to P threads work at once, each taking the next part
  /// when done (more parts than threads tolerate a shared machine better, at the price of a
  /// longer boundary). 0 takes the number of OpenMP threads at each partition (1 without
  /// OpenMP), which makes the trajectory depend on OMP_NUM_THREADS: give P explicitly for runs
  /// that must be reproducible across machines.
  /// threads: 0 lets the solver choose per segment between one thread and min(P, OpenMP threads)
  /// by measured speed (sweep/thread_tuner.hpp); n >= 1 always uses min(n, P, OpenMP threads).
  /// The choice changes the time only, never the result.
  explicit partitioned(std::uint32_t parts, bool shuffle = true, int threads = 0)
      : requested_(parts), shuffle_(shuffle), threads_(threads) {}

  /// Requirement (3): the step's partition orders and shuffles come from this seed.
  void begin_step(std::uint64_t seed) {
    seed_ = seed;
    whole_.reseed(seed);
  }

  /// Requirement (4), the serial fallback: a seeded shuffle of every point (sorted if !shuffle).
  void arrange(std::span<std::uint32_t> indices, int) {
    if (!shuffle_) {
      std::sort(indices.begin(), indices.end());
      return;
    }
    shuffle(indices, whole_);
  }

  /// Builds the parts of this step (requirement (5)); allocates only while the scene grows.
  void partition(std::span<const contact_row> rows, std::span<const std::uint32_t> active,
                 std::span<const body::body_velocity> bodies) {
    parts_ = requested_ > 0 ? requested_ : static_cast<std::uint32_t>(std::max(1, detail::max_threads()));
    const auto n = static_cast<std::uint32_t>(bodies.size());
    const auto movable = [&](body::body_index b) { return body::is_movable(bodies[b]); };
    // The slot of a point under the cut in part_of_: its part, or `across` for a point across it.
    const auto slot = [&](const contact_row& c, std::uint32_t across) {
      const std::uint32_t pi = part_of_[c.i], pj = part_of_[c.j];
      if (pi == no_part) return pj == no_part ? across : pj;
      if (pj == no_part || pj == pi) return pi;
      return across;
    };

    // Points by part (counting sort, storage order kept inside a part); the boundary last.
    cut(rows, active, n, movable, parts_);
    const std::uint32_t q_count = boundary_count();
    offsets_.assign(parts_ + q_count + 2, 0);
    for (const std::uint32_t a : active) ++offsets_[slot(rows[a], parts_) + 1];
    for (std::uint32_t k = 0; k <= parts_; ++k) offsets_[k + 1] += offsets_[k];
    points_.resize(active.size());
    fill_.assign(offsets_.begin(), offsets_.begin() + parts_ + 1);
    for (const std::uint32_t a : active) points_[fill_[slot(rows[a], parts_)]++] = a;

    // The boundary cut again into Q boundary parts and the remainder across that cut (slots P ..
    // P + Q, after the parts), in the same storage order.
    const std::uint32_t begin = offsets_[parts_], end = offsets_[parts_ + 1];
    boundary_.assign(points_.begin() + begin, points_.begin() + end);
    cut(rows, boundary_, n, movable, q_count);
    std::fill(offsets_.begin() + parts_ + 1, offsets_.end(), 0u);
    for (const std::uint32_t a : boundary_) ++offsets_[parts_ + slot(rows[a], q_count) + 1];
    for (std::uint32_t k = parts_; k < parts_ + q_count + 1; ++k) offsets_[k + 1] += offsets_[k];
    fill_.assign(offsets_.begin() + parts_, offsets_.end() - 1);
    for (const std::uint32_t a : boundary_) points_[fill_[slot(rows[a], q_count)]++] = a;

    generators_.resize(parts_ + q_count + 1);
    for (std::uint32_t k = 0; k < parts_ + q_count + 1; ++k) generators_[k].reseed(derive_seed(seed_, k));
  }

  /// Requirement (6): the number of parts of the last partition.
  std::uint32_t parts() const { return parts_; }

  /// Requirement (7): the points of part k in this sweep's order.
  std::span<const std::uint32_t> part(std::uint32_t k, int) { return arranged(k); }
  /// Requirement (8): the points across the cuts that no boundary part holds (the remainder), in
  /// this sweep's order.
  std::span<const std::uint32_t> boundary(int) { return arranged(parts_ + boundary_count()); }
  /// Optional requirement (12): the number of boundary parts, P.
  std::uint32_t boundary_parts() const { return boundary_count(); }
  /// Optional requirement (12): the points of boundary part q in this sweep's order.
  std::span<const std::uint32_t> boundary_part(std::uint32_t q, int) { return arranged(parts_ + q); }
  /// Optional requirement (11): the thread count of each segment of a solve.
  thread_tuner& thread_choice() { return threads_; }
  /// The same, to read its measurements.
  const thread_tuner& thread_choice() const { return threads_; }

 private:
  static constexpr std::uint8_t unvisited = 0, probed = 1, placed = 2;
  static constexpr std::uint32_t no_part = 0xFFFFFFFFu;

  // The number of boundary parts: as many as parts, one per thread that swept a part.
  std::uint32_t boundary_count() const { return parts_; }

  static void shuffle(std::span<std::uint32_t> indices, rng& g) {
    // Fisher-Yates with our own bounded generator, as sweep::shuffled.
    for (std::size_t k = indices.size(); k > 1; --k) {
      const std::uint32_t j = g.below(static_cast<std::uint32_t>(k));
      std::swap(indices[k - 1], indices[j]);
    }
  }

  std::span<const std::uint32_t> arranged(std::uint32_t k) {
    const std::span<std::uint32_t> s(points_.data() + offsets_[k], offsets_[k + 1] - offsets_[k]);
    if (shuffle_) {
      // The generators of all parts share cache lines: shuffling with a local copy keeps the
      // threads from writing the same line at every draw (false sharing).
      rng g = generators_[k];
      shuffle(s, g);
      generators_[k] = g;
    }
    return s;
  }

  // Cuts the movable bodies that the points `points` join into `count` parts, written to part_of_
  // (no_part for the others): the contact graph of those points in compressed rows, a breadth-first
  // order of each of its components from a peripheral body (the last one reached by a first search
  // from its lowest index), so that consecutive runs of the order are compact, then consecutive
  // runs of about equal weight. A body's weight is its share of the points in half points: a point
  // between two movable bodies gives each one half, a point on one movable body (a wall, a
  // kinematic body) gives it the whole point; so a part's weight is twice the points it sweeps.
  template <class Movable>
  void cut(std::span<const contact_row> rows, std::span<const std::uint32_t> points, std::uint32_t n,
           const Movable& movable, std::uint32_t count) {
    head_.assign(n + 1, 0);
    weight_.assign(n, 0);
    for (const std::uint32_t a : points) {
      const contact_row& c = rows[a];
      const bool mi = movable(c.i), mj = movable(c.j);
      if (mi) weight_[c.i] += mj ? 1 : 2;
      if (mj) weight_[c.j] += mi ? 1 : 2;
      if (mi && mj) {
        ++head_[c.i + 1];
        ++head_[c.j + 1];
      }
    }
    for (std::uint32_t b = 0; b < n; ++b) head_[b + 1] += head_[b];
    neighbours_.resize(head_[n]);
    fill_.assign(head_.begin(), head_.end() - 1);
    for (const std::uint32_t a : points) {
      const contact_row& c = rows[a];
      if (!movable(c.i) || !movable(c.j)) continue;
      neighbours_[fill_[c.i]++] = c.j;
      neighbours_[fill_[c.j]++] = c.i;
    }

    mark_.assign(n, unvisited);
    order_.resize(n);
    std::uint32_t ordered = 0;
    std::uint64_t total_weight = 0;
    for (body::body_index s = 0; s < n; ++s) {
      if (mark_[s] != unvisited || !movable(s) || weight_[s] == 0) continue;
      const std::uint32_t end = search(s, unvisited, probed, ordered);
      const body::body_index peripheral = order_[end - 1];
      search(peripheral, probed, placed, ordered);
      for (std::uint32_t k = ordered; k < end; ++k) total_weight += weight_[order_[k]];
      ordered = end;
    }

    part_of_.assign(n, no_part);
    std::uint64_t running = 0;
    std::uint32_t current = 0;
    for (std::uint32_t k = 0; k < ordered; ++k) {
      const body::body_index b = order_[k];
      while (current + 1 < count && running * count >= (current + 1) * total_weight) ++current;
      part_of_[b] = current;
      running += weight_[b];
    }
  }

  // Breadth-first search from s over bodies marked `from`, marking them `to` and writing them to
  // order_ from `begin`; returns the end of what it wrote.
  std::uint32_t search(body::body_index s, std::uint8_t from, std::uint8_t to, std::uint32_t begin) {
    std::uint32_t tail = begin;
    order_[tail++] = s;
    mark_[s] = to;
    for (std::uint32_t q = begin; q < tail; ++q) {
      const body::body_index b = order_[q];
      for (std::uint32_t e = head_[b]; e < head_[b + 1]; ++e) {
        const body::body_index nb = neighbours_[e];
        if (mark_[nb] != from) continue;
        mark_[nb] = to;
        order_[tail++] = nb;
      }
    }
    return tail;
  }

  std::uint32_t requested_ = 0;
  bool shuffle_ = true;
  thread_tuner threads_;
  std::uint32_t parts_ = 1;
  std::uint64_t seed_ = 0;
  rng whole_{0};
  std::vector<std::uint32_t> head_, neighbours_, fill_, weight_, order_, part_of_, offsets_, points_,
      boundary_;
  std::vector<std::uint8_t> mark_;
  std::vector<rng> generators_;
};

static_assert(ParallelSweepOrder<partitioned>);

}  // namespace cdbcm::solver::sweep

#pragma once
// How many threads a parallel sweep uses, chosen by measurement: one, or all those the parts can
// use. The trajectory of a partitioned sweep depends on its parts P only, never on the threads
// that run them (sweep/parallel_concepts.hpp, requirement (9)), so this choice is free to follow
// the machine: it changes the time, not one bit of the result.
//
// Why it is needed: every sweep ends with two barriers. On idle cores a barrier costs well under a
// microsecond, but when another process holds one of the two cores, the scheduler sets one of our
// threads aside for a time slice (milliseconds) and its partner waits at the barrier: two threads
// then run several times slower than one (docs/performance.md, "Parallel sweep"). No fixed count
// suits both machines, so nlgs_solve runs a solve in segments of about 1.3e5 point visits and
// asks the tuner for each segment's count; the tuner keeps, per count, a moving average of the
// seconds per visit (an exponential average with weight 1/4 for the newest segment), uses the
// cheaper count (the other one must be 10 % cheaper to take over, so that noise does not flip
// it), and now and then probes the other one (a probe's figure replaces that count's old average). A probe
// that loses doubles the wait until the next one (8, 16, ... up to 512 segments), so a loaded machine pays
// for at most one slow segment in 512; a probe that wins switches at once and resets the wait to 8 segments.

#include <algorithm>
#include <cstdint>

namespace cdbcm::solver::sweep {

/// Chooses per segment of a parallel solve between one thread and all the available ones, by
/// their measured seconds per point visit (see the file comment); or a fixed count.
class thread_tuner {
 public:
  /// Adapts between 1 and all available threads.
  thread_tuner() = default;
  /// threads = 0 adapts; threads >= 1 uses min(threads, available) always.
  explicit thread_tuner(int threads) : fixed_(std::max(0, threads)) {}

  /// The fixed count (0: adaptive).
  int fixed() const { return fixed_; }

  /// The number of threads for the next segment, given the `available` ones (>= 1: the parts
  /// or the OpenMP threads, whichever is fewer).
  int choose(int available) {
    if (available <= 1) return 1;
    if (fixed_ > 0) return std::min(fixed_, available);
    // Unknown counts first, the parallel one before the serial one (the usual winner on idle cores).
    if (!known_[many]) return available;
    if (!known_[one]) return 1;
    probing_ = wait_ == 0;
    const int use = probing_ ? 1 - best_ : best_;
    return use == one ? 1 : available;
  }

  /// Reports that a segment of `visits` point visits took `seconds` on `threads` threads.
  void record(int threads, double seconds, std::uint64_t visits) {
    ++segments_;
    if (threads > 1) ++parallel_segments_;
    if (fixed_ > 0 || visits == 0) return;
    const int k = threads > 1 ? many : one;
    const double cost = seconds / static_cast<double>(visits);
    // A probe replaces the other count's average: it is the only recent figure of that count,
    // and the average it would be blended into is as old as the last probe.
    cost_[k] = known_[k] && !probing_ ? (1 - newest_weight) * cost_[k] + newest_weight * cost : cost;
    known_[k] = true;
    if (!known_[one] || !known_[many]) return;
    const int before = best_;
    if (!decided_) {
      best_ = cost_[one] <= cost_[many] ? one : many;
      decided_ = true;
    } else if (cost_[1 - best_] < switch_margin * cost_[best_]) {
      best_ = 1 - best_;  // a margin, so that noise alone does not flip the count back and forth
    }
    if (probing_) {
      probing_ = false;
      wait_ = best_ != before ? first_wait : std::min(2 * wait_before_probe_, longest_wait);
      wait_before_probe_ = wait_;
    } else if (best_ != before) {
      wait_ = wait_before_probe_ = first_wait;
    } else if (wait_ > 0) {
      --wait_;
    }
  }

  /// The count in use now outside probes: 1, or more than 1 (true).
  bool prefers_many() const { return best_ == many; }
  /// Segments recorded so far, and those of them that ran on more than one thread.
  std::uint64_t segments() const { return segments_; }
  /// See segments().
  std::uint64_t parallel_segments() const { return parallel_segments_; }
  /// Moving average of the seconds per visit on one thread (0 until measured).
  double seconds_per_visit_one() const { return known_[one] ? cost_[one] : 0; }
  /// Moving average of the seconds per visit on all available threads (0 until measured).
  double seconds_per_visit_many() const { return known_[many] ? cost_[many] : 0; }

 private:
  static constexpr int one = 0, many = 1;
  static constexpr double newest_weight = 0.25;
  static constexpr double switch_margin = 0.9;
  static constexpr int first_wait = 8, longest_wait = 512;
  int fixed_ = 0;
  std::uint64_t segments_ = 0, parallel_segments_ = 0;
  double cost_[2] = {0, 0};
  bool known_[2] = {false, false};
  int best_ = many;
  bool decided_ = false;
  bool probing_ = false;
  int wait_ = first_wait;
  int wait_before_probe_ = first_wait;
};

}  // namespace cdbcm::solver::sweep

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
// that loses doubles the wait until the next one (8, 16, ... up to 2048 segments), and a probe runs a
// quarter of a segment (segment_length), so a loaded machine pays for at most a quarter of a slow
// segment in 2048; a probe that wins switches at once and resets the wait to 8 segments. (Measured on
// the full-scale mill with one other CPU-bound process: a two-thread segment took 28 times a
// one-thread one, 708 against 25 ns per visit, and whole probes after at most 512 segments made the
// solve 4 % slower than one thread.)
// A win that the next segments take back (the count switches back within `reversal_window` segments)
// was luck, not a change of the machine: on a busy machine a probe of two threads sometimes runs
// while the other process sleeps. Such a reversal counts as a lost probe, so the wait goes on
// doubling instead of restarting at 8 (measured: with the restart, a busy machine ran 499 of 4752
// segments on two threads and the solve was 15 % slower than on one thread).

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
    if (since_probe_win_ > 0) --since_probe_win_;
    if (probing_) {
      probing_ = false;
      const int lost_wait = std::min(2 * wait_before_probe_, longest_wait);
      if (best_ != before) {
        // A win: switch, and look again soon; the wait a loss would have set is kept in case the
        // next segments take the win back.
        wait_ = wait_before_probe_ = first_wait;
        wait_if_reversed_ = lost_wait;
        since_probe_win_ = reversal_window;
      } else {
        wait_ = wait_before_probe_ = lost_wait;
      }
    } else if (best_ != before) {
      if (since_probe_win_ > 0) {
        wait_ = wait_before_probe_ = wait_if_reversed_;  // the win was luck: as if the probe had lost
        since_probe_win_ = 0;
      } else {
        wait_ = wait_before_probe_ = first_wait;
      }
    } else if (wait_ > 0) {
      --wait_;
    }
  }

  /// Whether the count the last choose() returned is a probe of the other count.
  bool probing() const { return probing_; }
  /// The sweeps of the next segment, given a full segment's `sweeps`: a probe runs a quarter of
  /// them (at least one), since its figure per visit needs only a few sweeps and on a busy machine
  /// each of them may cost many times a serial one.
  int segment_length(int sweeps) const { return probing_ ? std::max(1, sweeps / probe_shortening) : sweeps; }
  /// How many times shorter than a segment a probe is.
  static constexpr int probe_shortening = 4;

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
  static constexpr int first_wait = 8, longest_wait = 2048;
  static constexpr int reversal_window = 8;  // segments after a probe's win in which a switch back undoes it
  int fixed_ = 0;
  std::uint64_t segments_ = 0, parallel_segments_ = 0;
  double cost_[2] = {0, 0};
  bool known_[2] = {false, false};
  int best_ = many;
  bool decided_ = false;
  bool probing_ = false;
  int wait_ = first_wait;
  int wait_before_probe_ = first_wait;
  int wait_if_reversed_ = first_wait;  // the wait to restore when a probe's win is taken back
  int since_probe_win_ = 0;            // segments left in which a switch back undoes the last win
};

}  // namespace cdbcm::solver::sweep

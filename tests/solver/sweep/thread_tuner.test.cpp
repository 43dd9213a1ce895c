#include "cdbcm/solver/sweep/thread_tuner.hpp"

#include <doctest/doctest.h>

#include <cstdint>

namespace {

using cdbcm::solver::sweep::thread_tuner;

// Runs `segments` segments of 1e5 visits each; a segment on one thread costs `one` s per visit and
// on more threads `many`. Returns how many ran on more than one thread.
int run_segments(thread_tuner& tuner, int segments, double one, double many, int available = 2) {
  int parallel = 0;
  for (int k = 0; k < segments; ++k) {
    const int threads = tuner.choose(available);
    CHECK(threads >= 1);
    CHECK(threads <= available);
    if (threads > 1) ++parallel;
    const std::uint64_t visits = 100000;
    tuner.record(threads, static_cast<double>(visits) * (threads > 1 ? many : one), visits);
  }
  return parallel;
}

}  // namespace

TEST_SUITE("solver/sweep/thread_tuner") {
  TEST_CASE("idle cores: after one measured segment of each count it keeps the faster, parallel one") {
    thread_tuner tuner;
    CHECK(tuner.choose(2) == 2);  // the parallel count is measured first
    tuner.record(2, 1.7e-3, 100000);
    CHECK(tuner.choose(2) == 1);  // then the serial one
    tuner.record(1, 3.0e-3, 100000);
    CHECK(tuner.prefers_many());
    CHECK(tuner.seconds_per_visit_many() == doctest::Approx(1.7e-8));
    CHECK(tuner.seconds_per_visit_one() == doctest::Approx(3.0e-8));
    // 1000 more segments: the serial count is probed after 8, 16, 32, ... 512 segments of losing
    // probes, 7 probes in all by segment 1000 (8 + 16 + ... + 512 = 1016 would be the 8th).
    const int parallel = run_segments(tuner, 1000, 30e-9, 17e-9);
    CHECK(parallel >= 1000 - 7);
    CHECK(parallel < 1000);  // it does probe
    CHECK(tuner.segments() == 1002);
    CHECK(tuner.parallel_segments() == static_cast<std::uint64_t>(parallel) + 1);
  }

  TEST_CASE("a busy machine (two threads 5x slower than one): one thread, with rare probes of two") {
    thread_tuner tuner;
    // The first segment is the parallel probe, then everything is serial but the probes.
    const int parallel = run_segments(tuner, 2000, 30e-9, 150e-9);
    // 1 initial + probes after 8, 16, ..., 512, 1024 segments: at most 1 + 8 in 2000.
    CHECK(parallel <= 10);
    CHECK(parallel >= 5);
    CHECK(!tuner.prefers_many());
    // The time lost against always-serial is the probes': under 3 % here at five times the cost.
    const double spent = (2000 - parallel) * 30e-9 + parallel * 150e-9, serial = 2000 * 30e-9;
    CHECK(spent / serial < 1.03);
  }

  TEST_CASE("a busy machine whose probes of two threads are lucky: the wins taken back count as losses") {
    // Another process holds a core but sleeps now and then: the first segment on two threads after
    // serial ones runs fast (the probe), the next ones five times slower than one thread.
    thread_tuner tuner;
    int parallel = 0, previous = 1;
    double spent = 0;
    for (int k = 0; k < 4000; ++k) {
      const int threads = tuner.choose(2);
      const double cost = threads == 1 ? 30e-9 : (previous == 1 ? 20e-9 : 150e-9);
      if (threads > 1) ++parallel;
      spent += cost;
      tuner.record(threads, 1e5 * cost, 100000);
      previous = threads;
    }
    CHECK(!tuner.prefers_many());
    // Each lucky probe wins, and the slow segment after it takes the win back: with the wait
    // restarted at 8 segments after every win, one segment in five would run on two threads
    // (about 800 here); counted as lost probes, the waits double as on a busy machine: probes
    // after 8, 16, ..., 1024 and then every 2048 segments, 8 in 4000, two parallel segments each
    // (the probe and the one that takes it back), and the first two segments.
    CHECK(parallel <= 40);
    CHECK(spent / (4000 * 30e-9) < 1.05);
  }

  TEST_CASE("when the machine changes, the count follows") {
    thread_tuner tuner;
    run_segments(tuner, 200, 30e-9, 17e-9);
    REQUIRE(tuner.prefers_many());
    // Another process takes a core: the parallel average rises above the serial estimate within a
    // few segments (weight 1/4 per segment) and the tuner switches without waiting for a probe.
    const int parallel = run_segments(tuner, 50, 30e-9, 150e-9);
    CHECK(parallel <= 3);
    CHECK(!tuner.prefers_many());
    // The process ends: the next probe finds two faster. The busy segments saw probes lose after
    // waits of 8 and 16 segments, so the next one comes within 32 segments.
    const int back = run_segments(tuner, 50, 30e-9, 17e-9);
    CHECK(back >= 50 - 33);
    CHECK(tuner.prefers_many());
  }

  TEST_CASE(
      "a fixed count is used as given, bounded by the available threads, and one thread has no choice") {
    thread_tuner fixed(1);
    CHECK(fixed.fixed() == 1);
    CHECK(run_segments(fixed, 100, 30e-9, 1e-9) == 0);  // never two, however fast two would be
    thread_tuner three(3);
    CHECK(three.choose(2) == 2);
    CHECK(three.choose(8) == 3);
    thread_tuner adaptive;
    CHECK(adaptive.choose(1) == 1);
    CHECK(thread_tuner(-4).fixed() == 0);  // a negative count means adaptive
  }
}

#pragma once
// A terminal progress bar for long runs: fraction done, a caller-supplied status (for example
// revolutions and simulated time), the rate and the estimated time left. It redraws at most a
// few times per second, and prints plain lines instead when the stream is not a terminal
// (CI logs stay readable).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace cdbcm::io {

/// A one-line progress bar with elapsed time and ETA for long runs. On a terminal it redraws in
/// place at most every min_interval_seconds; into a file or pipe (a batch job's log) it prints a
/// new line at most every 10 s, so logs stay short.
class progress_bar {
 public:
  /// A bar drawn on `stream`, started now. A resumed run starts at `start_fraction` (the part
  /// done before this process): the rate and the time left count only the work done since.
  explicit progress_bar(std::FILE* stream = stderr, double min_interval_seconds = 0.25,
                        double start_fraction = 0)
      : stream_(stream),
        interactive_(isatty(fileno(stream)) != 0),
        interval_(interactive_ ? min_interval_seconds : 10.0),
        start_fraction_(start_fraction),
        start_(clock::now()),
        last_(start_) {}

  /// Reports progress `fraction` in [0, 1]; `status` is shown after the bar; `rate` is the
  /// caller's throughput text (e.g. "2.3 rev/min").
  void update(double fraction, const std::string& status, bool force = false) {
    const auto now = clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!force && since < interval_) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = seconds_left(elapsed, fraction, start_fraction_);
    const int width = 30;
    const int filled = static_cast<int>(fraction * width + 0.5);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stream_, "%s[%s] %5.1f%%  %s  elapsed %s  ETA %s%s", interactive_ ? "\r" : "", bar.c_str(),
                 100 * fraction, status.c_str(), format_duration(elapsed).c_str(),
                 format_duration(eta).c_str(), interactive_ ? "\033[K" : "\n");
    std::fflush(stream_);
  }

  /// Ends the bar's line.
  void finish(const std::string& status) {
    update(1.0, status, true);
    if (interactive_) std::fputc('\n', stream_);
  }

  /// Seconds since construction.
  double elapsed_seconds() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

  /// The time left at `fraction` done, `elapsed` seconds after starting at `start_fraction`,
  /// at the rate since the start: elapsed (1 - fraction) / (fraction - start_fraction); 0 before
  /// any progress.
  static double seconds_left(double elapsed, double fraction, double start_fraction = 0) {
    const double done = fraction - start_fraction;
    return done > 0 ? elapsed * (1 - fraction) / done : 0;
  }

  /// A duration as "1h02m03s", "2m03s" or "3s".
  static std::string format_duration(double seconds) {
    const long s = static_cast<long>(seconds + 0.5);
    char buf[32];
    if (s >= 3600)
      std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
    else
      std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
    return buf;
  }

 private:
  using clock = std::chrono::steady_clock;
  std::FILE* stream_;
  bool interactive_;
  double interval_;
  double start_fraction_;
  clock::time_point start_, last_;
};

}  // namespace cdbcm::io

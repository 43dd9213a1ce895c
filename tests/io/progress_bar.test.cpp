#include "cdbcm/io/progress_bar.hpp"

#include <doctest/doctest.h>

#include <cstdio>
#include <string>

using cdbcm::io::progress_bar;

TEST_CASE("progress_bar: the time left of a fresh run is the elapsed time scaled by the part left") {
  // A quarter done in 10 s: three quarters left at the same rate take 30 s.
  CHECK(progress_bar::seconds_left(10, 0.25) == doctest::Approx(30).epsilon(1e-12));
  CHECK(progress_bar::seconds_left(10, 1.0) == 0);
  CHECK(progress_bar::seconds_left(10, 0.0) == 0);  // no progress yet: nothing to extrapolate
}

TEST_CASE("progress_bar: a resumed run's time left counts only the work done since it resumed") {
  // Resumed at 11 % (5.5 of 50 revolutions), 10 s later at 11.1 %: the rate is 0.1 % in 10 s, so
  // the 88.9 % left take 8890 s. Counting the 11 % done before the resume as this process's work
  // would have given 80 s.
  const double left = progress_bar::seconds_left(10, 0.111, 0.11);
  CHECK(left == doctest::Approx(8890).epsilon(1e-9));
  CHECK(progress_bar::seconds_left(10, 0.111) == doctest::Approx(80.09).epsilon(1e-3));
  // Right after resuming nothing has been done yet.
  CHECK(progress_bar::seconds_left(3, 0.11, 0.11) == 0);
}

TEST_CASE("progress_bar: a resumed bar ends at 100 % with no time left") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  {
    progress_bar bar(f, 0.25, 0.5);
    bar.finish("done");  // at fraction 1: nothing left
  }
  std::rewind(f);
  char line[256] = {};
  REQUIRE(std::fgets(line, sizeof line, f) != nullptr);
  std::fclose(f);
  const std::string text(line);
  CHECK(text.find("100.0%") != std::string::npos);
  CHECK(text.find("ETA 0m00s") != std::string::npos);
  CHECK(text.find("done") != std::string::npos);
}

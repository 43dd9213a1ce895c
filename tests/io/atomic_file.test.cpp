#include "cdbcm/io/atomic_file.hpp"

#include <doctest/doctest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdbcm/random.hpp"
#include "scratch_dir.hpp"

using cdbcm::input_error;
using cdbcm::io::write_file_atomically;

namespace {

namespace fs = std::filesystem;

using scratch = cdbcm::testing::scratch_dir;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Every byte value, NUL included, so that nothing is treated as text.
std::string random_bytes(std::size_t size, std::uint64_t seed) {
  cdbcm::rng rng(seed);
  std::string s(size, '\0');
  for (auto& c : s) c = static_cast<char>(rng.next() & 0xFF);
  return s;
}

}  // namespace

TEST_CASE("write_file_atomically writes the contents, and only the target remains") {
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "frame.vtp";
  write_file_atomically(target, "hello\nworld\n");
  CHECK(slurp(target) == "hello\nworld\n");
  CHECK(dir.entries() == std::vector<std::string>{"frame.vtp"});
}

TEST_CASE("write_file_atomically writes an empty file") {
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "empty";
  write_file_atomically(target, std::string_view{});
  CHECK(fs::exists(target));
  CHECK(fs::file_size(target) == 0);
}

TEST_CASE("overwriting replaces the whole content, also by a shorter one") {
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "state.txt";
  write_file_atomically(target, "a long first version of the file\n");
  write_file_atomically(target, "short\n");
  CHECK(slurp(target) == "short\n");
  CHECK(dir.entries() == std::vector<std::string>{"state.txt"});
}

TEST_CASE("the callback variant streams the content") {
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "numbers.txt";
  write_file_atomically(target, [](std::ostream& out) {
    for (int k = 0; k < 5; ++k) out << k << ' ';
  });
  CHECK(slurp(target) == "0 1 2 3 4 ");
}

TEST_CASE("a relative target is written in the working directory's subdirectory it names") {
  scratch dir("cdbcm_atomic_file");
  struct restore_cwd {
    fs::path previous = fs::current_path();
    ~restore_cwd() { fs::current_path(previous); }
  } restore;
  fs::current_path(dir.path);
  fs::create_directory("sub");
  write_file_atomically("plain", "one");
  write_file_atomically(fs::path("sub") / "nested", "two");
  CHECK(slurp(dir.path / "plain") == "one");
  CHECK(slurp(dir.path / "sub" / "nested") == "two");
}

TEST_CASE("writing into a missing directory throws input_error naming the path and creates nothing") {
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "missing" / "frame.vtp";
  try {
    write_file_atomically(target, "x");
    FAIL("no exception");
  } catch (const input_error& e) {
    const std::string what = e.what();
    CHECK(e.field() == target.string());
    CHECK(what.find((dir.path / "missing").string()) != std::string::npos);
    CHECK(what.find("No such file or directory") != std::string::npos);
  }
  CHECK(dir.entries().empty());
  CHECK_THROWS_AS(write_file_atomically(target, [](std::ostream& out) { out << "x"; }), input_error);
  CHECK(dir.entries().empty());
}

TEST_CASE("a path naming no file is rejected") {
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "";  // ends in a separator
  CHECK_THROWS_AS(write_file_atomically(target, "x"), input_error);
  CHECK(dir.entries().empty());
}

TEST_CASE("a callback that throws midway leaves the old content and no temporary") {
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "series.pvd";
  write_file_atomically(target, "old content\n");
  const std::string partial = random_bytes(200000, 7);  // more than the stream buffer holds
  CHECK_THROWS_WITH_AS(write_file_atomically(target,
                                             [&](std::ostream& out) {
                                               out << partial;
                                               throw std::logic_error("writer gave up");
                                             }),
                       "writer gave up", std::logic_error);
  CHECK(slurp(target) == "old content\n");
  CHECK(dir.entries() == std::vector<std::string>{"series.pvd"});
}

TEST_CASE("a callback that leaves the stream failed is an error, and the old content stays") {
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "state.txt";
  write_file_atomically(target, "old");
  try {
    write_file_atomically(target, [](std::ostream& out) {
      out << "new";
      out.setstate(std::ios::failbit);
    });
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(target.string()) != std::string::npos);
  }
  CHECK(slurp(target) == "old");
  CHECK(dir.entries() == std::vector<std::string>{"state.txt"});
}

TEST_CASE("a failed rename throws naming the path and the reason, and removes the temporary") {
  // A non-empty directory at the target cannot be replaced by a file (and root cannot bypass
  // that, unlike permission bits).
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "occupied";
  fs::create_directory(target);
  write_file_atomically(target / "inside", "keep");
  try {
    write_file_atomically(target, "x");
    FAIL("no exception");
  } catch (const input_error&) {
    FAIL("a failed rename is not an input error of a missing directory");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    CHECK(what.find(target.string()) != std::string::npos);
    CHECK(what.find("rename") != std::string::npos);
    CHECK(what.find("Is a directory") != std::string::npos);
  }
  CHECK(dir.entries() == std::vector<std::string>{"occupied"});
  CHECK(slurp(target / "inside") == "keep");
}

TEST_CASE("the replaced file keeps the permission bits of the old one") {
  scratch dir("cdbcm_atomic_file");
  const fs::path target = dir.path / "script.sh";
  write_file_atomically(target, "#!/bin/sh\n");
  fs::permissions(target, fs::perms::owner_all | fs::perms::group_read);
  write_file_atomically(target, "#!/bin/sh\necho hi\n");
  CHECK(fs::status(target).permissions() == (fs::perms::owner_all | fs::perms::group_read));
  CHECK(slurp(target) == "#!/bin/sh\necho hi\n");
}

TEST_CASE("10 MB round-trip bitwise, from a string and streamed in pieces of every size") {
  scratch dir("cdbcm_atomic_file");
  const std::string big = random_bytes(10 * 1024 * 1024, 42);
  const fs::path target = dir.path / "big.bin";
  write_file_atomically(target, big);
  CHECK(fs::file_size(target) == big.size());
  CHECK(slurp(target) == big);

  // Single characters, short writes that fill the buffer and blocks larger than it.
  const fs::path streamed = dir.path / "streamed.bin";
  write_file_atomically(streamed, [&](std::ostream& out) {
    cdbcm::rng rng(3);
    std::size_t at = 0;
    while (at < big.size()) {
      const std::uint32_t pick = rng.below(3);
      const std::size_t n = pick == 0 ? 1 : pick == 1 ? 1 + rng.below(4000) : 70000 + rng.below(200000);
      const std::size_t take = std::min(n, big.size() - at);
      if (take == 1)
        out.put(big[at]);
      else
        out.write(big.data() + at, static_cast<std::streamsize>(take));
      at += take;
    }
  });
  CHECK(slurp(streamed) == big);
  CHECK(dir.entries().size() == 2);
}

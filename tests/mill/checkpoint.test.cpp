// Restart checkpoints (io/checkpoint.hpp): a small mill saved after N steps and restored into a
// freshly built simulation continues bitwise like the original; truncated, corrupt and foreign
// checkpoints are refused with the file named.
#include "cdbcm/io/checkpoint.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cdbcm/mill/sample_builder.hpp"
#include "mill_support.hpp"

using namespace cdbcm;

namespace {
// The small mill of the mill tests with weak cells, so that bonds break within the few hundred
// steps of the test.
mill::mill_config weak_small_mill() {
  mill::mill_config c = testing::small_mill();
  c.material.c_n = 2e3;
  return c;
}

using mill_sim = simulation<mill::mill_simulation_config>;

// Everything observable after a step, as bytes.
std::string snapshot(const mill_sim& sim) {
  std::string s;
  const auto put = [&](const void* p, std::size_t n) { s.append(static_cast<const char*>(p), n); };
  const auto& b = sim.bodies();
  for (body::body_index k = 0; k < b.size(); ++k) {
    const geometry::vec2 x = b.position(k), v = b.velocity(k);
    const double q[6] = {x.x(), x.y(), b.angle(k), v.x(), v.y(), b.omega(k)};
    put(q, sizeof q);
  }
  for (const auto& c : sim.contacts()) {
    const double r[2] = {c.r_t, c.r_n};
    put(r, sizeof r);
  }
  for (const auto& e : sim.breakage_events()) {
    const double t[3] = {e.time, e.position.x(), e.position.y()};
    put(t, sizeof t);
    const std::uint32_t ids[4] = {e.cell_i, e.cell_j, e.bond, static_cast<std::uint32_t>(e.mode)};
    put(ids, sizeof ids);
  }
  const double t = sim.time();
  put(&t, sizeof t);
  return s;
}

std::string save(const mill::mill_sample<>& s, std::string_view fingerprint) {
  io::checkpoint_writer w(fingerprint);
  w.io(s.sim);
  w.io(s.particles);
  w.io(s.balls);
  return w.contents();
}

void load(mill::mill_sample<>& s, io::checkpoint_reader& r) {
  r.io(s.sim);
  r.io(s.particles);
  r.io(s.balls);
  r.finish();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const input_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("the archive round-trips scalars, vectors, nested vectors and strings") {
  io::checkpoint_writer w("fp");
  const double x = -1.5;
  const std::vector<int> v{1, 2, 3};
  const std::vector<std::vector<double>> vv{{}, {1.0}, {2.0, 3.0}};
  const std::string text = "hello\0world";
  w.io(x);
  w.io(v);
  w.io(vv);
  w.io(text);
  io::checkpoint_reader r(w.contents(), "memory", "fp");
  double x2 = 0;
  std::vector<int> v2{9};
  std::vector<std::vector<double>> vv2;
  std::string t2;
  r.io(x2);
  r.io(v2);
  r.io(vv2);
  r.io(t2);
  r.finish();
  CHECK(x2 == x);
  CHECK(v2 == v);
  CHECK(vv2 == vv);
  CHECK(t2 == text);
}

TEST_CASE("a restored mill continues bitwise like the uninterrupted one") {
  const mill::mill_config c = weak_small_mill();
  auto a = mill::build_sample(c);
  constexpr int n = 300;
  for (int k = 0; k < n; ++k) a.sim.step();
  const std::string fingerprint = "small mill";
  const std::string file = save(a, fingerprint);
  const std::size_t events_at_save = a.sim.breakage_events().size();

  // The test means something only if bonds break after the checkpoint: the reference runs at least
  // 300 steps and on until 50 steps after the first breakage event past the save (at most 4000;
  // which step breaks first depends on the trajectory, which any change of the arithmetic moves).
  constexpr int at_least = 300, at_most = 4000, after_event = 50;
  std::vector<std::string> reference;
  std::vector<std::uint32_t> fragments;
  int m = 0, first_event = -1;
  for (; m < at_most && (m < at_least || first_event < 0 || m < first_event + after_event); ++m) {
    a.sim.step();
    if (a.sim.breakage_events().size() > events_at_save) {
      a.particles.update(a.sim);
      if (first_event < 0) first_event = m;
    }
    reference.push_back(snapshot(a.sim));
    fragments.push_back(a.particles.measure(a.sim).fragments);
  }
  CHECK(a.sim.breakage_events().size() > events_at_save);
  MESSAGE("events at save ", events_at_save, ", at end ", a.sim.breakage_events().size(), " after ", m,
          " steps; checkpoint ", file.size(), " bytes");

  // A fresh build without settling: every state comes from the checkpoint.
  auto b = mill::build_sample(c, {}, false);
  io::checkpoint_reader r(file, "memory", fingerprint);
  load(b, r);
  CHECK(b.sim.step_count() == static_cast<std::uint64_t>(n));
  CHECK(b.balls == a.balls);
  bool all_equal = true;
  for (int k = 0; k < m; ++k) {
    b.sim.step();
    if (b.sim.breakage_events().size() > events_at_save) b.particles.update(b.sim);
    if (snapshot(b.sim) != reference[static_cast<std::size_t>(k)] ||
        b.particles.measure(b.sim).fragments != fragments[static_cast<std::size_t>(k)]) {
      all_equal = false;
      FAIL_CHECK("trajectories differ at step ", n + k);
      break;
    }
  }
  CHECK(all_equal);
}

TEST_CASE("truncated, corrupt and foreign checkpoints are refused, naming the file") {
  const mill::mill_config c = weak_small_mill();
  auto a = mill::build_sample(c, {}, false);
  for (int k = 0; k < 5; ++k) a.sim.step();
  const std::string good = save(a, "run A");
  const auto dir = std::filesystem::temp_directory_path() / "cdbcm_checkpoint_test";
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& bytes) {
    const auto p = dir / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  };
  auto fresh = mill::build_sample(c, {}, false);
  const auto try_load = [&](const std::filesystem::path& p, std::string_view fp) {
    return error_of([&] {
      io::checkpoint_reader r(p, fp);
      load(fresh, r);
    });
  };

  CHECK(try_load(write("good.bin", good), "run A").empty());

  for (const std::size_t keep : {std::size_t{0}, std::size_t{20}, good.size() / 2, good.size() - 1}) {
    const std::string msg = try_load(write("truncated.bin", good.substr(0, keep)), "run A");
    CAPTURE(keep);
    CHECK(msg.find("truncated.bin") != std::string::npos);
    CHECK(msg.find("truncated") != std::string::npos);
  }
  for (const std::size_t at : {std::size_t{3}, std::size_t{40}, good.size() / 2, good.size() - 3}) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    const std::string msg = try_load(write("flipped.bin", bad), "run A");
    CAPTURE(at);
    CHECK(msg.find("flipped.bin") != std::string::npos);
    CHECK((msg.find("corrupt") != std::string::npos || msg.find("magic") != std::string::npos));
  }
  {
    const std::string msg = try_load(write("other.bin", good), "run B");
    CHECK(msg.find("other.bin") != std::string::npos);
    CHECK(msg.find("another run") != std::string::npos);
  }
  {
    // Same fingerprint text, but a simulation with another time step: the parameters differ.
    mill::mill_config c2 = c;
    c2.numerics.time_step = 4e-5;
    auto other = mill::build_sample(c2, {}, false);
    const std::string msg = error_of([&] {
      io::checkpoint_reader r(write("dt.bin", good), "run A");
      load(other, r);
    });
    CHECK(msg.find("dt.bin") != std::string::npos);
    CHECK(msg.find("simulation parameters") != std::string::npos);
  }
  CHECK(error_of([&] { io::checkpoint_reader r(dir / "missing.bin", "run A"); }).find("missing.bin") !=
        std::string::npos);
  std::filesystem::remove_all(dir);
}

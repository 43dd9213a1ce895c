#include "cdbcm/solver/delassus_nlgs.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include "cdbcm/io/fc2d_reader.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/solver/natural_map_error.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"
#include "delassus_test_problems.hpp"

// Counts every allocation of the test binary, to show that sweeps allocate nothing. Every
// unaligned form is replaced, since sanitizers check that each pointer goes back to the
// family that made it, and all pair malloc with free; they stay out of line so that GCC's
// new/delete matching, which cannot see through them, does not flag inlined uses.
namespace {
std::atomic<long> allocations{0};
}
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
// clang-format off
[[gnu::noinline]] void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++allocations;
  return std::malloc(size == 0 ? 1 : size);
}
[[gnu::noinline]] void* operator new[](std::size_t size) { return operator new(size); }
[[gnu::noinline]] void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept { return operator new(size, t); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
// clang-format on
#pragma GCC diagnostic pop

using cdbcm::input_error;
using cdbcm::laws::impulse2;
using namespace cdbcm::solver;

namespace {

const std::filesystem::path data_dir = std::filesystem::path(CDBCM_SOURCE_DIR) / "tests" / "data" / "fc2d";

const char* const suite[] = {
    "FC2D_SliderCrankLagrangian00000",     "FC2D_SliderCrankLagrangian00001",
    "FrictionContactProblem00031",         "FrictionContactProblem00071",
    "FrictionContactProblem00374",         "FrictionContactProblem00394",
    "fc2d_granularflowonwall_00667_00000", "fc2d_granularflowonwall_02020_00213",
};

template <class Order>
void solves_the_whole_suite(velocity_update update) {
  delassus_nlgs_options o;  // defaults: tolerance 1e-5, 10000 sweeps
  o.update = update;
  for (const char* name : suite) {
    CAPTURE(name);
    const auto f = cdbcm::io::read_fc2d(data_dir / (std::string(name) + ".dat"));
    const auto result = solve_delassus_nlgs(f.problem, o, Order{});
    CHECK(result.converged);
    CHECK(result.iterations <= o.max_iterations);
    // Judged again from scratch by the error function alone (u recomputed from W, q).
    const double error = natural_map_error(f.problem, result.r);
    CHECK(error <= 1e-5);
    CHECK(error == doctest::Approx(result.error).epsilon(1e-9));
    CHECK(result.solve_seconds >= 0);
  }
}

}  // namespace

TEST_SUITE("solver/delassus_nlgs") {
  TEST_CASE("shuffled (default): every FC2D file reaches natural-map error 1e-5") {
    solves_the_whole_suite<sweep::shuffled>(velocity_update::incremental);
  }
  TEST_CASE("shuffled with b recomputed from the block rows: every FC2D file reaches 1e-5") {
    solves_the_whole_suite<sweep::shuffled>(velocity_update::row_recompute);
  }
  TEST_CASE("forward: every FC2D file reaches natural-map error 1e-5") {
    solves_the_whole_suite<sweep::forward>(velocity_update::incremental);
  }
  TEST_CASE("alternating: every FC2D file reaches natural-map error 1e-5") {
    solves_the_whole_suite<sweep::alternating>(velocity_update::incremental);
  }

  TEST_CASE("a single contact is solved exactly by one sweep") {
    delassus_problem p;
    p.W = delassus_matrix::from_entries(1, {{0, 0, {1, 0, 0, 1}}});
    p.q = {{2, -1}};  // slides: r = (-0.5, 1) for mu = 0.5
    p.mu = {0.5};
    delassus_nlgs_options o;
    o.check_every = 1;
    const auto result = solve_delassus_nlgs(p, o);
    CHECK(result.converged);
    CHECK(result.iterations == 1);
    CHECK(result.r[0].t == doctest::Approx(-0.5).epsilon(1e-15));
    CHECK(result.r[0].n == doctest::Approx(1.0).epsilon(1e-15));
    CHECK(result.error <= 1e-15);
  }

  TEST_CASE_TEMPLATE("constructed coupled problems converge to a tight tolerance", Order, sweep::shuffled,
                     sweep::forward, sweep::alternating) {
    cdbcm::rng g(5);
    delassus_nlgs_options o;
    o.tolerance = 1e-10;
    for (int trial = 0; trial < 50; ++trial) {
      const auto c = cdbcm::test::construct(g, 2 + g.below(10), 0.5);
      const auto result = solve_delassus_nlgs(c.p, o, Order{});
      CHECK(result.converged);
      CHECK(natural_map_error(c.p, result.r) <= 1e-10);
    }
  }

  TEST_CASE("frictionless constructed problems: the unique solution is recovered") {
    // mu = 0 makes the problem a convex QP with W positive definite (eigenvalues in
    // [0.5, ~4]): one solution, and an error of 1e-12 |q| bounds |r - r*| by ~1e-11 |q|.
    cdbcm::rng g(8);
    delassus_nlgs_options o;
    o.tolerance = 1e-12;
    for (int trial = 0; trial < 30; ++trial) {
      const auto c = cdbcm::test::construct(g, 2 + g.below(10), 0.0);
      const auto result = solve_delassus_nlgs(c.p, o);
      REQUIRE(result.converged);
      const double scale = velocity_norm(c.p.q);
      for (std::size_t k = 0; k < c.r.size(); ++k) {
        CHECK(std::abs(result.r[k].n - c.r[k].n) <= 1e-9 * scale);
        CHECK(std::abs(result.r[k].t) <= 1e-9 * scale);
      }
    }
  }

  TEST_CASE("a nonsymmetric diagonal block still converges to the exact solution") {
    // Antisymmetric part +-0.05 in W_00: the symmetric part goes to the local solver and the
    // rest into b, so the fixed point solves the full W.
    delassus_problem p;
    p.W = delassus_matrix::from_entries(2, {{0, 0, {2, 0.35, 0.25, 1.5}},
                                            {0, 1, {0.1, 0.2, 0, 0.3}},
                                            {1, 0, {0.1, 0, 0.2, 0.3}},
                                            {1, 1, {1.8, 0, 0, 1.2}}});
    p.q = {{0.4, -1}, {-0.3, -0.8}};
    p.mu = {0.3, 0.9};
    delassus_nlgs_options o;
    o.tolerance = 1e-13;
    const auto result = solve_delassus_nlgs(p, o);
    CHECK(result.converged);
    CHECK(natural_map_error(p, result.r) <= 1e-13);
  }

  TEST_CASE("the shuffled order is reproducible and the update modes agree") {
    const auto f = cdbcm::io::read_fc2d(data_dir / "FrictionContactProblem00071.dat");
    const auto a = solve_delassus_nlgs(f.problem);
    const auto b = solve_delassus_nlgs(f.problem);
    CHECK(a.iterations == b.iterations);
    bool identical = true;
    for (std::size_t c = 0; c < a.r.size(); ++c)
      identical = identical && a.r[c].t == b.r[c].t && a.r[c].n == b.r[c].n;
    CHECK(identical);
    delassus_nlgs_options rows;
    rows.update = velocity_update::row_recompute;
    const auto r = solve_delassus_nlgs(f.problem, rows);
    // Same iterates in exact arithmetic; only round-off separates the two.
    CHECK(r.iterations == a.iterations);
    CHECK(r.error == doctest::Approx(a.error).epsilon(1e-6));
  }

  TEST_CASE_TEMPLATE(
      "with the default check every sweep, solve() stops at the first sweep that reaches the "
      "tolerance",
      Order, sweep::forward, sweep::shuffled) {
    // The check reads the kept u = W r + q; this replays the same sweeps with u recomputed
    // from scratch after each one, and the stopping sweep and the error must be the same.
    for (const char* name : {"FC2D_SliderCrankLagrangian00001", "FrictionContactProblem00071",
                             "fc2d_granularflowonwall_02020_00213"}) {
      CAPTURE(name);
      const auto f = cdbcm::io::read_fc2d(data_dir / (std::string(name) + ".dat"));
      const delassus_nlgs_options o;
      REQUIRE(o.check_every == 1);
      const auto result = solve_delassus_nlgs(f.problem, o, Order{});
      REQUIRE(result.converged);
      delassus_nlgs<Order> replay(f.problem, o);
      replay.reset();
      int first = 0;
      double error = replay.residual().error();
      while (!(error <= o.tolerance) && first < o.max_iterations) {
        replay.sweep();
        ++first;
        error = replay.residual().error();
      }
      CHECK(result.iterations == first);
      CHECK(result.error == doctest::Approx(error).epsilon(1e-9));
    }
  }

  TEST_CASE("a fresh solver can sweep without reset(), and a solved start needs no sweep") {
    const auto f = cdbcm::io::read_fc2d(data_dir / "FrictionContactProblem00071.dat");
    delassus_nlgs<sweep::forward> s(f.problem);
    s.sweep();  // makes the column-major copy itself
    CHECK(s.sweeps() == 1);
    CHECK(std::isfinite(s.residual().error()));
    // |q| ~ 4e-18: r = 0 already has an absolute error far below 1e-5.
    const auto rest = cdbcm::io::read_fc2d(data_dir / "fc2d_granularflowonwall_00667_00000.dat");
    const auto result = solve_delassus_nlgs(rest.problem);
    CHECK(result.converged);
    CHECK(result.iterations == 0);
    CHECK(result.error == natural_map_error(rest.problem, result.r));
  }

  TEST_CASE("a warm start at the solution costs no sweep") {
    const auto f = cdbcm::io::read_fc2d(data_dir / "FrictionContactProblem00071.dat");
    const auto cold = solve_delassus_nlgs(f.problem);
    REQUIRE(cold.converged);
    const auto warm = solve_delassus_nlgs(f.problem, {}, sweep::shuffled{}, cold.r);
    CHECK(warm.converged);
    CHECK(warm.iterations == 0);
    CHECK(warm.error == cold.error);
  }

  TEST_CASE("the sweep cap is honoured and reported as not converged") {
    const auto f = cdbcm::io::read_fc2d(data_dir / "fc2d_granularflowonwall_02020_00213.dat");
    delassus_nlgs_options o;
    o.max_iterations = 3;
    const auto result = solve_delassus_nlgs(f.problem, o);
    CHECK_FALSE(result.converged);
    CHECK(result.iterations == 3);
    CHECK(result.error > 1e-5);
    CHECK(result.error == doctest::Approx(natural_map_error(f.problem, result.r)).epsilon(1e-12));
  }

  TEST_CASE("focused passes: every FC2D file reaches 1e-5, the granular flow in a fraction of the sweeps") {
    delassus_nlgs_options o;
    o.focus_sweeps = 100;
    for (const char* name : suite) {
      CAPTURE(name);
      const auto f = cdbcm::io::read_fc2d(data_dir / (std::string(name) + ".dat"));
      const auto result = solve_delassus_nlgs(f.problem, o, sweep::forward{});
      CHECK(result.converged);
      CHECK(natural_map_error(f.problem, result.r) <= 1e-5);
    }
    // The 2020-contact flow: measured 73 sweeps and 195 100 pass visits (170 sweep-equivalents)
    // against 806 sweeps in storage order without the passes.
    const auto flow = cdbcm::io::read_fc2d(data_dir / "fc2d_granularflowonwall_02020_00213.dat");
    const auto plain = solve_delassus_nlgs(flow.problem, {}, sweep::forward{});
    const auto focused = solve_delassus_nlgs(flow.problem, o, sweep::forward{});
    REQUIRE(plain.converged);
    REQUIRE(focused.converged);
    CHECK(plain.focus_visits == 0);
    const double equivalents = focused.iterations + static_cast<double>(focused.focus_visits) / 2020.0;
    CHECK(equivalents < 0.4 * plain.iterations);
  }

  TEST_CASE(
      "focused passes need the incremental update, a threshold above 0 and at most 1, a relaxation between 0 "
      "and 2, named by option") {
    const auto f = cdbcm::io::read_fc2d(data_dir / "FrictionContactProblem00071.dat");
    delassus_nlgs_options o;
    o.focus_sweeps = 10;
    o.update = velocity_update::row_recompute;
    CHECK_THROWS_WITH_AS(solve_delassus_nlgs(f.problem, o), doctest::Contains("focus_sweeps"), input_error);
    o.update = velocity_update::incremental;
    o.focus_threshold = 0;
    CHECK_THROWS_WITH_AS(solve_delassus_nlgs(f.problem, o), doctest::Contains("focus_threshold"),
                         input_error);
    o.focus_threshold = 0.01;
    o.focus_relaxation = 2;
    CHECK_THROWS_WITH_AS(solve_delassus_nlgs(f.problem, o), doctest::Contains("focus_relaxation"),
                         input_error);
  }

  TEST_CASE("over- and under-relaxation also converge") {
    const auto f = cdbcm::io::read_fc2d(data_dir / "FrictionContactProblem00071.dat");
    for (const double omega : {0.7, 1.3}) {
      CAPTURE(omega);
      delassus_nlgs_options o;
      o.relaxation = omega;
      const auto result = solve_delassus_nlgs(f.problem, o);
      CHECK(result.converged);
      CHECK(natural_map_error(f.problem, result.r) <= 1e-5);
    }
  }

  TEST_CASE("sweeps and residual evaluations allocate nothing") {
    {  // control: the counter does see allocations
      const long before = allocations.load();
      // A direct call: Clang may elide the allocation of a new-expression (or of a vector that is
      // never read), which would make this control fail for the wrong reason.
      void* p = ::operator new(100 * sizeof(int));
      CHECK(allocations.load() > before);
      ::operator delete(p);
    }
    const auto f = cdbcm::io::read_fc2d(data_dir / "fc2d_granularflowonwall_02020_00213.dat");
    for (const auto update : {velocity_update::incremental, velocity_update::row_recompute}) {
      delassus_nlgs_options o;
      o.update = update;
      delassus_nlgs<sweep::shuffled> shuffled(f.problem, o);
      delassus_nlgs<sweep::alternating> alternating(f.problem, o);
      shuffled.reset();
      alternating.reset();
      const long before = allocations.load();
      for (int k = 0; k < 20; ++k) {
        shuffled.sweep();
        alternating.sweep();
      }
      const double e = shuffled.residual().error() + alternating.residual().error();
      const long after = allocations.load();
      CHECK(after == before);
      CHECK(std::isfinite(e));
    }
  }

  TEST_CASE("solve() allocates its result only, and the column copy only when a second sweep is needed") {
    const auto count = [](auto&& f) {
      const long before = allocations.load();
      f();
      return allocations.load() - before;
    };
    // One sweep solves FrictionContactProblem00374 (28 contacts, dense W): done from the rows.
    const auto one = cdbcm::io::read_fc2d(data_dir / "FrictionContactProblem00374.dat");
    delassus_nlgs<sweep::forward> a(one.problem);
    delassus_nlgs_result ra;
    CHECK(count([&] { ra = a.solve(); }) == 1);  // the vector of impulses returned
    REQUIRE(ra.converged);
    CHECK(ra.iterations == 1);
    CHECK(count([&] { a.sweep(); }) > 0);  // the copy is made only now
    // 31 sweeps on FrictionContactProblem00071: the first solve makes the copy, later ones not.
    const auto many = cdbcm::io::read_fc2d(data_dir / "FrictionContactProblem00071.dat");
    delassus_nlgs<sweep::forward> b(many.problem);
    delassus_nlgs_result rb;
    CHECK(count([&] { rb = b.solve(); }) > 1);
    REQUIRE(rb.iterations > 1);
    CHECK(count([&] { rb = b.solve(); }) == 1);
    CHECK(rb.converged);
  }

  TEST_CASE("bad options and ill-posed problems are input errors naming the field") {
    delassus_problem p;
    p.W = delassus_matrix::from_entries(2, {{0, 0, {1, 0, 0, 1}}, {0, 1, {0.1, 0, 0, 0.1}}});
    p.q = {{0, -1}, {0, -1}};
    p.mu = {0.3, 0.3};
    CHECK_THROWS_WITH_AS(delassus_nlgs<>{p}, doctest::Contains("W block (1, 1)"), input_error);
    p.W = delassus_matrix::from_entries(2, {{0, 0, {1, 0, 0, 1}}, {1, 1, {1, 2, 2, 1}}});  // indefinite
    CHECK_THROWS_WITH_AS(delassus_nlgs<>{p}, doctest::Contains("positive definite"), input_error);
    p.W = delassus_matrix::from_entries(2, {{0, 0, {1, 0, 0, 1}}, {1, 1, {1, 0, 0, 1}}});
    CHECK_NOTHROW(delassus_nlgs<>{p});
    const auto build = [&p](auto change) {
      delassus_nlgs_options o;
      change(o);
      const delassus_nlgs<> solver(p, o);
    };
    CHECK_THROWS_WITH_AS(build([](auto& o) { o.check_every = 0; }), doctest::Contains("check_every"),
                         input_error);
    CHECK_THROWS_WITH_AS(build([](auto& o) { o.refresh_every = 0; }), doctest::Contains("refresh_every"),
                         input_error);
    CHECK_THROWS_WITH_AS(build([](auto& o) { o.relaxation = 2; }), doctest::Contains("relaxation"),
                         input_error);
    CHECK_THROWS_WITH_AS(build([](auto& o) { o.tolerance = -1; }), doctest::Contains("tolerance"),
                         input_error);
    CHECK_THROWS_WITH_AS(build([](auto& o) { o.max_iterations = -1; }), doctest::Contains("max_iterations"),
                         input_error);
    const std::vector<impulse2> wrong_size(3);
    CHECK_THROWS_AS(solve_delassus_nlgs(p, {}, sweep::shuffled{}, wrong_size), input_error);
  }
}

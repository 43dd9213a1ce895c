// A step's contact problem as an assembled Delassus problem (solver/step_problem.hpp) and its
// FC2D text (io/fc2d_writer.hpp).
#include "cdbcm/solver/step_problem.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/io/fc2d_reader.hpp"
#include "cdbcm/io/fc2d_writer.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/delassus_nlgs.hpp"
#include "cdbcm/solver/natural_map_error.hpp"
#include "physics_support.hpp"

using namespace cdbcm;

namespace {
/// Four bodies and a ground slot, and six points between them in random frames and lever arms,
/// one against the ground, one with a positive gap, all with warm-start impulses.
struct random_rows {
  std::vector<body::body_velocity> bodies;
  std::vector<solver::contact_row> rows;
  std::vector<laws::signorini_coulomb::point_state> states;
  std::vector<std::uint32_t> active;
};

random_rows make_random_rows(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  random_rows s;
  for (int b = 0; b < 4; ++b)
    s.bodies.push_back({u(rng), u(rng), 10 * u(rng), 1 + 0.5 * u(rng), 100 + 50 * u(rng)});
  s.bodies.push_back({});  // the ground slot
  const std::uint32_t pairs[6][2] = {{0, 1}, {1, 2}, {2, 3}, {0, 2}, {3, 4}, {1, 3}};
  for (const auto& pr : pairs) {
    solver::contact_row c;
    c.i = pr[0];
    c.j = pr[1];
    const double angle = 3.14159 * u(rng);
    c.nx = std::cos(angle), c.ny = std::sin(angle);
    c.rti = 0.01 * u(rng), c.rni = 0.01 * u(rng), c.rtj = 0.01 * u(rng), c.rnj = 0.01 * u(rng);
    c.r_t = 1e-3 * u(rng), c.r_n = 1e-3 * (1 + u(rng));
    if (c.j == 4) c.wall_t = 0.3, c.wall_n = -0.1;
    set_delassus_block(c, s.bodies[c.i], s.bodies[c.j]);
    s.rows.push_back(c);
    s.states.push_back({0.3 + 0.1 * u(rng)});
  }
  s.rows[3].gap = 2e-6;           // predictive gap rule: the condition acts on u_n + g / h
  s.active = {5, 0, 3, 1, 4, 2};  // any order: the problem's contacts follow it
  // The velocities the solver starts from hold the warm start.
  for (const auto& c : s.rows) apply_impulse(c, s.bodies[c.i], s.bodies[c.j], c.r_t, c.r_n);
  return s;
}
}  // namespace

TEST_SUITE("solver/step_problem") {
  TEST_CASE("W r + q is the relative velocity the body-level impulses give, with the law's offset") {
    const double h = 1e-5;
    const laws::signorini_coulomb law;
    for (unsigned seed = 1; seed <= 5; ++seed) {
      CAPTURE(seed);
      const random_rows s = make_random_rows(seed);
      const solver::step_problem p = solver::assemble_step_problem<laws::signorini_coulomb>(
          s.rows, s.states, s.active, s.bodies, law, h, h);
      REQUIRE(p.problem.contacts() == 6);
      // Free velocities: the warm start taken out.
      std::vector<body::body_velocity> free = s.bodies;
      for (const auto& c : s.rows) apply_impulse(c, free[c.i], free[c.j], -c.r_t, -c.r_n);
      std::mt19937_64 rng(seed + 100);
      std::uniform_real_distribution<double> u(-1, 1);
      std::vector<laws::impulse2> r(6);
      for (auto& x : r) x = {1e-3 * u(rng), 1e-3 * u(rng)};
      std::vector<body::body_velocity> v = free;
      for (std::size_t k = 0; k < 6; ++k) {
        const auto& c = s.rows[s.active[k]];
        apply_impulse(c, v[c.i], v[c.j], r[k].t, r[k].n);
      }
      for (std::size_t k = 0; k < 6; ++k) {
        CAPTURE(k);
        const auto& c = s.rows[s.active[k]];
        const laws::velocity2 expected = solver::relative_velocity(c, v[c.i], v[c.j]);
        const double offset_n = c.gap > 0 ? c.gap / h : 0.0;
        const laws::velocity2 got = p.problem.W.row_times(k, r, p.problem.q[k]);
        // Sums of a few products of O(10) terms: round-off of 1e-14 m/s.
        CHECK(std::abs(got.t - expected.t) < 1e-12);
        CHECK(std::abs(got.n - (expected.n + offset_n)) < 1e-12);
        CHECK(p.start[k].t == c.r_t);
        CHECK(p.start[k].n == c.r_n);
        CHECK(p.problem.mu[k] == s.states[s.active[k]].mu);
        CHECK(p.row[k] == s.active[k]);
        // The assembled diagonal block is the row's own.
        const solver::block2 d = p.problem.W.diagonal(k);
        CHECK(std::abs(d.tt - c.w_tt) < 1e-12 * c.w_tt);
        CHECK(std::abs(d.nn - c.w_nn) < 1e-12 * c.w_nn);
        CHECK(std::abs(d.tn - c.w_tn) < 1e-12 * c.w_nn);
      }
    }
  }

  TEST_CASE("the FC2D text reads back as the same doubles") {
    const laws::signorini_coulomb law;
    const random_rows s = make_random_rows(7);
    const solver::step_problem p = solver::assemble_step_problem<laws::signorini_coulomb>(
        s.rows, s.states, s.active, s.bodies, law, 1e-5, 1e-5);
    const io::fc2d_file back = io::parse_fc2d(io::fc2d_text(p.problem), "written");
    CHECK(back.storage == io::fc2d_storage::sparse_block);
    REQUIRE(back.problem.contacts() == p.problem.contacts());
    REQUIRE(back.problem.W.block_count() == p.problem.W.block_count());
    for (std::size_t c = 0; c < p.problem.contacts(); ++c) {
      CHECK(back.problem.q[c].t == p.problem.q[c].t);
      CHECK(back.problem.q[c].n == p.problem.q[c].n);
      CHECK(back.problem.mu[c] == p.problem.mu[c]);
      for (std::size_t d = 0; d < p.problem.contacts(); ++d)
        CHECK(back.problem.W.block(c, d) == p.problem.W.block(c, d));
    }
  }

  TEST_CASE("a problem with a non-finite value is refused, naming it, and no file is written") {
    const laws::signorini_coulomb law;
    const random_rows s = make_random_rows(3);
    solver::step_problem p = solver::assemble_step_problem<laws::signorini_coulomb>(
        s.rows, s.states, s.active, s.bodies, law, 1e-5, 1e-5);
    p.problem.q[2].n = std::nan("");
    const auto path = std::filesystem::temp_directory_path() / "cdbcm_step_problem_refused.dat";
    std::filesystem::remove(path);
    CHECK_THROWS_WITH_AS(io::write_fc2d(path, p.problem), doctest::Contains("delassus_problem.q[2].n"),
                         input_error);
    CHECK_FALSE(std::filesystem::exists(path));
  }

  TEST_CASE("a step's exported problem is solved by the step's own impulses, and the FC2D solver agrees") {
    // Two squares on the ground and one across them, dropped from 50 um: a hyperstatic pile (two
    // points per side), h = 1e-3 s, solved to 1e-9 on velocities, at rest after the landing.
    auto params = testing::analytic_parameters(1e-3);
    simulation<> sim(params);
    sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
    const double a = 0.01;
    sim.add_body(testing::rectangle(a, a, {-0.0052, a / 2}), 2000);
    sim.add_body(testing::rectangle(a, a, {0.0052, a / 2}), 2000);
    sim.add_body(testing::rectangle(a, a, {0.0, 1.5 * a + 5e-5}), 2000);
    std::vector<solver::step_problem> seen;
    sim.contact_solver().on_problem = [&seen](const solver::step_problem& p) { seen.push_back(p); };
    step_report last;
    for (int step = 0; step < 20; ++step) last = sim.step();
    REQUIRE(seen.size() == 20);
    REQUIRE(last.solve.converged);
    const solver::step_problem& p = seen.back();
    REQUIRE(p.problem.contacts() >= 5);
    std::vector<laws::impulse2> r(p.problem.contacts());
    for (std::size_t k = 0; k < r.size(); ++k)
      r[k] = {sim.contacts()[p.row[k]].r_t, sim.contacts()[p.row[k]].r_n};
    // The body-level solve stopped at 1e-9 relative velocity change; on the same impulses the
    // natural-map error relative to |q| is of that order (measured 3.4e-11).
    CHECK(solver::natural_map_error(p.problem, r) < 1e-7);
    // The FC2D solver from zero finds a solution with the same weight carried by the ground:
    // the impulses are not unique (hyperstatic base), their resultant is.
    solver::delassus_nlgs_options options;
    options.tolerance = 1e-10;
    options.max_iterations = 200000;
    const auto fc2d = solver::solve_delassus_nlgs(p.problem, options);
    REQUIRE(fc2d.converged);
    double ground_body = 0, ground_fc2d = 0;
    for (std::size_t k = 0; k < r.size(); ++k) {
      const auto& c = sim.contacts()[p.row[k]];
      if (c.j != sim.bodies().ground()) continue;
      ground_body += r[k].n * c.ny + r[k].t * c.nx;
      ground_fc2d += fc2d.r[k].n * c.ny + fc2d.r[k].t * c.nx;
    }
    double weight = 0;
    for (body::body_index b = 0; b < 3; ++b) weight += sim.bodies().mass(b) * 9.81 * params.time_step;
    // At rest the ground carries the weight impulse over the step.
    CHECK(ground_body == doctest::Approx(weight).epsilon(1e-6));
    CHECK(ground_fc2d == doctest::Approx(weight).epsilon(1e-6));
  }
}

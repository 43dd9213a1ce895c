// Focused passes (solver/focused_passes.hpp): Gauss-Seidel sweeps plus extra passes over the points
// that carry the residual.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/chain_extrapolation.hpp"
#include "cdbcm/solver/natural_map_error.hpp"
#include "physics_support.hpp"

using namespace cdbcm;

namespace {
/// Thirty 1 cm squares side by side on the ground, and apart from them a column of six squares
/// under a block 1000 times denser: the residual of Gauss-Seidel sits in the column (the heavy
/// block's weight passed down one interface per sweep), the row converges at once.
simulation<> row_and_heavy_column(solver::solver_method method) {
  auto params = testing::analytic_parameters(1e-3);
  params.solver.tolerance = 1e-5;
  params.solver.max_iterations = 100000;
  params.solver.check_every = 5;
  params.solver.method = method;
  simulation<> sim(params);
  sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  const double a = 0.01;
  for (int k = 0; k < 30; ++k) sim.add_body(testing::rectangle(a, a, {(k + 0.5) * 1.02 * a, 0.5 * a}), 2030);
  for (int k = 0; k < 7; ++k)
    sim.add_body(testing::rectangle(a, a, {-0.05, (k + 0.5) * a}), k == 6 ? 2.03e6 : 2030);
  return sim;
}

/// Point visits of a solve: the full sweeps over the points swept, plus the focused passes.
double visits(const solver::solve_report& r) {
  return static_cast<double>(r.iterations) * (r.active_points - r.parked_points) +
         static_cast<double>(r.focus_visits);
}

/// Natural-map error (relative to |q|) of sim's current impulses on the exported problem sp.
double error_on(const solver::step_problem& sp, const simulation<>& sim) {
  std::vector<laws::impulse2> r(sp.problem.contacts());
  for (std::size_t k = 0; k < r.size(); ++k)
    r[k] = {sim.contacts()[sp.row[k]].r_t, sim.contacts()[sp.row[k]].r_n};
  return solver::natural_map_error(sp.problem, r);
}

/// The first step of the heavy column solved by the focused method with `tweak` applied to its
/// solver settings: the report, the natural-map error on its own step's problem (the same problem
/// whatever the settings: the same start and detection), and the least normal impulse returned.
struct column_solve {
  step_report report;
  double error = 0;
  double least_normal_impulse = 0;
  std::uint32_t passes_extrapolations = 0;  // as the passes counted them in the step's one solve
};
template <class Tweak>
column_solve solve_column(Tweak tweak) {
  auto sim = row_and_heavy_column(solver::solver_method::focused);
  auto params = sim.parameters().solver;
  tweak(params);
  sim.set_solver_parameters(params);
  std::vector<solver::step_problem> problems;
  sim.contact_solver().on_problem = [&problems](const solver::step_problem& p) { problems.push_back(p); };
  column_solve out;
  out.report = sim.step();
  REQUIRE(problems.size() == 1);
  REQUIRE(out.report.solve.converged);
  out.error = error_on(problems[0], sim);
  out.passes_extrapolations = sim.contact_solver().focus.extrapolations;
  out.least_normal_impulse = std::numeric_limits<double>::infinity();
  for (const auto& c : sim.contacts()) out.least_normal_impulse = std::min(out.least_normal_impulse, c.r_n);
  return out;
}
}  // namespace

TEST_SUITE("solver/focused") {
  TEST_CASE(
      "a heavy column beside a resting row: the same problem solved as well in a fraction of the visits") {
    auto reference = row_and_heavy_column(solver::solver_method::nlgs);
    auto focused = row_and_heavy_column(solver::solver_method::focused);
    std::vector<solver::step_problem> problems;
    const auto keep = [&problems](const solver::step_problem& p) { problems.push_back(p); };
    reference.contact_solver().on_problem = keep;
    focused.contact_solver().on_problem = keep;
    const step_report gs = reference.step();
    const step_report fo = focused.step();
    REQUIRE(problems.size() == 2);
    REQUIRE(gs.solve.converged);
    REQUIRE(fo.solve.converged);
    CHECK(gs.solve.focus_visits == 0);
    CHECK(fo.solve.focus_visits > 0);
    // Both solved the same problem (the same start, the same detection).
    const solver::delassus_problem& p = problems[0].problem;
    REQUIRE(problems[1].problem.contacts() == p.contacts());
    for (std::size_t c = 0; c < p.contacts(); ++c) CHECK(problems[1].problem.q[c].n == p.q[c].n);
    const double e_gs = error_on(problems[0], reference), e_fo = error_on(problems[0], focused);
    MESSAGE("visits: nlgs " << visits(gs.solve) << " in " << gs.solve.iterations << " sweeps, focused "
                            << visits(fo.solve) << " in " << fo.solve.iterations << " sweeps and "
                            << fo.solve.focus_visits << " pass visits; natural-map error " << e_gs << " and "
                            << e_fo);
    // Measured: 1.71e6 against 3.5e4 visits (23 070 sweeps against 105 and 26 780 pass visits,
    // over-relaxed by the default 1.3 while the solve progresses, the chain extrapolated; 3.0e5
    // without the extrapolation, 3.2e5 without either): the column is 14 of the 74 points, and the
    // passes go to it alone.
    CHECK(visits(fo.solve) < 0.3 * visits(gs.solve));
    // The same stopping test leaves errors of the same size on the same problem: measured 0.0090
    // and 0.0075 relative to |q| (the velocity test at 1e-5, with the light points' W R as its
    // scale, is loose on the heavy block).
    CHECK(e_fo < 1.5 * e_gs);
    CHECK(e_gs < 1.5 * e_fo);
  }

  TEST_CASE("over-relaxed passes converge the heavy column to the same problem's solution in fewer visits") {
    // The column's Gauss-Seidel error shrinks by about 1/(1 + m/M) per pass (M/m = 1000 at the
    // top); successive over-relaxation of the passes shortens that, and the solve still ends on a
    // plain sweep, so both stop at errors of the same size.
    REQUIRE(solver::solver_parameters{}.focus_relaxation == 1.3);  // the default
    const column_solve a = solve_column([](solver::solver_parameters& p) { p.focus_relaxation = 1.0; });
    const column_solve b = solve_column([](solver::solver_parameters&) {});
    MESSAGE("visits: w = 1 " << visits(a.report.solve) << ", w = 1.3 " << visits(b.report.solve)
                             << "; natural-map error " << a.error << " and " << b.error);
    // Measured (the chain extrapolated in both): 62 600 against 34 550 visits, errors 0.0071 and
    // 0.0064. Without the extrapolation 3.23e5 against 3.02e5, errors 0.0085 and 0.0075 (1.96e5 with
    // the passes relaxed throughout: on this column the stall rule returns to plain passes part-way,
    // as the largest |dU|^2 wanders while the block's weight goes down the column).
    CHECK(visits(b.report.solve) < visits(a.report.solve));
    CHECK(b.error < 1.5 * a.error);
    CHECK(a.error < 1.5 * b.error);
    // The returned impulses are admissible: a plain sweep was the last to touch them.
    CHECK(b.least_normal_impulse >= 0);
  }

  TEST_CASE("passes in every order the option offers solve the heavy column to errors of the same size") {
    // The order of the passes changes which admissible impulses a hyperstatic packing ends with
    // (docs/validation.md, "The order of the focused passes"), not whether the solve converges:
    // each order still ends on a plain sweep and meets the same test.
    std::vector<solver::step_problem> problems;
    const auto keep = [&problems](const solver::step_problem& p) { problems.push_back(p); };
    auto reference = row_and_heavy_column(solver::solver_method::nlgs);
    reference.contact_solver().on_problem = keep;
    const step_report gs = reference.step();
    REQUIRE(gs.solve.converged);
    const double e_gs = error_on(problems[0], reference);
    std::map<solver::focus_order, double> visits_of;
    for (const solver::focus_order order :
         {solver::focus_order::interleaved, solver::focus_order::alternating, solver::focus_order::flipped,
          solver::focus_order::per_selection, solver::focus_order::sweep, solver::focus_order::blocks,
          solver::focus_order::cycled}) {
      CAPTURE(static_cast<int>(order));
      auto sim = row_and_heavy_column(solver::solver_method::focused);
      auto params = sim.parameters();
      params.solver.focus_pass_order = order;
      params.solver.focus_extrapolation = 0;  // the orders alone (the extrapolation: the test below)
      sim.set_solver_parameters(params.solver);
      const step_report r = sim.step();
      REQUIRE(r.solve.converged);
      const double e = error_on(problems[0], sim);
      MESSAGE("order " << static_cast<int>(order) << ": " << visits(r.solve) << " visits, natural-map error "
                       << e);
      CHECK(r.solve.focus_visits > 0);
      visits_of[order] = visits(r.solve);
      // Measured: 0.18-0.23 of Gauss-Seidel's 1.71e6 visits, 0.31 for alternating (each reversal
      // undoes part of what the previous pass carried down the column).
      CHECK(visits(r.solve) < 0.4 * visits(gs.solve));
      CHECK(e < 1.5 * e_gs);
      CHECK(e_gs < 1.5 * e);
      for (const auto& c : sim.contacts()) CHECK(c.r_n >= 0);
    }
    // The option reaches the passes: reversing the order at every pass costs visits (measured
    // 5.31e5 against 3.02e5 interleaved), as on the mill's bed (docs/performance.md, "The order
    // of the passes").
    CHECK(visits_of[solver::focus_order::alternating] > 1.3 * visits_of[solver::focus_order::interleaved]);
  }

  TEST_CASE("chain extrapolation converges the heavy column to the same problem's solution in fewer visits") {
    // The column is one chain whose increments per group of passes shrink by a steady factor
    // (solver/chain_extrapolation.hpp): carried ahead by their geometric sum, the solve needs fewer
    // visits and still ends on a plain checked sweep, at an error of the same size.
    REQUIRE(solver::solver_parameters{}.focus_extrapolation == 20);  // the default
    const column_solve a = solve_column([](solver::solver_parameters& p) { p.focus_extrapolation = 0; });
    const column_solve b = solve_column([](solver::solver_parameters&) {});
    CHECK(a.report.solve.focus_extrapolations == 0);
    CHECK(b.report.solve.focus_extrapolations > 0);
    // The step's report counts each extrapolation once (with nothing locked the fragments' solve
    // once added the count twice).
    CHECK(b.report.solve.focus_extrapolations == b.passes_extrapolations);
    MESSAGE("visits: without " << visits(a.report.solve) << ", with " << visits(b.report.solve) << " ("
                               << b.report.solve.focus_extrapolations
                               << " extrapolations); natural-map error " << a.error << " and " << b.error);
    // Measured: 302 530 against 41 630 visits (139 chains extrapolated), errors 0.0069 and 0.0067; 34 550
    // visits when the wall points' tangential impulses were carried ahead too.
    CHECK(visits(b.report.solve) < 0.3 * visits(a.report.solve));
    CHECK(b.error < 1.5 * a.error);
    CHECK(a.error < 1.5 * b.error);
    CHECK(b.least_normal_impulse >= 0);
  }

  TEST_CASE(
      "chain extrapolation carries a chain by its geometric sum, only the normal impulse at the wall, and "
      "leaves a cohesive chain alone") {
    // Two 1 kg/m bodies and the ground: point 0 joins bodies 0 and 1, point 1 body 1 and the ground,
    // point 2 (a chain of its own) body 2 and the ground. The first group changes the impulses by c,
    // the second by c / 2: rho = 1/2, so the chain is carried on by c / 2 * rho / (1 - rho) = c / 2,
    // except the tangential impulse of point 1, which is on the ground (the friction a wall
    // mobilises is left to the passes).
    using law_type = laws::bonded_cell<>;
    const law_type law;
    std::vector<body::body_velocity> bodies(4);
    for (int b = 0; b < 3; ++b) bodies[b] = {0, 0, 0, 1.0, 2.0};  // slot 3 is the ground
    std::vector<solver::contact_row> rows(3);
    rows[0].i = 0;
    rows[0].j = 1;
    rows[1].i = 1;
    rows[1].j = 3;
    rows[2].i = 2;
    rows[2].j = 3;
    for (auto& c : rows) c.rni = 0.01;  // a lever arm, so that the impulse also turns the bodies
    std::vector<law_type::point_state> states(3, law.make_point_state(laws::pair_kind::between_bodies));
    states[2] = law.make_bond_point(0.001);  // point 2's chain holds an intact cohesive point
    const std::vector<std::uint32_t> hot{0, 1, 2};
    solver::chain_extrapolation_workspace work;
    solver::chain_extrapolation<law_type> chains(rows, states, bodies, hot, 20.0, work);
    const double c[3][2] = {{0.2, 1.0}, {-0.1, 2.0}, {0.3, 0.5}};
    chains.before_group();
    for (int p = 0; p < 3; ++p) {
      rows[p].r_t += c[p][0];
      rows[p].r_n += c[p][1];
    }
    CHECK(chains.after_group() == 0);  // nothing to compare the first change with
    chains.before_group();
    for (int p = 0; p < 3; ++p) {
      rows[p].r_t += 0.5 * c[p][0];
      rows[p].r_n += 0.5 * c[p][1];
    }
    const std::vector<body::body_velocity> before = bodies;
    CHECK(chains.after_group() == 1);  // the frictional chain only
    CHECK(rows[0].r_t == doctest::Approx(2.0 * c[0][0]).epsilon(1e-14));
    CHECK(rows[0].r_n == doctest::Approx(2.0 * c[0][1]).epsilon(1e-14));
    CHECK(rows[1].r_t == doctest::Approx(1.5 * c[1][0]).epsilon(1e-14));  // on the ground: not carried
    CHECK(rows[1].r_n == doctest::Approx(2.0 * c[1][1]).epsilon(1e-14));
    CHECK(rows[2].r_t == doctest::Approx(1.5 * c[2][0]).epsilon(1e-14));  // left as the passes left it
    CHECK(rows[2].r_n == doctest::Approx(1.5 * c[2][1]).epsilon(1e-14));
    // The bodies took the increments (c / 2 at each point, none tangential at point 1) as impulses:
    // body 1 the pull of point 0 and the push of point 1; body 2 nothing. With n = (0, 1) the
    // tangent is t = (-1, 0), so a tangential increment d_t moves body i by -d_t in x.
    const double d_n0 = 0.5 * c[0][1], d_n1 = 0.5 * c[1][1], d_t0 = 0.5 * c[0][0];
    CHECK(bodies[0].vx - before[0].vx == doctest::Approx(-d_t0).epsilon(1e-12));
    CHECK(bodies[1].vx - before[1].vx == doctest::Approx(d_t0).epsilon(1e-12));  // nothing from point 1
    CHECK(bodies[0].vy - before[0].vy == doctest::Approx(d_n0).epsilon(1e-12));
    CHECK(bodies[1].vy - before[1].vy == doctest::Approx(d_n1 - d_n0).epsilon(1e-12));
    CHECK(bodies[0].omega - before[0].omega == doctest::Approx(2.0 * 0.01 * d_n0).epsilon(1e-12));
    CHECK(bodies[2].vx == before[2].vx);
    CHECK(bodies[2].vy == before[2].vy);
    CHECK(bodies[3].vy == 0);  // the ground slot never moves
  }

  TEST_CASE("focused passes need a serial sweep order and valid settings, named by field") {
    auto params = testing::analytic_parameters(1e-3);
    params.solver.method = solver::solver_method::focused;
    params.solver.focus_sweeps = 0;
    CHECK_THROWS_WITH_AS(simulation<>{params}, doctest::Contains("solver.focus_sweeps"), input_error);
    params.solver.focus_sweeps = 50;
    params.solver.focus_threshold = 2;
    CHECK_THROWS_WITH_AS(simulation<>{params}, doctest::Contains("solver.focus_threshold"), input_error);
    params.solver.focus_threshold = 0.01;
    params.solver.focus_relaxation = 2;
    CHECK_THROWS_WITH_AS(simulation<>{params}, doctest::Contains("solver.focus_relaxation"), input_error);
    params.solver.focus_relaxation = 1.3;
    params.solver.focus_extrapolation = -1;
    CHECK_THROWS_WITH_AS(simulation<>{params}, doctest::Contains("solver.focus_extrapolation"), input_error);
  }
}

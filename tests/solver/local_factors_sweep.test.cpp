// The sweep with the law's step-constant quotients (laws/local_factors.hpp, requirement (10)):
// nlgs_solve takes them once per solve and every visit multiplies by them. The same scenes solved
// by a law that has them and by the same law without them must end at the same impulses.
#include <doctest/doctest.h>

#include <cmath>
#include <string_view>

#include "cdbcm/laws/local_factors.hpp"
#include "cdbcm/laws/signorini_coulomb.hpp"
#include "cdbcm/simulation.hpp"
#include "physics_support.hpp"

using namespace cdbcm;

namespace {
/// signorini_coulomb without requirement (10): every visit divides.
struct coulomb_dividing {
  static constexpr std::string_view name = "coulomb_dividing";
  using point_state = laws::signorini_coulomb::point_state;
  laws::signorini_coulomb law;
  point_state make_point_state(laws::pair_kind kind) const { return law.make_point_state(kind); }
  bool is_active(const laws::local_problem& p, const point_state& s) const { return law.is_active(p, s); }
  laws::local_solution solve_local(const laws::local_problem& p, const point_state& s) const {
    return law.solve_local(p, s);
  }
  void validate() const { law.validate(); }
};
static_assert(laws::ContactLaw<coulomb_dividing>);
static_assert(!laws::HasLocalFactors<coulomb_dividing>);
static_assert(laws::HasLocalFactors<laws::signorini_coulomb>);

struct dividing_config : default_config {
  using contact_law = coulomb_dividing;
};
struct factored_config : default_config {
  using contact_law = laws::signorini_coulomb;
};

/// Thirty 1 cm squares, tilted by up to 0.04 rad, dropped onto the ground from up to 0.5 mm, and a
/// column of six under a block 10 times denser: points close during the run, and the block loads
/// the column.
template <class Config>
simulation<Config> scene(solver::solver_method method) {
  auto params = testing::analytic_parameters(1e-3);
  params.solver.tolerance = 1e-7;
  params.solver.max_iterations = 100000;
  params.solver.check_every = 5;
  params.solver.method = method;
  simulation<Config> sim(params);
  sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  const double a = 0.01;
  for (int k = 0; k < 30; ++k)
    sim.add_body(
        testing::rectangle(a, a, {(k + 0.5) * 1.06 * a, 0.53 * a + 1e-4 * (k % 3)}, 0.02 * (k % 5 - 2)),
        2030);
  for (int k = 0; k < 7; ++k)
    sim.add_body(testing::rectangle(a, a, {-0.05, (k + 0.5) * 1.0001 * a}), k == 6 ? 2.03e4 : 2030);
  return sim;
}
}  // namespace

TEST_SUITE("solver/local_factors_sweep") {
  TEST_CASE("with the law's quotients taken once per solve, the sweeps end at the same impulses") {
    // The focused solve without and with chain extrapolation. An extrapolation's alignment test can
    // go either way for two iterates that differ by rounding, and it carries the chain by up to 20
    // times a group's change: the two solves then take different paths to the tolerance, and the
    // indeterminate part of the impulses (how a side's two points share its load) follows the
    // path. Measured in the -march=native -ffp-contract=fast build: per-point impulses 3e-5 of the
    // largest apart. So with extrapolation the test compares what the tolerance determines, the
    // bodies' positions, and the impulses only without it.
    struct variant {
      solver::solver_method method;
      double extrapolation;  // focus_extrapolation (the focused solve only)
    };
    for (const variant v :
         {variant{solver::solver_method::nlgs, 0.0}, variant{solver::solver_method::focused, 0.0},
          variant{solver::solver_method::focused, 20.0}}) {
      CAPTURE(static_cast<int>(v.method));
      CAPTURE(v.extrapolation);
      auto dividing = scene<dividing_config>(v.method);
      auto factored = scene<factored_config>(v.method);
      auto p = dividing.parameters().solver;
      p.focus_extrapolation = v.extrapolation;
      dividing.set_solver_parameters(p);
      factored.set_solver_parameters(p);
      const bool same_path = v.extrapolation == 0;  // exactly as set above
      double largest = 0;
      int open = 0, stick = 0, slide = 0;  // the local solve's cases met by the factored solve
      for (int step = 0; step < 20; ++step) {
        const step_report d = dividing.step();
        const step_report f = factored.step();
        REQUIRE(d.solve.converged);
        REQUIRE(f.solve.converged);
        REQUIRE(dividing.contacts().size() == factored.contacts().size());
        for (const laws::contact_status st : factored.contact_statuses()) {
          open += st == laws::contact_status::open;
          stick += st == laws::contact_status::stick;
          slide += st == laws::contact_status::slide_positive || st == laws::contact_status::slide_negative;
        }
        for (std::size_t c = 0; c < dividing.contacts().size(); ++c)
          largest = std::max(largest, std::abs(dividing.contacts()[c].r_n));
        // Both solves stop at the tolerance 1e-7 on the velocity change: the impulses agree to a
        // few times that, relative to the largest (the heavy block's weight over a step), whatever
        // the rounding of products against quotients did to the iterates.
        if (same_path) {
          for (std::size_t c = 0; c < dividing.contacts().size(); ++c) {
            CHECK(std::abs(factored.contacts()[c].r_n - dividing.contacts()[c].r_n) <= 1e-6 * largest);
            CHECK(std::abs(factored.contacts()[c].r_t - dividing.contacts()[c].r_t) <= 1e-6 * largest);
          }
        }
        // The positions: 1e-8 m, 1e-6 of a square's side and 1e-4 of the scene's smallest gaps.
        // Measured in the -march=native -ffp-contract=fast build with extrapolation (whose stall rule
        // changes where the two paths part): at most 2.7e-9 m.
        for (body::body_index b = 0; b < dividing.bodies().size(); ++b)
          CHECK((factored.bodies().position(b) - dividing.bodies().position(b)).norm() < 1e-8);
      }
      // The scene reaches every case of the local solve whose divisions the factors replace.
      CHECK(open > 0);
      CHECK(stick > 0);
      CHECK(slide > 0);
      // The bodies did not drift apart either: the heavy block's height to 1 nm.
      const auto top = static_cast<body::body_index>(dividing.bodies().size() - 1);
      CHECK(std::abs(factored.bodies().position(top).y() - dividing.bodies().position(top).y()) < 1e-9);
    }
  }
}

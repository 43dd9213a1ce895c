// The ball-mill sample builder: what it places matches the config, the sample settles, the
// pentagons become bonded cells, and impossible inputs are refused before any work.
#include "cdbcm/mill/sample_builder.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "cdbcm/solver/sweep/alternating.hpp"
#include "mill_support.hpp"

using namespace cdbcm;

using testing::small_mill;

TEST_CASE("the builder places what the config asks for and tessellates it into bonded cells") {
  const mill::mill_config c = small_mill();
  const auto s = mill::build_sample(c);
  const auto& r = s.report;
  CHECK(r.balls == 2);
  CHECK(s.balls.size() == 2);
  // Pentagons are added until V_p is reached: at most one largest pentagon too many.
  const double largest = mill::regular_polygon_area(5, c.powder.d_max);
  CHECK(r.powder_area >= c.powder.area);
  CHECK(r.powder_area < c.powder.area + largest);
  CHECK(r.ball_area ==
        doctest::Approx(2 * mill::regular_polygon_area(c.balls.sides, c.balls.diameter)).epsilon(1e-12));
  // About V_p / d_cell^2 cells (physics.md 5.1), and about two interfaces per cell.
  const double expected_cells = r.powder_area / (c.material.d_cell * c.material.d_cell);
  CHECK(std::abs(r.cells - expected_cells) < 0.15 * expected_cells);
  CHECK(r.bonds > r.cells);
  CHECK(r.bonds < 3 * r.cells);
  // The powder area of the cells is the pentagons' (tessellation conserves it).
  CHECK(s.particles.measure(s.sim).powder_area == doctest::Approx(r.powder_area).epsilon(1e-12));
  // Settled before the drum starts; the run starts at t = 0 with the drum turning.
  CHECK(r.settled);
  CHECK(r.settle_kinetic_ratio < mill::settle_kinetic_threshold);
  CHECK(s.sim.time() == 0.0);
  CHECK(s.sim.drums()[0].omega == doctest::Approx(mill::derive(c).omega));
  // Everything inside the drum (to within the settling's contact tolerance, a few micrometres).
  double outermost = 0;
  for (body::body_index b = 0; b < s.sim.bodies().size(); ++b)
    for (const auto& v : s.sim.bodies().world_polygon(b)) outermost = std::max(outermost, v.norm());
  CHECK(outermost < 0.5 * c.drum.diameter + 1e-5);
  // <d0> of the sample lies in the size range.
  CHECK(r.d0_number_mean > c.powder.d_min);
  CHECK(r.d0_number_mean < c.powder.d_max);
}

TEST_CASE("the same seed builds the same sample, another seed another") {
  mill::mill_config c = small_mill();
  c.output.settle_max_time = 0.06;
  const auto a = mill::build_sample(c, {}, false), b = mill::build_sample(c, {}, false);
  REQUIRE(a.sim.bodies().size() == b.sim.bodies().size());
  bool same = true;
  for (body::body_index k = 0; k < a.sim.bodies().size(); ++k)
    same = same && a.sim.bodies().position(k) == b.sim.bodies().position(k);
  CHECK(same);
  c.seed = 99;
  const auto other = mill::build_sample(c, {}, false);
  CHECK(other.report.powder_area != a.report.powder_area);
}

TEST_CASE("the settled sample does not depend on the run's solver tolerance or sweep cap") {
  // A study of the run's numerics must compare runs on the same samples: the settling solves at
  // its own tolerance and cap (mill::settle_tolerance, settle_max_iterations).
  mill::mill_config c = small_mill();
  c.output.settle_max_time = 0.06;
  c.numerics.tolerance = 1e-3;
  c.numerics.max_iterations = 50;
  const auto loose = mill::build_sample(c);
  c.numerics.tolerance = 1e-5;
  c.numerics.max_iterations = 5000;
  const auto tight = mill::build_sample(c);
  REQUIRE(loose.report.settle_steps > 0);
  CHECK(loose.report.settle_steps == tight.report.settle_steps);
  REQUIRE(loose.sim.bodies().size() == tight.sim.bodies().size());
  bool same = true;
  for (body::body_index k = 0; k < loose.sim.bodies().size(); ++k)
    same = same && loose.sim.bodies().position(k) == tight.sim.bodies().position(k);
  CHECK(same);
  // The run itself keeps its own numerics.
  CHECK(tight.sim.parameters().solver.tolerance == 1e-5);
  CHECK(tight.sim.parameters().solver.max_iterations == 5000);
}

TEST_CASE("balls or powder that cannot fit are refused with the quantity and the shortfall") {
  const auto refused = [](const mill::mill_config& c, const std::string& key) {
    try {
      (void)mill::build_sample(c, {}, false);
      FAIL("expected an input_error");
    } catch (const input_error& e) {
      CHECK(std::string(e.what()).find(key) != std::string::npos);
      CHECK(std::string(e.what()).find("short by") != std::string::npos);
    }
  };
  // 21 square "balls" of 8 mm pass the filling check (0.74 of the 4 cm drum with the powder) but
  // their circumscribed discs alone cover 0.84 of it, above max_placement_fraction.
  mill::mill_config c = small_mill();
  c.balls.count = 21;
  c.balls.sides = 4;
  refused(c, "balls.count");
  // Powder at 0.6 of the drum passes the filling check (0.85) but its pentagons' discs with the
  // balls' cover 0.87 of the drum.
  c = small_mill();
  c.powder.area = 0.6 * std::numbers::pi * 0.02 * 0.02;
  refused(c, "powder.area");
  // Just below the limit it is placed: the disc fraction 0.77 of the whole drum.
  c.powder.area = 0.52 * std::numbers::pi * 0.02 * 0.02;
  const auto s = mill::build_sample(c, {}, false);
  CHECK(s.report.placement_fraction > 0.75);
  CHECK(s.report.placement_fraction <= mill::max_placement_fraction);
  CHECK(s.report.max_overlap == 0.0);
}

TEST_CASE("the placement mixes the balls through the charge and leaves no overlap") {
  mill::mill_config c = mill::preset("ball_number_50");
  // A quarter of the drum area (7.5 cm drum), the same solid fraction: 50 balls of 7.5 mm
  // (D_drum / D_b = 10 as in the paper) and a quarter of the powder.
  c.drum.diameter = 0.075;
  c.balls.diameter = 0.0075;
  c.powder.area *= 0.25;
  const auto s = mill::build_sample(c, {}, false);
  const auto& r = s.report;
  CHECK(r.balls == 50);
  CHECK(r.max_overlap == 0.0);
  CHECK(r.max_wall_overlap <= 0.0);
  // The charge needs 0.70 of the drum in discs: the whole drum is used.
  CHECK(r.placement_fraction == doctest::Approx(0.70).epsilon(0.01));
  // Balls in the upper and the lower half of the charge, not only at the bottom.
  int upper = 0;
  for (const auto b : s.balls) upper += s.sim.bodies().position(b).y() > 0 ? 1 : 0;
  CHECK(upper > 10);
  CHECK(upper < 40);
}

TEST_CASE("a dense charge (the 50-ball case at reduced size) settles without deep overlaps") {
  // A ninth of the drum area (5 cm drum), the same solid fraction (0.64 of the drum): 50 balls
  // of 5 mm (D_drum / D_b = 10) and a ninth of the powder, about 85 pentagons.
  mill::mill_config c = mill::preset("ball_number_50");
  c.drum.diameter = 0.05;
  c.balls.diameter = 0.005;
  c.powder.area /= 9;
  c.output.settle_max_time = 1.0;
  const auto s = mill::build_sample(c);
  const auto& r = s.report;
  MESSAGE("settled in ", r.settle_time, " s (", r.settle_steps, " steps), phi_bed ", r.bed_packing_fraction,
          ", J_bed ", r.bed_filling_degree, ", deepest overlap ", r.max_overlap, " m, wall ",
          r.max_wall_overlap, " m");
  CHECK(r.settled);
  // The settled bed is denser than the placement (solids 0.64 of the drum, about 0.55 of the
  // region's discs) and looser than a crystal.
  CHECK(r.bed_packing_fraction > 0.7);
  CHECK(r.bed_packing_fraction < 0.9);
  // Bound: 1 % of the smallest pentagon (20 um, 4 % of a cell). The overlaps come from the
  // settling's capped solves (200 sweeps) under the weight of the bed, not from the placement
  // (which leaves none). The run's solver does not push an overlap apart (a point at a negative
  // gap only keeps u_n >= 0), so it stays until the bodies separate: 1 % of d_min keeps that error
  // on the contact geometry small beside the particle and below the alert distance (50 um), so the
  // point is detected from the first step. Measured at full scale: docs/mill.md, "Builds".
  CHECK(r.max_overlap < 0.01 * c.powder.d_min);
  CHECK(r.max_wall_overlap < 0.01 * c.powder.d_min);
}

TEST_CASE("build_sample_with runs the mill with a law and restitution rule of the caller's choice") {
  struct alternating_mill : mill::mill_simulation_config {
    using sweep_order = solver::sweep::alternating;
  };
  mill::mill_config c = small_mill();
  laws::bonded_cell<> law = mill::run_law(c);
  law.c_n = 3.5e6;
  restitution::weighted_mean rule;
  rule.e_n = 0.25;
  // The configuration's order is compiled in: numerics.sweep must name it, or the build is refused
  // before any work.
  CHECK_THROWS_WITH_AS(mill::build_sample_with<alternating_mill>(c, law, rule, {}, false),
                       doctest::Contains("numerics.sweep"), input_error);
  c.numerics.sweep = "alternating";
  const auto s = mill::build_sample_with<alternating_mill>(c, law, rule, {}, false);
  CHECK(s.sim.law().c_n == 3.5e6);
  CHECK(s.sim.restitution().e_n == 0.25);
  CHECK(s.report.bonds > 0);
  law.c_n = -1;
  CHECK_THROWS_WITH_AS(mill::build_sample_with<alternating_mill>(c, law, rule),
                       doctest::Contains("contact_law.c_n"), input_error);
}

TEST_CASE("the run's law takes the material keys, the drift correction among them") {
  mill::mill_config c = small_mill();
  c.material.c_n = 2e6;
  c.material.epsilon = 3e-6;
  c.material.drift_correction = 0;
  const laws::bonded_cell<> law = mill::run_law(c);
  CHECK(law.c_n == 2e6);
  CHECK(law.epsilon == 3e-6);
  CHECK(law.drift_correction == 0);
  CHECK(mill::run_law(small_mill()).drift_correction == laws::bonded_cell<>{}.drift_correction);
  CHECK(law.drift_at == laws::drift_stage::position);
  c.material.drift_stage = "envelope";
  CHECK(mill::run_law(c).drift_at == laws::drift_stage::envelope);
  c.material.drift_stage = "velocity";
  CHECK(mill::run_law(c).drift_at == laws::drift_stage::velocity);
}

TEST_CASE("the run's solver settings come from the config's numerics, the focused passes' included") {
  mill::mill_config c = small_mill();
  c.numerics.solver = "focused";
  c.numerics.focus_sweeps = 37;
  c.numerics.focus_threshold = 0.125;
  c.numerics.focus_relaxation = 1.25;
  c.numerics.focus_extrapolation = 7.5;
  c.numerics.park_open = 0;
  CHECK(mill::run_parameters(c).solver.focus_pass_order == solver::focus_order::blocks);  // the default
  c.numerics.focus_order = "sweep";
  const simulation_parameters p = mill::run_parameters(c);
  CHECK(p.solver.method == solver::solver_method::focused);
  CHECK(p.solver.focus_sweeps == 37);
  CHECK(p.solver.focus_threshold == 0.125);
  CHECK(p.solver.focus_relaxation == 1.25);
  CHECK(p.solver.focus_extrapolation == 7.5);
  CHECK(p.solver.focus_pass_order == solver::focus_order::sweep);
  CHECK_FALSE(p.solver.park_open);
  c.numerics.solver = "anderson";
  CHECK(mill::run_parameters(c).solver.method == solver::solver_method::anderson);
  c.numerics.solver = "nlgs";
  CHECK(mill::run_parameters(c).solver.method == solver::solver_method::nlgs);
}

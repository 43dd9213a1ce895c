#include "cdbcm/mill/mill_config.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

using cdbcm::input_error;
using cdbcm::mill::derive;
using cdbcm::mill::mill_config;
using cdbcm::mill::preset;
using cdbcm::mill::preset_names;

namespace {

// The error's text, or "" when c validates.
std::string validation_error(const mill_config& c) {
  try {
    c.validate();
  } catch (const input_error& e) {
    return e.what();
  }
  return "";
}

std::string field_of_error(const mill_config& c) {
  try {
    c.validate();
  } catch (const input_error& e) {
    return e.field();
  }
  return "";
}

bool contains(const std::string& text, std::string_view part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("the defaults are the paper's setup and validate") {
  const mill_config c;
  CHECK_NOTHROW(c.validate());
  CHECK(c.drum.diameter == 0.15);
  CHECK(c.drum.rpm == 50);
  const auto d = derive(c);
  CHECK(d.duration == doctest::Approx(60.0));  // 50 revolutions at 50 rpm [P]
  // physics.md section 6: Fr = 5.236^2 x 0.075 / 9.81 = 0.2096, 45.8 % of the critical speed.
  CHECK(std::abs(d.froude_number - 0.2096) < 1e-3);
  CHECK(d.omega == doctest::Approx(5.236).epsilon(1e-3));
  CHECK(d.critical_speed_fraction == doctest::Approx(0.458).epsilon(3e-3));
  CHECK(d.drum_area == doctest::Approx(1.767e-2).epsilon(1e-3));
}

TEST_CASE("ball area: 16-gon 3.0615 R^2 (0.975 of the disk), 1.89 kg/m for 15 mm") {
  const double r = 0.0075;
  CHECK(cdbcm::mill::regular_polygon_area(16, 2 * r) / (r * r) == doctest::Approx(3.0615).epsilon(1e-4));
  CHECK(cdbcm::mill::regular_polygon_area(16, 2 * r) / (std::numbers::pi * r * r) ==
        doctest::Approx(0.975).epsilon(1e-3));
  const auto d = derive(mill_config{});
  CHECK(d.ball_area == doctest::Approx(1.722e-4).epsilon(1e-3));
  CHECK(d.ball_mass == doctest::Approx(1.89).epsilon(3e-3));
}

TEST_CASE("powder area: A_ball(15 mm 16-gon) / 0.064375 ~ 2.68e-3 m^2, about 15 % of the drum") {
  const mill_config c;
  // physics.md: 2.68e-3 (16-gon), written 2.675e-3 in the filling-degree check.
  CHECK(c.powder.area == doctest::Approx(2.675e-3).epsilon(1e-3));
  const auto d = derive(c);
  CHECK(d.powder_area / d.drum_area == doctest::Approx(0.15).epsilon(0.02));
  CHECK(d.powder_mass == doctest::Approx(5.4).epsilon(0.01));  // "Powder mass 5.4 kg/m"
}

TEST_CASE("initial size moments of the distribution uniform by area on [2, 3] mm (physics.md 5.4)") {
  const auto d = derive(mill_config{});
  CHECK(std::abs(d.d0_number_mean - 2.43e-3) < 1e-5);
  CHECK(std::abs(d.d0_area_weighted - 2.5e-3) < 1e-5);
  // number mean = ln(1.5) / (1/2 - 1/3) mm, written out
  CHECK(d.d0_number_mean == doctest::Approx(1e-3 * std::log(1.5) / (0.5 - 1.0 / 3.0)));
  // a degenerate distribution has its one size as both means
  CHECK(cdbcm::mill::number_mean_size(0.002, 0.002) == 0.002);
  CHECK(cdbcm::mill::area_weighted_mean_size(0.002, 0.002) == 0.002);
}

TEST_CASE("system size of the paper: 750-770 pentagons, 1.07-1.10e4 cells") {
  const auto d = derive(mill_config{});
  CHECK(d.mean_particle_area == doctest::Approx(3.566e-6).epsilon(1e-3));  // 0.5944 x 6 mm^2
  CHECK(d.particles_expected >= 745);
  CHECK(d.particles_expected <= 770);
  CHECK(d.cells_expected >= 1.07e4);
  CHECK(d.cells_expected <= 1.10e4);
}

TEST_CASE("every preset validates") {
  CHECK(preset_names().size() == 11);
  for (const auto name : preset_names()) {
    CAPTURE(name);
    mill_config c;
    CHECK_NOTHROW(c = preset(name));
    CHECK_NOTHROW(c.validate());
  }
}

TEST_CASE("ball_number presets reproduce Table 2 case 2") {
  struct row {
    std::string_view name;
    int n_b;
    double vb_vp_column;
    double u;
  };
  // Table 2 of [P], ball-number case (paper-setup.json).
  const std::vector<row> rows = {{"ball_number_10", 10, 1.644, 7.728},
                                 {"ball_number_20", 20, 2.288, 3.864},
                                 {"ball_number_25", 25, 2.609, 3.091},
                                 {"ball_number_30", 30, 2.931, 2.576},
                                 {"ball_number_50", 50, 4.219, 1.546}};
  for (const auto& r : rows) {
    CAPTURE(r.name);
    const auto c = preset(r.name);
    const auto d = derive(c);
    CHECK(d.balls == r.n_b);
    CHECK(c.balls.diameter == 0.015);
    CHECK(d.table2_vb_vp_column == doctest::Approx(r.vb_vp_column).epsilon(0.01));
    CHECK(d.table2_U == doctest::Approx(r.u).epsilon(0.02));
    CHECK(d.drum_to_ball_diameter == doctest::Approx(10.0));
    CHECK(d.ball_to_d0 == doctest::Approx(6.0));
  }
}

TEST_CASE("ball_size presets: N_b D_b^2 constant with 35 balls at 15 mm, Table 2 case 1 ratios") {
  struct row {
    std::string_view name;
    double d_b;
    int n_b;
    double drum_to_ball;
    double ball_to_d0;
    double u;
  };
  // N_b from physics.md section 6; the diameter ratios and U from Table 2 of [P].
  const std::vector<row> rows = {{"ball_size_5mm", 0.005, 315, 30, 2, 2.313},
                                 {"ball_size_10mm", 0.010, 79, 15, 4, 2.405},
                                 {"ball_size_15mm", 0.015, 35, 10, 6, 2.208},
                                 {"ball_size_20mm", 0.020, 20, 7.5, 8, 2.306},
                                 {"ball_size_25mm", 0.025, 13, 6, 10, 2.026}};
  for (const auto& r : rows) {
    CAPTURE(r.name);
    const auto c = preset(r.name);
    const auto d = derive(c);
    CHECK(c.balls.diameter == r.d_b);
    CHECK(d.balls == r.n_b);
    CHECK(d.drum_to_ball_diameter == doctest::Approx(r.drum_to_ball));
    CHECK(d.ball_to_d0 == doctest::Approx(r.ball_to_d0));
    // The paper's U spreads from 2.03 to 2.41 around the constant-area value 2.208
    // (physics.md: measured or rounded per sample), so only 10 % here.
    CHECK(d.table2_U == doctest::Approx(r.u).epsilon(0.10));
    // The paper's printed 3.3 = 1 + V_b/V_p, at about 3.25 for 35 balls.
    CHECK(d.table2_vb_vp_column == doctest::Approx(3.3).epsilon(0.03));
  }
  const auto d15 = derive(preset("ball_size_15mm"));
  CHECK(d15.table2_U == doctest::Approx(2.208).epsilon(0.02));
  // physics.md: J = (35 x 1.722e-4 + 2.675e-3) / (0.8 x 1.767e-2) = 0.62, the paper's "0.6".
  CHECK(d15.filling_degree == doctest::Approx(0.62).epsilon(0.01));
}

TEST_CASE("a negative ball count takes the count from V_b / V_p") {
  mill_config c;
  c.balls.count = -1;
  // Table 2 rows 10 and 50: 1 + V_b/V_p = 1.644 and 4.219.
  c.balls.ball_to_powder_ratio = 0.644;
  CHECK(derive(c).balls == 10);
  c.balls.ball_to_powder_ratio = 3.219;
  CHECK(derive(c).balls == 50);
  CHECK_NOTHROW(c.validate());
  // The default ratio is the paper's printed 3.3 - 1 (36 balls of 15 mm; 35 is the count from U).
  c.balls.ball_to_powder_ratio = mill_config{}.balls.ball_to_powder_ratio;
  CHECK(derive(c).table2_vb_vp_column == doctest::Approx(3.3).epsilon(0.01));
}

TEST_CASE("demo: small drum at the paper's Froude number, tens of pentagons, a few balls") {
  const auto c = preset("demo");
  const auto d = derive(c);
  const auto paper = derive(mill_config{});
  CHECK(c.drum.diameter == 0.05);
  CHECK(d.froude_number == doctest::Approx(paper.froude_number).epsilon(1e-12));
  CHECK(c.drum.rpm == doctest::Approx(50 * std::sqrt(3.0)));
  CHECK(d.particles_expected >= 40);
  CHECK(d.particles_expected <= 60);
  CHECK(c.powder.d_min == 0.002);
  CHECK(c.powder.d_max == 0.003);
  CHECK(c.balls.diameter >= 0.008);
  CHECK(c.balls.diameter <= 0.010);
  CHECK(d.balls >= 2);
  CHECK(d.balls <= 6);
  CHECK(c.balls.density == 11000);
  CHECK(c.drum.revolutions == 2);
  CHECK(c.numerics.time_step == 5e-5);
  CHECK(c.material.d_cell == 5e-4);
  CHECK(d.filling_degree < 1);
  // The converged solve (a looser one breaks several times fewer interfaces), made affordable by
  // rigid fragments.
  CHECK(c.numerics.tolerance == 1e-4);
  CHECK(c.numerics.max_iterations == 1000);
  CHECK(c.numerics.fragments == "rigid");
  CHECK(c.numerics.sweep == "shuffled");
  CHECK(c.numerics.solver == "focused");
}

TEST_CASE("numerics.sweep names one of the shipped orders") {
  mill_config c;
  for (const auto name : cdbcm::solver::sweep::sweep_kind_names) {
    c.numerics.sweep = std::string(name);
    // The default solver's passes are serial: the parallel order goes with plain Gauss-Seidel.
    c.numerics.solver = name == "partitioned" ? "nlgs" : "focused";
    CHECK_NOTHROW(c.validate());
  }
  c.numerics.sweep = "random";
  CHECK(field_of_error(c) == "numerics.sweep");
  CHECK(contains(validation_error(c), "got \"random\""));
  CHECK(contains(validation_error(c), "\"partitioned\""));
}

TEST_CASE(
    "numerics.sweep = partitioned: sweep_parts in [1, 4096], sweep_threads in [0, 4096], and no anderson "
    "mixing or focused passes with it") {
  mill_config c;
  c.numerics.sweep = "partitioned";
  // The default solver, "focused", is serial: refused with the parallel order, naming the fix.
  CHECK(field_of_error(c) == "numerics.solver");
  CHECK(contains(validation_error(c), "set numerics.solver = \"nlgs\""));
  c.numerics.solver = "nlgs";
  CHECK_NOTHROW(c.validate());
  c.numerics.sweep_parts = 0;
  CHECK(field_of_error(c) == "numerics.sweep_parts");
  c.numerics.sweep_parts = 3;
  c.numerics.sweep_threads = -1;
  CHECK(field_of_error(c) == "numerics.sweep_threads");
  c.numerics.sweep_threads = 1;
  CHECK_NOTHROW(c.validate());
  c.numerics.solver = "subspace";
  CHECK_NOTHROW(c.validate());
  c.numerics.solver = "anderson";
  CHECK(field_of_error(c) == "numerics.solver");
  CHECK(contains(validation_error(c), "partitioned"));
  c.numerics.solver = "focused";
  CHECK(field_of_error(c) == "numerics.solver");
  CHECK(contains(validation_error(c), "serial order"));
  c.numerics.sweep = "shuffled_per_step";
  CHECK_NOTHROW(c.validate());
  c.numerics.solver = "anderson";
  CHECK_NOTHROW(c.validate());
}

TEST_CASE("unknown preset names the known ones") {
  try {
    (void)preset("ball_size_7mm");
    FAIL("no throw");
  } catch (const input_error& e) {
    CHECK(e.field() == "preset");
    const std::string what = e.what();
    CHECK(contains(what, "unknown preset 'ball_size_7mm'"));
    for (const auto name : preset_names()) CHECK(contains(what, name));
  }
}

TEST_CASE("for_each_field lists every key once") {
  mill_config c;
  std::set<std::string> keys;
  int count = 0;
  cdbcm::mill::for_each_field(c, [&](std::string_view group, std::string_view key, auto&) {
    ++count;
    keys.insert(std::string(group) + "." + std::string(key));
  });
  CHECK(count == 48);
  CHECK(keys.size() == 48);
  CHECK(keys.count("numerics.focus_relaxation") == 1);
  CHECK(keys.count("numerics.focus_extrapolation") == 1);
  CHECK(keys.count("numerics.focus_order") == 1);
  CHECK(keys.count("numerics.relock_steps") == 1);
  CHECK(keys.count("numerics.sweep") == 1);
  CHECK(keys.count("material.drift_correction") == 1);
  CHECK(keys.count("material.drift_stage") == 1);
  CHECK(keys.count(".seed") == 1);
}

TEST_CASE("every invalid field throws with its dotted key") {
  // NaN and -1 are outside the accepted range of every real field (all are >= 0).
  const mill_config base;
  std::vector<std::string> keys;
  cdbcm::mill::for_each_field(base, [&](std::string_view group, std::string_view key, const auto& member) {
    using T = std::remove_cvref_t<decltype(member)>;
    if constexpr (std::is_same_v<T, double>) keys.push_back(std::string(group) + "." + std::string(key));
  });
  CHECK(keys.size() == 30);
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), -1.0, std::numeric_limits<double>::infinity()}) {
    for (const auto& dotted : keys) {
      mill_config c;
      cdbcm::mill::for_each_field(c, [&](std::string_view group, std::string_view key, auto& member) {
        using T = std::remove_cvref_t<decltype(member)>;
        if constexpr (std::is_same_v<T, double>)
          if (std::string(group) + "." + std::string(key) == dotted) member = bad;
      });
      CAPTURE(dotted);
      CAPTURE(bad);
      CHECK(field_of_error(c) == dotted);
      CHECK(contains(validation_error(c), dotted));
    }
  }
}

TEST_CASE("range errors give the accepted range and the value") {
  mill_config c;
  c.material.alpha = 1.5;
  CHECK(field_of_error(c) == "material.alpha");
  CHECK(contains(validation_error(c), "[0, 1]"));
  CHECK(contains(validation_error(c), "1.5"));
  c = {};
  c.material.e_n = 1.01;
  CHECK(field_of_error(c) == "material.e_n");
  c = {};
  c.material.e_t = 2;
  CHECK(field_of_error(c) == "material.e_t");
  c = {};
  c.material.drift_correction = -0.1;
  CHECK(field_of_error(c) == "material.drift_correction");
  c = {};
  c.material.drift_stage = "full";
  CHECK(field_of_error(c) == "material.drift_stage");
  CHECK(contains(validation_error(c), "\"envelope\" or \"velocity\", got \"full\""));
  c = {};
  c.powder.d_min = -0.002;
  CHECK(contains(validation_error(c), "powder.d_min: must be > 0 m, got -0.002"));
}

TEST_CASE("integer fields out of range") {
  mill_config c;
  c.balls.count = -2;
  CHECK(field_of_error(c) == "balls.count");
  CHECK(contains(validation_error(c), "-2"));
  c = {};
  c.balls.sides = 2;
  CHECK(field_of_error(c) == "balls.sides");
  c = {};
  c.numerics.max_iterations = 0;
  CHECK(field_of_error(c) == "numerics.max_iterations");
  c = {};
  c.numerics.sweep_block = 0;
  CHECK(field_of_error(c) == "numerics.sweep_block");
  c = {};
  c.numerics.relock_steps = 0;
  CHECK(field_of_error(c) == "numerics.relock_steps");
  CHECK(contains(validation_error(c), "got 0"));
  c = {};
  c.numerics.focus_sweeps = 0;
  CHECK(field_of_error(c) == "numerics.focus_sweeps");
  c = {};
  c.numerics.focus_threshold = 0;
  CHECK(field_of_error(c) == "numerics.focus_threshold");
  c.numerics.focus_threshold = 1.5;
  CHECK(field_of_error(c) == "numerics.focus_threshold");
  CHECK(contains(validation_error(c), "1.5"));
  c.numerics.focus_threshold = 0.01;
  c.numerics.focus_relaxation = 0;
  CHECK(field_of_error(c) == "numerics.focus_relaxation");
  c.numerics.focus_relaxation = 2;  // successive over-relaxation diverges at w >= 2
  CHECK(field_of_error(c) == "numerics.focus_relaxation");
  CHECK(contains(validation_error(c), "(0, 2)"));
  c.numerics.focus_relaxation = 1.3;
  c.numerics.focus_extrapolation = -1;
  CHECK(field_of_error(c) == "numerics.focus_extrapolation");
  CHECK(contains(validation_error(c), "-1"));
  c = {};
  c.numerics.focus_order = "random";
  CHECK(field_of_error(c) == "numerics.focus_order");
  CHECK(contains(validation_error(c), "\"random\""));
  c = {};
  c.output.samples = 0;
  CHECK(field_of_error(c) == "output.samples");
  // more rows than time steps: 60 s at 0.5 s is 120 steps
  c = {};
  c.numerics.time_step = 0.5;
  CHECK(field_of_error(c) == "output.samples");
  c = {};
  c.numerics.time_step = 100;
  CHECK(field_of_error(c) == "numerics.time_step");
}

TEST_CASE("d_min > d_max names both values and the difference") {
  mill_config c;
  c.powder.d_min = 0.004;
  const std::string what = validation_error(c);
  CHECK(field_of_error(c) == "powder.d_min");
  CHECK(contains(what, "powder.d_min 0.004 > powder.d_max 0.003 by 0.001 m"));
}

TEST_CASE("sizes below the cell size, balls as large as the drum") {
  mill_config c;
  c.powder.d_min = 4e-4;
  CHECK(field_of_error(c) == "powder.d_min");
  CHECK(contains(validation_error(c), "material.d_cell 0.0005"));
  c = {};
  c.balls.diameter = 0.15;
  CHECK(field_of_error(c) == "balls.diameter");
  c = {};
  c.powder.d_max = 0.2;
  CHECK(field_of_error(c) == "powder.d_max");
}

TEST_CASE("an impossible filling is rejected, by how much") {
  // (V_p + N A_ball) / 0.8 <= A_drum: (0.8 x 1.767e-2 - 2.675e-3) / 1.722e-4 = 66.6 balls of 15 mm.
  mill_config c;
  c.balls.count = 66;
  CHECK_NOTHROW(c.validate());
  c.balls.count = 67;
  CHECK(field_of_error(c) == "filling_degree");
  CHECK(contains(validation_error(c), "by "));
  c.balls.count = 100;
  const std::string what = validation_error(c);
  CHECK(contains(what, "100 balls"));
  // 100 balls: (2.675e-3 + 1.722e-2) / 0.8 - 1.767e-2 = 7.2e-3 m^2 too much
  CHECK(contains(what, "by 0.0072"));
  // the ratio route reaches the same check
  c = {};
  c.balls.count = -1;
  c.balls.ball_to_powder_ratio = 100;
  CHECK(field_of_error(c) == "filling_degree");
}

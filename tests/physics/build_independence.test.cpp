// The physics does not depend on the compiler or its flags (docs/decisions.md, "Physics independent
// of the compiler's flags"). CI builds and runs this suite with GCC at the default flags, with GCC at
// -march=native -ffp-contract=fast, and with Clang. A chaotic granular scene cannot agree bitwise
// across those builds (a contraction or a reordered sum changes the last bit, and the difference
// grows), so three short scenes are compared with reference values measured on the default build,
// within tolerances set from their seed-to-seed scatter: a build that agrees within the scatter of
// other seeds is statistically the same simulation; the fault that motivated this test (normals
// of the wrong length under -march=native) gave 4 times the contact points and overlaps 40 times
// deeper, far outside.
//
// The references and the scatter come from the skipped case at the end of this file, which prints
// each statistic for seeds 1-6:
//   build/release/tests/cdbcm_test_physics -tc='*seed scatter*' --no-skip
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/mill/mill_config.hpp"
#include "cdbcm/mill/sample_builder.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm_scenarios/crushing.hpp"

using namespace cdbcm;
using geometry::vec2;

namespace {

/// What the settling pile ends as.
struct pile_statistics {
  double contacts = 0;       ///< contact points per step over the last 100 steps
  double mean_height = 0;    ///< mean centroid height (m)
  double deepest = 0;        ///< largest overlap of any point over the run, -min gap (m)
  double kinetic_ratio = 0;  ///< final E_kin / (m g H) with H the box height scale
};

/// 100 pentagons of 4-6 mm dropped from a loose lattice into a 10 cm box (floor and two walls),
/// e = 0, mu = 0.4, h = 2e-4 s, 800 steps (0.16 s: the pile is at rest after about 0.1 s).
pile_statistics settling_pile(std::uint64_t seed) {
  simulation_parameters p;
  p.time_step = 2e-4;
  p.alert_distance = 2e-4;
  p.verlet_skin = 5e-4;
  p.solver.tolerance = 1e-4;
  p.solver.max_iterations = 1000;
  simulation<> sim(p, laws::signorini_coulomb{0.4}, restitution::weighted_mean{0.0, 0.0});
  const double width = 0.1;
  sim.add_plane(body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  sim.add_plane(body::plane_wall{{-width / 2, 0}, {1, 0}, {0, 0}});
  sim.add_plane(body::plane_wall{{width / 2, 0}, {-1, 0}, {0, 0}});
  rng g(seed);
  const double pitch = 0.0065;
  const int per_row = static_cast<int>(width / pitch) - 1;
  for (int k = 0; k < 100; ++k) {
    const vec2 c((k % per_row - 0.5 * (per_row - 1)) * pitch, 0.004 + (k / per_row) * pitch);
    const double size = g.uniform(4e-3, 6e-3);  // one draw per statement: a fixed order
    const double angle = g.uniform(0, 6.3);
    sim.add_body(geometry::regular_polygon(5, size, angle, c), 2030);
  }
  pile_statistics s;
  const int steps = 800, averaged = 100;
  for (int k = 0; k < steps; ++k) {
    const step_report r = sim.step();
    if (k >= steps - averaged) s.contacts += static_cast<double>(r.contacts) / averaged;
    for (const auto& c : sim.contacts()) s.deepest = std::max(s.deepest, -c.gap);
  }
  double mass = 0;
  for (body::body_index b = 0; b < sim.bodies().size(); ++b) {
    s.mean_height += sim.bodies().position(b).y() / static_cast<double>(sim.bodies().size());
    mass += sim.bodies().mass(b);
  }
  s.kinetic_ratio = sim.kinetic_energy() / (mass * 9.81 * 0.05);
  return s;
}

/// The demo mill's first 300 steps (15 ms, drum turning) after building and settling its sample.
struct demo_statistics {
  std::uint32_t cells = 0;
  double frictional_points = 0;  ///< contact points that are not bonds, per step
  double deepest = 0;            ///< largest overlap of a frictional point (m)
  double bond_points = 0;        ///< bonded points per step
  double locked = 0;             ///< fragments solved as rigid bodies, per step (0 at the cell level)
  double sweeps = 0;             ///< solver sweeps per step
};

/// How the demo's contact problem is solved in demo_first_steps.
enum class demo_solve {
  cells_loose,  ///< the cell-level solve at tolerance 1e-3, cap 200 (the preset's before 2026-12-19)
  preset,       ///< the preset's own: rigid fragments at tolerance 1e-4, cap 1000
};

demo_statistics demo_first_steps(std::uint64_t seed, demo_solve solve) {
  mill::mill_config c = mill::preset("demo");
  c.seed = seed;
  if (solve == demo_solve::cells_loose) {
    c.numerics.tolerance = 1e-3;
    c.numerics.max_iterations = 200;
    c.numerics.fragments = "cells";
  }
  auto sample = mill::build_sample(c);
  demo_statistics s;
  s.cells = sample.report.cells;
  const int steps = 300;
  for (int k = 0; k < steps; ++k) {
    const step_report r = sample.sim.step();
    s.locked += static_cast<double>(r.fragments.locked) / steps;
    s.sweeps += static_cast<double>(r.solve.iterations) / steps;
    const auto rows = sample.sim.contacts();
    const auto infos = sample.sim.contact_infos();
    for (std::size_t a = 0; a < rows.size(); ++a) {
      if (infos[a].source == contact_source::bond) {
        s.bond_points += 1.0 / steps;
        continue;
      }
      s.frictional_points += 1.0 / steps;
      s.deepest = std::max(s.deepest, -rows[a].gap);
    }
  }
  return s;
}

scenarios::crushing_result crush(int sides, std::uint64_t seed) {
  scenarios::crushing_spec s;
  s.sides = sides;
  s.seed = seed;
  return scenarios::run_crushing(s);
}

}  // namespace

TEST_SUITE("physics/build_independence") {
  TEST_CASE("build independence: a settling pile of pentagons ends the same") {
    const pile_statistics s = settling_pile(1);
    MESSAGE("contacts " << s.contacts << ", mean height " << s.mean_height << " m, deepest overlap "
                        << s.deepest << " m, kinetic ratio " << s.kinetic_ratio);
    // Seeds 1-6 on the default build: contacts 255.0-271.0 (mean 262.4, standard deviation 5.6,
    // 2.1 %), mean height 1.0545-1.1261e-2 m (standard deviation 2.4 %), deepest overlap
    // 1.17-1.71e-5 m, kinetic ratio 0.6-3.3e-4. Seed 1 gives 271.0 and 1.0545e-2 m; the tolerances
    // are three standard deviations of the seed scatter.
    CHECK(s.contacts == doctest::Approx(271.0).epsilon(0.065));
    CHECK(s.mean_height == doctest::Approx(1.0545e-2).epsilon(0.075));
    // Overlaps come from the solver tolerance and the step: seeds give 1.2-1.7e-5 m, the faulty
    // normals gave 8.5e-4 m at the first step. 5e-5 m is 1 % of the pentagons' size.
    CHECK(s.deepest < 5e-5);
    // Nearly at rest: seeds give 0.6-3.3e-4 of m g (5 cm); the faulty build gained energy.
    CHECK(s.kinetic_ratio < 1e-3);
  }

  TEST_CASE("build independence: the demo mill's first steps see the same contacts") {
    const demo_statistics s = demo_first_steps(1, demo_solve::cells_loose);
    MESSAGE("cells " << s.cells << ", frictional points " << s.frictional_points << ", bond points "
                     << s.bond_points << ", deepest overlap " << s.deepest << " m");
    // Seeds 1-6 on the default build: cells 716-723 (standard deviation 0.4 %), frictional points
    // per step 382.6-461.2 (mean 428.8, standard deviation 27, 6.3 %), bond points 2928-2988
    // (standard deviation 0.8 %), deepest overlap 2.2e-6 to 2.6e-5 m. Seed 1 gives 723 cells, 434.65
    // frictional and 2984 bond points; the tolerances are three standard deviations of the seed
    // scatter. The faulty normals gave four times the points.
    CHECK(s.cells == doctest::Approx(723).epsilon(0.015));
    CHECK(s.frictional_points == doctest::Approx(434.65).epsilon(0.19));
    CHECK(s.bond_points == doctest::Approx(2984).epsilon(0.025));
    CHECK(s.deepest < 1.25e-4);  // a quarter of d_cell = 0.5 mm
  }

  TEST_CASE("build independence: the demo mill's first steps with rigid fragments") {
    // The preset's own solve: intact fragments locked as rigid bodies, their bonds checked after
    // each solve (a decision that a build could tip: a check that fails unlocks the fragment).
    const demo_statistics s = demo_first_steps(1, demo_solve::preset);
    MESSAGE("frictional points " << s.frictional_points << ", bond points " << s.bond_points
                                 << ", locked fragments " << s.locked << ", sweeps " << s.sweeps
                                 << ", deepest overlap " << s.deepest << " m");
    // Seeds 1-6 on the default build: frictional points per step 419.5-516.5 (mean 462.5, standard
    // deviation 32, 6.9 %), bond points 2952-3008 (standard deviation 0.75 %), locked fragments per
    // step 48.8-51.8 of 50-52, deepest overlap 2.6e-6 to 8.4e-6 m. Seed 1 gives 729 cells (the
    // settling runs at the preset's tolerance, so the sample is not the first case's), 449.9
    // frictional and 3008.1 bond points and 49.02 locked fragments; the tolerances are three
    // standard deviations of the seed scatter. (The sweeps per step, 49-768 over the seeds, scatter
    // too much to test.)
    CHECK(s.cells == doctest::Approx(729).epsilon(0.015));
    CHECK(s.frictional_points == doctest::Approx(449.9).epsilon(0.21));
    CHECK(s.bond_points == doctest::Approx(3008.1).epsilon(0.025));
    // A build whose checks failed spuriously would unlock fragments and solve them cell by cell.
    CHECK(s.locked > 45);
    CHECK(s.deepest < 5e-5);  // a tenth of d_cell, six times the deepest of the seeds
  }

  TEST_CASE("build independence: the crushing peak force is the same") {
    // The 32-gon of seed 1 is the case that never split under the faulty -march=native build.
    const auto disk = crush(32, 1), pentagon = crush(5, 1);
    MESSAGE("32-gon: peak " << disk.peak_force << " N/m, split at " << disk.approach_at_split
                            << " m; pentagon: peak " << pentagon.peak_force << " N/m");
    REQUIRE(disk.approach_at_split > 0);
    REQUIRE(pentagon.approach_at_split > 0);
    // Quasi-static: the peak is set by the interfaces' thresholds C_n l on one tessellation, not by
    // the trajectory's last bits. Seeds 1-6 scatter from 5673 to 16764 N/m (32-gon) and from 7987
    // to 23423 N/m (pentagon); the GCC default, GCC -march=native -ffp-contract=fast and Clang
    // builds gave the same peaks to 8 digits. 2 % is the tolerance the rigid-fragment comparison
    // uses for the same peak (a different solve, the same physics).
    CHECK(disk.peak_force == doctest::Approx(8808.42).epsilon(0.02));
    CHECK(pentagon.peak_force == doctest::Approx(15526.05).epsilon(0.02));
  }

  TEST_CASE("build independence: seed scatter of the statistics" * doctest::skip()) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const pile_statistics p = settling_pile(seed);
      const demo_statistics d = demo_first_steps(seed, demo_solve::cells_loose);
      const demo_statistics r = demo_first_steps(seed, demo_solve::preset);
      const auto disk = crush(32, seed), pentagon = crush(5, seed);
      std::printf(
          "seed %llu: pile contacts %.1f height %.5e deepest %.3e kinetic %.2e | demo cells %u "
          "frictional %.1f bonds %.1f deepest %.3e | rigid frictional %.1f bonds %.1f deepest %.3e "
          "locked %.2f sweeps %.1f | crushing peak 32-gon %.2f pentagon %.2f\n",
          static_cast<unsigned long long>(seed), p.contacts, p.mean_height, p.deepest, p.kinetic_ratio,
          d.cells, d.frictional_points, d.bond_points, d.deepest, r.frictional_points, r.bond_points,
          r.deepest, r.locked, r.sweeps, disk.peak_force, pentagon.peak_force);
    }
  }
}

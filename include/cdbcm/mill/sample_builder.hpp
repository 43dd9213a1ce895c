#pragma once
// Builds the initial state of a ball-mill run from a mill_config (physics.md sections 5.1 and 6):
//   1. draw the pentagon sizes uniform by area fraction until the powder area V_p is reached, then
//      place the balls and pentagons without overlap, mixed at random in the lower part of the
//      drum, by growing their circumscribed discs to size (packing.hpp, docs/mill.md);
//   2. settle them under gravity with the drum at rest until the kinetic energy is a small
//      fraction of the potential energy released (or settle_max_time), as rigid bodies;
//   3. tessellate every pentagon in place into bonded cells that inherit its rigid motion, and
//      start the drum.
// Settling is not part of the run: the returned simulation starts at t = 0.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <string>
#include <type_traits>
#include <vector>

#include "cdbcm/bcm/particle_set.hpp"
#include "cdbcm/config.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/mill/mill_config.hpp"
#include "cdbcm/mill/packing.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/sparse_least_squares.hpp"
#include "cdbcm/solver/sweep/selectable.hpp"
#include "cdbcm/tessellation/concepts.hpp"
#include "cdbcm/tessellation/voronoi.hpp"

namespace cdbcm::mill {

/// The simulator of the mill: the paper's BCM law (cells) with Coulomb friction afterwards and
/// between all bodies, the weighted-mean restitution rule, the sweep order numerics.sweep names
/// (shuffled sweeps by default).
struct mill_simulation_config : default_config {
  using contact_law = laws::bonded_cell<>;             ///< cohesive cells, Coulomb friction once broken
  using linear_solver = solver::sparse_least_squares;  ///< for numerics.solver = "subspace"
  using sweep_order = solver::sweep::selectable;       ///< chosen at run time by numerics.sweep
};

/// What the builder made (the quantities a user checks before a long run).
struct build_report {
  std::uint32_t particles = 0;      ///< breakable parents
  std::uint32_t cells = 0;          ///< cells of all parents
  std::uint32_t bonds = 0;          ///< bonded interfaces (two points each)
  std::uint32_t balls = 0;          ///< grinding balls
  double powder_area = 0;           ///< placed V_p (m^2)
  double ball_area = 0;             ///< placed V_b (m^2)
  double settle_time = 0;           ///< simulated settling time (s)
  std::uint64_t settle_steps = 0;   ///< time steps of settling
  double settle_kinetic_ratio = 0;  ///< E_kin / (potential energy released) at the end of settling
  bool settled = false;             ///< the ratio fell below settle_kinetic_threshold
  double d0_number_mean = 0;        ///< measured on the tessellated sample (m)
  double d0_area_weighted = 0;      ///< m
  double s0 = 0;                    ///< initial specific surface P0 / A_p (1/m)
  // Placement (packing.hpp): the discs circumscribing the bodies in the region below the lid.
  double placement_fraction = 0;       ///< disc area over the area of the placement region
  double placement_lid = 0;            ///< top of the placement region (m, drum centre at 0)
  std::uint32_t placement_passes = 0;  ///< relaxation passes of the growth
  // The bed at the end of settling (placement only without settling), measure_bed().
  double bed_surface = 0;           ///< free-surface height y_s (m, drum centre at 0)
  double bed_level = 0;             ///< top of the measuring segment, y_s - largest body diameter (m)
  double bed_packing_fraction = 0;  ///< solid area over the drum segment below bed_level
  double bed_filling_degree = 0;    ///< drum segment below y_s over the drum area
  double max_overlap = 0;           ///< deepest penetration between two bodies (m)
  double max_wall_overlap = 0;      ///< deepest protrusion through the drum wall (m)
  // Wall-clock times of the phases on the machine that built it (s; not part of the sample).
  double placement_seconds = 0;  ///< sizes, growth placement and the polygons
  double settle_seconds = 0;     ///< settling
};

/// Settling stops once E_kin is below this fraction of the potential energy released.
inline constexpr double settle_kinetic_threshold = 1e-4;

/// A built mill: the simulation (drum, balls, cells, bonds) ready to turn, the particle set that
/// measures fragmentation, the ball bodies and the build report.
template <SimulatorConfig C = mill_simulation_config>
struct mill_sample {
  simulation<C> sim;                    ///< the simulator, at t = 0 with the drum about to start
  bcm::particle_set particles;          ///< parents, fragments and measures
  std::vector<body::body_index> balls;  ///< body indices of the balls
  build_report report;                  ///< what was built
};

/// Tolerance of the settling's solve (velocity norm, as numerics.tolerance), whatever the run's.
inline constexpr double settle_tolerance = 1e-4;
/// Sweep cap of the settling's solve, whatever the run's.
inline constexpr int settle_max_iterations = 200;

/// Simulation parameters of the run from the config's numerics.
inline simulation_parameters run_parameters(const mill_config& c) {
  simulation_parameters p;
  p.time_step = c.numerics.time_step;
  p.alert_distance = c.numerics.alert_distance;
  p.verlet_skin = c.numerics.verlet_skin;
  p.seed = derive_seed(c.seed, 3);
  p.solver.tolerance = c.numerics.tolerance;
  p.solver.max_iterations = c.numerics.max_iterations;
  p.fragments.mode =
      c.numerics.fragments == "rigid" ? solver::fragment_mode::rigid : solver::fragment_mode::cells;
  p.fragments.merge_sides = c.numerics.merge_sides != 0;
  p.fragments.release_region = c.numerics.release_region != 0;
  p.fragments.relock_steps = c.numerics.relock_steps;
  p.solver.park_open = c.numerics.park_open != 0;
  p.solver.focus_sweeps = c.numerics.focus_sweeps;
  p.solver.focus_threshold = c.numerics.focus_threshold;
  p.solver.focus_relaxation = c.numerics.focus_relaxation;
  p.solver.focus_extrapolation = c.numerics.focus_extrapolation;
  p.solver.focus_pass_order = solver::parse_focus_order(c.numerics.focus_order, "numerics.focus_order");
  p.solver.method = c.numerics.solver == "subspace"   ? solver::solver_method::subspace
                    : c.numerics.solver == "anderson" ? solver::solver_method::anderson
                    : c.numerics.solver == "focused"  ? solver::solver_method::focused
                                                      : solver::solver_method::nlgs;
  return p;
}

/// The run's sweep order from numerics.sweep: a configuration whose sweep order is the run-time
/// selectable one gets the named order; any other configuration has its order compiled in, and
/// numerics.sweep must name it (input_error otherwise, before any work).
template <SimulatorConfig C>
typename C::sweep_order run_sweep_order(const mill_config& c) {
  using order = typename C::sweep_order;
  if constexpr (std::is_same_v<order, solver::sweep::selectable>) {
    return order(solver::sweep::parse_sweep_kind(c.numerics.sweep, "numerics.sweep"),
                 static_cast<std::uint32_t>(c.numerics.sweep_block),
                 static_cast<std::uint32_t>(c.numerics.sweep_parts), c.numerics.sweep_threads);
  } else {
    if (c.numerics.sweep != order::name)
      throw input_error("numerics.sweep", "this configuration's sweep order is compiled in (\"" +
                                              std::string(order::name) + "\"), got \"" + c.numerics.sweep +
                                              "\"");
    return order{};
  }
}

inline laws::bonded_cell<> run_law(const mill_config& c) {
  laws::bonded_cell<> law;
  law.c_n = c.material.c_n;
  law.beta = c.material.beta;
  law.epsilon = c.material.epsilon;
  law.mu = c.material.mu;
  law.friction.mu = c.material.mu;
  law.friction.wall_mu = c.drum.wall_mu;
  law.drift_correction = c.material.drift_correction;
  law.drift_at = c.material.drift_stage == "velocity"   ? laws::drift_stage::velocity
                 : c.material.drift_stage == "envelope" ? laws::drift_stage::envelope
                                                        : laws::drift_stage::position;
  return law;
}

/// Builds the sample. `on_settle(time, kinetic_ratio)` is called every 100 settling steps (for a
/// progress display); `settle = false` skips step 2 (a build-only report: the counts are those
/// of the placed, unsettled sample); `on_place(scale, deepest_overlap)` every 100 placement passes
/// (pack_discs). Throws input_error, naming the quantity, if the config is invalid or the bodies
/// do not fit in the drum.
template <SimulatorConfig C = mill_simulation_config>
mill_sample<C> build_sample(const mill_config& c, const std::function<void(double, double)>& on_settle = {},
                            bool settle_first = true,
                            const std::function<void(double, double)>& on_place = {});

/// The restitution rule of the run from the config's e_n, e_t.
inline restitution::weighted_mean run_restitution(const mill_config& c) {
  restitution::weighted_mean r;
  r.e_n = c.material.e_n;
  r.e_t = c.material.e_t;
  return r;
}

/// The same with the run's law and restitution rule given explicitly: the way to run the mill with
/// a custom policy (C::contact_law must model laws::BondingLaw). The config's material fields are
/// then used for placement, settling and tessellation only.
template <SimulatorConfig C>
requires laws::BondingLaw<typename C::contact_law> mill_sample<C> build_sample_with(
    const mill_config& c, const typename C::contact_law& law, const typename C::restitution& restitution,
    const std::function<void(double, double)>& on_settle = {}, bool settle_first = true,
    const std::function<void(double, double)>& on_place = {}) {
  c.validate();
  law.validate();
  restitution.validate();
  (void)run_sweep_order<C>(c);  // a compiled-in order that numerics.sweep does not name: before any work
  const mill_derived d = derive(c);
  const double radius = 0.5 * c.drum.diameter;
  rng g(derive_seed(c.seed, 1));
  using wall_clock = std::chrono::steady_clock;
  const auto seconds_since = [](wall_clock::time_point t0) {
    return std::chrono::duration<double>(wall_clock::now() - t0).count();
  };
  const wall_clock::time_point placement_start = wall_clock::now();

  // 1. Dense placement (packing.hpp): the sizes first, then the discs that circumscribe the balls
  //    and pentagons grown to size at random in the lower part of the drum, balls and powder mixed.
  struct body_plan {
    double diameter;  // circumscribed (m)
    bool ball;
  };
  std::vector<body_plan> plan;
  for (int k = 0; k < d.balls; ++k) plan.push_back({c.balls.diameter, true});
  double placed_area = 0;
  while (placed_area < c.powder.area) {
    // Uniform by area fraction: number density ~ d^-2, sampled through its inverse CDF.
    const double size =
        1.0 / (1.0 / c.powder.d_min - g.uniform() * (1.0 / c.powder.d_min - 1.0 / c.powder.d_max));
    plan.push_back({size, false});
    placed_area += regular_polygon_area(5, size);
  }
  // A charge whose discs exceed what a random dense placement fills cannot be built; the
  // message gives the areas (m^2) and the shortfall.
  const double packable = max_placement_fraction * d.drum_area;
  double ball_discs = 0, powder_discs = 0;
  for (const auto& b : plan)
    (b.ball ? ball_discs : powder_discs) += 0.25 * std::numbers::pi * b.diameter * b.diameter;
  if (ball_discs > packable)
    throw input_error("balls.count",
                      std::to_string(d.balls) + " balls of " + detail::rounded(c.balls.diameter) +
                          " m do not fit in the drum: their circumscribed discs cover " +
                          detail::rounded(ball_discs) + " m^2, more than the " + detail::rounded(packable) +
                          " m^2 (" + detail::rounded(max_placement_fraction) +
                          " of the drum) a random placement fills, short by " +
                          detail::rounded(ball_discs - packable) + " m^2");
  const std::size_t pentagons = plan.size() - static_cast<std::size_t>(d.balls);
  if (ball_discs + powder_discs > packable)
    throw input_error("powder.area",
                      "the powder does not fit in the drum beside the balls: " + std::to_string(pentagons) +
                          " pentagons (" + detail::rounded(placed_area) + " m^2) and " +
                          std::to_string(d.balls) + " balls need circumscribed discs of " +
                          detail::rounded(ball_discs + powder_discs) + " m^2, more than the " +
                          detail::rounded(packable) + " m^2 (" + detail::rounded(max_placement_fraction) +
                          " of the drum) a random placement fills, short by " +
                          detail::rounded(ball_discs + powder_discs - packable) + " m^2");
  std::vector<double> radii;
  for (const auto& b : plan) radii.push_back(0.5 * b.diameter);
  // Clearance 0.1 % of d_min (2 um): bodies start apart, well inside the alert distance.
  const disc_packing packing = pack_discs(radii, radius, 1e-3 * c.powder.d_min, g, 20000, on_place);
  if (!packing.placed)
    throw input_error("powder.area",
                      "the charge could not be placed in the drum: after " + std::to_string(packing.passes) +
                          " relaxation passes at a disc fraction of " + detail::rounded(packing.fraction) +
                          " the deepest overlap is still " + detail::rounded(packing.deepest_overlap) + " m");
  std::vector<geometry::convex_polygon> shapes;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const double angle = g.uniform(0, 2 * std::numbers::pi);
    shapes.push_back(geometry::regular_polygon(plan[k].ball ? c.balls.sides : 5, plan[k].diameter, angle,
                                               packing.centres[k]));
  }

  // 2. Settling of rigid bodies, drum at rest.
  simulation_parameters sp = run_parameters(c);
  sp.time_step = std::max(c.numerics.time_step, 1e-4);
  sp.alert_distance = std::max(c.numerics.alert_distance, 0.1 * c.powder.d_min);
  sp.verlet_skin = std::max(c.numerics.verlet_skin, 0.25 * c.powder.d_min);
  // The settling prepares a bed at rest; its solve does not depend on the run's numerics, so that a
  // study of the run's tolerance, cap or solver compares runs on the same samples (for a given seed
  // and scene). 1e-4 is the paper-run tolerance (docs/validation.md, "The solver tolerance changes
  // the breakage"); the cap of 200 sweeps keeps the settling short.
  sp.solver.tolerance = settle_tolerance;
  sp.solver.max_iterations = settle_max_iterations;
  sp.solver.method = solver::solver_method::nlgs;  // the settling's own solve, whatever the run's
  laws::signorini_coulomb settle_law;
  settle_law.mu = c.material.mu;
  settle_law.wall_mu = c.drum.wall_mu;
  simulation<default_config> settle(sp, settle_law);
  settle.add_drum(body::drum_wall{{0, 0}, radius, 0, 0});
  for (std::size_t k = 0; k < plan.size(); ++k)
    settle.add_body(shapes[k], plan[k].ball ? c.balls.density : c.powder.density);
  const double potential0 = settle.potential_energy();
  build_report rep;
  rep.placement_fraction = packing.fraction;
  rep.placement_lid = packing.lid;
  rep.placement_passes = packing.passes;
  rep.placement_seconds = seconds_since(placement_start);
  const wall_clock::time_point settle_start = wall_clock::now();
  while (settle_first && settle.time() < c.output.settle_max_time) {
    settle.step();
    ++rep.settle_steps;
    const double released = potential0 - settle.potential_energy();
    rep.settle_kinetic_ratio = released > 0 ? settle.kinetic_energy() / released : 1.0;
    if (on_settle && rep.settle_steps % 100 == 0) on_settle(settle.time(), rep.settle_kinetic_ratio);
    // At least 0.05 s, so that the bodies have fallen onto each other before the test.
    if (settle.time() > 0.05 && rep.settle_kinetic_ratio < settle_kinetic_threshold) {
      rep.settled = true;
      break;
    }
  }
  rep.settle_time = settle.time();
  rep.settle_seconds = seconds_since(settle_start);
  {
    std::vector<geometry::convex_polygon> outlines;
    for (body::body_index b = 0; b < settle.bodies().size(); ++b)
      outlines.push_back(settle.bodies().world_polygon(b));
    // Bins of two largest pentagons; the top layer left out is one largest body thick.
    const double largest = d.balls > 0 ? std::max(c.balls.diameter, c.powder.d_max) : c.powder.d_max;
    const bed_measures bed = measure_bed(outlines, radius, 2 * c.powder.d_max, largest);
    rep.bed_surface = bed.surface;
    rep.bed_level = bed.level;
    rep.bed_packing_fraction = bed.packing_fraction;
    rep.bed_filling_degree = bed.filling_degree;
    const overlap_measures overlap = deepest_overlap(outlines, radius);
    rep.max_overlap = overlap.between_bodies;
    rep.max_wall_overlap = overlap.through_wall;
  }

  // 3. Tessellate in place and start the drum.
  mill_sample<C> out{simulation<C>(run_parameters(c), law, restitution, run_sweep_order<C>(c)), {}, {}, {}};
  out.sim.add_drum(body::drum_wall{{0, 0}, radius, d.omega, 0});
  const tessellation::voronoi generator{c.material.d_cell, c.material.alpha};
  const auto& bodies = settle.bodies();
  for (body::body_index b = 0; b < bodies.size(); ++b) {
    const geometry::convex_polygon outline = bodies.world_polygon(b);
    if (plan[b].ball) {
      out.balls.push_back(out.sim.add_body(outline, c.balls.density, bodies.velocity(b), bodies.omega(b)));
      rep.ball_area += outline.area();
    } else {
      out.particles.add_particle(out.sim, outline, c.powder.density, generator, derive_seed(c.seed, 1000 + b),
                                 bodies.velocity(b), bodies.omega(b));
      rep.powder_area += outline.area();
    }
  }
  rep.particles = static_cast<std::uint32_t>(out.particles.parent_count());
  rep.balls = static_cast<std::uint32_t>(out.balls.size());
  rep.cells = static_cast<std::uint32_t>(out.sim.bodies().size() - out.balls.size());
  rep.bonds = static_cast<std::uint32_t>(out.sim.bond_count());
  const bcm::sample_measures m0 = out.particles.measure(out.sim);
  rep.d0_number_mean = m0.number_mean_size;
  rep.d0_area_weighted = m0.area_weighted_mean_size;
  rep.s0 = m0.specific_surface;
  out.report = rep;
  return out;
}

template <SimulatorConfig C>
mill_sample<C> build_sample(const mill_config& c, const std::function<void(double, double)>& on_settle,
                            bool settle_first, const std::function<void(double, double)>& on_place) {
  return build_sample_with<C>(c, run_law(c), run_restitution(c), on_settle, settle_first, on_place);
}

}  // namespace cdbcm::mill

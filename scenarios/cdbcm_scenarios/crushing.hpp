#pragma once
// Diametral compression of one Bonded Cell Method particle between two flat platens (the
// single-particle crushing test of the BCM papers; physics.md validation case 14): the platens
// approach each other at a constant speed, the force they carry is recorded against their
// approach, and the particle's fragments are analysed at the end. Shared by the tests, the
// crushing example and the benchmarks; not part of the installed library.
//
// Units are SI per unit thickness: forces in N/m. No gravity, so the platens alone load the
// particle. The particle (a regular polygon, a pentagon by default, 32 sides for a disk) rests
// on a flat side on the lower platen, its apex under the upper one.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include "cdbcm/bcm/particle_set.hpp"
#include "cdbcm/config.hpp"
#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/tessellation/voronoi.hpp"

namespace cdbcm::scenarios {

/// How the platens load the particle.
enum class crushing_loading : std::uint8_t {
  /// Both platens kinematic, closing at platen_speed (the BCM papers' test). Rigid cells between
  /// rigid platens at a prescribed speed can jam and then carry any force the solver gives them.
  speed,
  /// The lower platen fixed, the upper one a guided rigid body pushed by a load that ramps by
  /// load_step C_n D per step: the peak is the largest load the particle carried. A jammed
  /// particle carries the ramp on; the test stops at max_load.
  force,
};

struct crushing_spec {
  int sides = 5;             ///< 5: pentagon; 32 stands for a disk
  double diameter = 2.5e-3;  ///< circumscribed diameter D (m)
  double d_cell = 5e-4;      ///< mean cell size (m)
  double alpha = 0.5;        ///< cell-shape heterogeneity
  double c_n = 1e6;          ///< tensile threshold C_n (Pa)
  double beta = 1;           ///< C_t / C_n
  double epsilon = 1e-6;     ///< distance threshold (m)
  double mu = 0.4;           ///< friction between cells and on the platens
  double platen_mu = 0;      ///< friction of the platens (frictionless: see docs/validation.md)
  laws::cohesive_envelope envelope = laws::cohesive_envelope::mohr_coulomb;
  double density = 2030;       ///< kg/m^3
  double platen_speed = 0.01;  ///< approach speed of the two platens together (m/s)
  double time_step = 1e-6;     ///< s
  double tolerance = 1e-6;     ///< NLGS tolerance (tight: the test is quasi-static)
  int max_iterations = 10000;
  double max_approach = 0.1;  ///< stop once the platens approached by this fraction of D
  /// Approach (fraction of D) simulated after the particle first splits, for the post-peak curve.
  /// Rigid cells jammed between rigid platens closing at a prescribed speed can carry any force,
  /// so the run stops early instead of crushing the fragments further.
  double after_split = 0.004;
  crushing_loading loading = crushing_loading::speed;  ///< prescribed platen speed or ramped load
  /// Force loading: the load's increase per step, in units of C_n D (dimensionless, > 0). 0.01
  /// resolves a strength of 3 C_n D to 0.3 %.
  double load_step = 0.01;
  /// Force loading: the load (units of C_n D) at which a particle that never split stops the test.
  double max_load = 100;
  /// Force loading: the upper platen's mass over the particle's (> 0). Quasi-static until the
  /// particle fails; it sets how fast the platen follows a failing particle.
  double platen_mass_ratio = 1;
  std::uint64_t seed = 1;  ///< tessellation seed (and the sweep order's)
  /// Cells swept one by one (the reference) or intact fragments as rigid bodies.
  solver::fragment_mode fragments = solver::fragment_mode::cells;
  /// With rigid fragments: release only the cells around a failing check's flowing points
  /// (solver::fragment_parameters::release_region) instead of unlocking the whole particle. Under
  /// a point load the cells at the platens yield long before the particle fails.
  bool release_region = true;
};

struct crushing_sample {
  double time = 0;                  ///< s
  double approach = 0;              ///< platen approach (m)
  double load = 0;                  ///< force loading: the load applied to the upper platen (N/m)
  double force = 0;                 ///< mean of the two platens' normal forces (N/m)
  double force_lower = 0;           ///< N/m
  double force_upper = 0;           ///< N/m
  std::uint32_t broken_points = 0;  ///< bonded points broken so far
  std::uint32_t locked_cells = 0;   ///< cells solved as parts of rigid fragments in this step
  int sweeps = 0;                   ///< sweeps of the step's solve (re-solves included)
};

struct crushing_result {
  std::vector<crushing_sample> curve;  ///< one sample per step
  /// The strength: the largest platen force before the particle first splits in two or more
  /// fragments (N/m), and the approach at which it was reached (m).
  double peak_force = 0;
  double approach_at_peak = 0;
  double approach_at_split = -1;  ///< approach when the first fragment came loose (m), -1 if never
  double load_at_split = -1;      ///< force loading: the applied load then (N/m), -1 if never
  double initial_area = 0, final_area = 0;
  std::uint32_t cells = 0, bonds = 0;
  std::vector<bcm::fragment> fragments;  ///< at the end
  bcm::sample_measures measures;         ///< at the end
  std::vector<geometry::convex_polygon> final_cells;
  std::vector<body::body_index> cell_fragment;  ///< fragment representative of each cell
  std::uint64_t steps = 0;
  std::uint64_t unconverged_steps = 0;
};

struct crushing_config : default_config {
  using contact_law = laws::bonded_cell<>;
};

/// The default law of the test from the spec: bonded_cell with the spec's thresholds and friction.
inline laws::bonded_cell<> crushing_law(const crushing_spec& spec) {
  laws::bonded_cell<> law;
  law.c_n = spec.c_n;
  law.beta = spec.beta;
  law.epsilon = spec.epsilon;
  law.mu = spec.mu;
  law.envelope = spec.envelope;
  law.friction.mu = spec.mu;
  law.friction.wall_mu = spec.platen_mu;
  return law;
}

/// Runs the test with the simulator `Config` (its contact law must model laws::BondingLaw) and
/// the law object `law`; the spec's law fields are not used then. `on_step`, if given, receives
/// every sample (for progress output).
template <SimulatorConfig Config>
requires laws::BondingLaw<typename Config::contact_law> crushing_result
run_crushing_with(const crushing_spec& spec, const typename Config::contact_law& law,
                  const std::function<void(const crushing_sample&)>& on_step = {});

/// Runs the test with the default law built from the spec.
inline crushing_result run_crushing(const crushing_spec& spec,
                                    const std::function<void(const crushing_sample&)>& on_step = {}) {
  return run_crushing_with<crushing_config>(spec, crushing_law(spec), on_step);
}

template <SimulatorConfig Config>
requires laws::BondingLaw<typename Config::contact_law> crushing_result
run_crushing_with(const crushing_spec& spec, const typename Config::contact_law& law,
                  const std::function<void(const crushing_sample&)>& on_step) {
  simulation_parameters p;
  p.time_step = spec.time_step;
  p.gravity = {0, 0};
  p.alert_distance = 0.02 * spec.d_cell;
  p.verlet_skin = 0.05 * spec.d_cell;
  p.seed = spec.seed;
  p.solver.tolerance = spec.tolerance;
  p.solver.max_iterations = spec.max_iterations;
  p.fragments.mode = spec.fragments;
  p.fragments.release_region = spec.release_region;
  simulation<Config> sim(p, law);

  // A flat side down: the vertex opposite sits on top for odd n.
  const double apex = std::numbers::pi / 2;
  const geometry::convex_polygon outline = geometry::regular_polygon(spec.sides, spec.diameter, apex);
  double y_low = 1e300, y_high = -1e300;
  for (const auto& v : outline) {
    y_low = std::min(y_low, v.y());
    y_high = std::max(y_high, v.y());
  }
  bcm::particle_set set;
  set.add_particle(sim, outline, spec.density, tessellation::voronoi{spec.d_cell, spec.alpha}, spec.seed);
  const bool by_force = spec.loading == crushing_loading::force;
  const double v = by_force ? 0.0 : 0.5 * spec.platen_speed;
  sim.add_plane({{0, y_low}, {0, 1}, {0, v}});
  // Force loading: the upper platen is a plate 2 D wide of the particle's density, as thick as
  // makes its mass platen_mass_ratio times the particle's, made of wall material (the platens'
  // friction), guided: its sideways velocity, spin and tilt are reset before every step.
  constexpr body::body_index no_platen = std::numeric_limits<body::body_index>::max();
  body::body_index platen = no_platen;
  double platen_thickness = 0;
  if (by_force) {
    const double particle_area = geometry::regular_polygon_area(spec.sides, 0.5 * spec.diameter);
    platen_thickness = spec.platen_mass_ratio * particle_area / (2 * spec.diameter);
    const double w = spec.diameter;
    platen = sim.add_body(
        {{-w, y_high}, {w, y_high}, {w, y_high + platen_thickness}, {-w, y_high + platen_thickness}},
        spec.density);
    sim.set_wall_material(platen);
  } else {
    sim.add_plane({{0, y_high}, {0, -1}, {0, -v}});
  }
  const double unit_load = spec.c_n * spec.diameter;  // C_n D (N/m)

  crushing_result out;
  out.cells = set.parents()[0].cell_count;
  out.bonds = set.parents()[0].bond_count;
  out.initial_area = set.measure(sim).powder_area;
  const double h = spec.time_step;
  std::uint32_t broken = 0;
  while (true) {
    double load = 0;
    if (by_force) {
      // The load over this step, F = load_step C_n D (k + 1), pushes the platen down; the guide
      // takes its sideways velocity, spin and tilt.
      load = spec.load_step * unit_load * static_cast<double>(out.steps + 1);
      sim.set_applied_force(platen, {0.0, -load});
      auto& bodies = sim.bodies();
      bodies.set_position(platen, bodies.position(platen), 0.0);
      bodies.set_velocity(platen, {0.0, bodies.velocity(platen).y()}, 0.0);
    }
    const step_report r = sim.step();
    ++out.steps;
    if (!r.solve.converged) ++out.unconverged_steps;
    broken += r.broken_points;
    crushing_sample s;
    s.time = sim.time();
    s.load = load;
    s.locked_cells = r.fragments.locked_cells;
    s.sweeps = r.solve.iterations;
    s.approach = by_force ? y_high - (sim.bodies().position(platen).y() - 0.5 * platen_thickness)
                          : spec.platen_speed * sim.time();
    if (r.broken_points > 0 && set.update(sim) && out.approach_at_split < 0) {
      out.approach_at_split = s.approach;
      if (by_force) out.load_at_split = load;
    }
    for (std::size_t k = 0; k < sim.contacts().size(); ++k) {
      const auto& info = sim.contact_infos()[k];
      const auto& c = sim.contacts()[k];
      if (info.source == contact_source::plane)
        (info.source_index == 0 ? s.force_lower : s.force_upper) += c.r_n / h;
      else if (by_force && info.source == contact_source::body_body && (c.i == platen || c.j == platen))
        s.force_upper += c.r_n / h;
    }
    s.force = 0.5 * (s.force_lower + s.force_upper);
    s.broken_points = broken;
    out.curve.push_back(s);
    if (on_step) on_step(s);
    if (out.approach_at_split < 0 && s.force > out.peak_force) {
      out.peak_force = s.force;
      out.approach_at_peak = s.approach;
    }
    if (s.approach >= spec.max_approach * spec.diameter) break;
    if (by_force && out.approach_at_split < 0 && load >= spec.max_load * unit_load) break;
    if (out.approach_at_split >= 0 && s.approach >= out.approach_at_split + spec.after_split * spec.diameter)
      break;
  }
  set.update_all(sim);
  out.fragments = set.fragments(sim);
  out.measures = set.summarize(sim, out.fragments);
  out.final_area = out.measures.powder_area;
  for (body::body_index b = 0; b < sim.bodies().size(); ++b) {
    if (b == platen) continue;
    out.final_cells.push_back(sim.bodies().world_polygon(b));
    out.cell_fragment.push_back(set.fragment_of(b));
  }
  return out;
}

}  // namespace cdbcm::scenarios

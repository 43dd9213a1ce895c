#pragma once
// The parameters of one ball-mill run, their checks, the numbers derived from them, and the
// named cases of the paper (Orozco et al., "Discrete-element simulation of particle breakage
// inside ball mills: a 2D model", Table 2). The defaults are the paper's setup as decoded in
// physics.md section 6. Units are SI; areas are per unit thickness (m^2), densities kg/m^3.
//
// This header has no file-format dependency: the JSON reader of cdbcm-mill lives with the
// program (apps/cdbcm-mill/config_file.hpp) and walks the keys through for_each_field below,
// so the list of dotted keys exists once.

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "cdbcm/error.hpp"
#include "cdbcm/solver/parameters.hpp"
#include "cdbcm/solver/sweep/selectable.hpp"

namespace cdbcm::mill {

/// Gravity used for the Froude number (m/s^2), the value of physics.md section 7.
inline constexpr double standard_gravity = 9.81;

/// Packing fraction of a settled bed of balls and powder (physics.md section 6: phi ~ 0.8).
/// It turns solid areas into the "apparent" area a bed takes: the filling degree J and the
/// interstitial filling U of Table 2 both use it, and validate() rejects a charge whose
/// apparent area would exceed the drum.
inline constexpr double bed_packing_fraction = 0.8;

/// The slope of the paper's "V_b/V_p" column in the ball-number case (Table 2, D_b = 15 mm):
/// the column is 1 + 0.064375 N_b, so one 15 mm ball holds 6.4375 % of the powder area. The
/// paper's powder area follows from it (physics.md section 6, "Table 2 of [P] decoded").
inline constexpr double table2_powder_share_per_15mm_ball = 0.064375;

/// Ball count of the paper's ball-size case at D_b = 15 mm (U = 2.208 gives N_b = 35.0); the
/// other sizes keep N_b D_b^2, the total ball area, constant.
inline constexpr int paper_ball_count_at_15mm = 35;
inline constexpr double paper_ball_diameter = 0.015;
inline constexpr int paper_ball_sides = 16;

/// Area of a regular n-gon of circumscribed diameter d: (n/2) R^2 sin(2 pi / n).
inline double regular_polygon_area(int sides, double circumscribed_diameter) {
  const double r = 0.5 * circumscribed_diameter;
  return 0.5 * sides * r * r * std::sin(2.0 * std::numbers::pi / sides);
}

/// The paper's powder area V_p (m^2), from the Table 2 slope and the 15 mm hexadecagon:
/// about 2.68e-3 m^2, 15 % of the drum.
inline double paper_powder_area() {
  return regular_polygon_area(paper_ball_sides, paper_ball_diameter) / table2_powder_share_per_15mm_ball;
}

/// The drum (config keys drum.*).
struct drum_config {
  double diameter = 0.15;   ///< inner diameter (m)
  double rpm = 50;          ///< rotation speed (revolutions per minute), constant
  double revolutions = 50;  ///< run length; the duration is revolutions * 60 / rpm (60 s in the paper)
  double wall_mu = 0.4;     ///< friction coefficient against the drum wall
  /// Memberwise comparison.
  bool operator==(const drum_config&) const = default;
};

/// The breakable pentagons before tessellation (config keys powder.*).
struct powder_config {
  double area = paper_powder_area();  ///< total solid powder area V_p (m^2)
  double d_min = 0.002;               ///< smallest circumscribed diameter of a pentagon (m)
  double d_max = 0.003;               ///< largest circumscribed diameter (m)
  double density = 2030;              ///< kg/m^3
  /// Memberwise comparison.
  bool operator==(const powder_config&) const = default;
};

/// The bonded-cell material of the powder and the friction between all bodies.
struct material_config {
  double c_n = 1e6;       ///< normal cohesion stress of a cell interface (Pa)
  double beta = 1;        ///< tangential-to-normal threshold ratio (not given in the paper)
  double mu = 0.4;        ///< Coulomb friction between bodies
  double epsilon = 1e-6;  ///< debonding distance threshold (m)
  double d_cell = 5e-4;   ///< mean cell size (m); a parent of area s gets about s / d_cell^2 cells
  double alpha = 0.5;     ///< cell-shape regularity, 0 (disordered) to 1 (hexagons)
  double e_n = 0;         ///< normal restitution of the weighted-mean rule
  double e_t = 0;         ///< tangential restitution
  /// Fraction in [0, 1] of an intact point's positional drift beyond its dead band pulled back in
  /// each step (laws::bonded_cell::drift_correction; not in the paper). It makes intact points of
  /// the cell-level solve yield and break: docs/validation.md, "The whole demo", and
  /// docs/decisions.md, "Drift correction of intact bonds".
  double drift_correction = 0.2;
  /// Where the correction acts (laws::drift_stage): "position" (the default: after the step, by
  /// moving the cells, so that velocities and yielding see only the loads), "envelope" (in the
  /// velocity solve, limited to what keeps each sticking point inside its envelope) or "velocity"
  /// (in the velocity solve in full, as before 2026-12; it makes bonds yield).
  std::string drift_stage = "position";
  /// Memberwise comparison.
  bool operator==(const material_config&) const = default;
};

/// The unbreakable grinding balls (config keys balls.*).
struct balls_config {
  double diameter = paper_ball_diameter;  ///< circumscribed diameter D_b (m)
  /// Number of balls; -1 means "from ball_to_powder_ratio" (rounded to the nearest count).
  int count = paper_ball_count_at_15mm;
  /// V_b / V_p, used only when count < 0. The default is the paper's ball-size case, whose
  /// printed "V_b/V_p = 3.3" is 1 + V_b/V_p (physics.md section 6).
  double ball_to_powder_ratio = 2.3;
  double density = 11000;        ///< kg/m^3
  int sides = paper_ball_sides;  ///< the balls are regular polygons with this many sides
  /// Memberwise comparison.
  bool operator==(const balls_config&) const = default;
};

/// Solver settings (not given in the paper; physics.md "Recommended numerics").
struct numerics_config {
  double time_step = 1e-5;       ///< s
  double tolerance = 1e-4;       ///< NLGS convergence tolerance (relative)
  int max_iterations = 1000;     ///< NLGS sweeps per step at most
  double alert_distance = 5e-5;  ///< contacts are detected below this gap (m)
  double verlet_skin = 1.25e-4;  ///< neighbour-list skin (m)
  /// How bonded cells enter the contact solve: "cells" (every cell a body, every bonded point
  /// swept) or "rigid" (an intact fragment is one rigid body, its bonds checked exactly after the
  /// solve; solver/rigid_fragments.hpp; the default since 2026-12-23, when their breakage statistics
  /// agreed on the demo). Breakage is decided at the cell level either way.
  std::string fragments = "rigid";
  /// With rigid fragments: 1 solves the points of one straight side between a locked fragment and
  /// another rigid body as the side's two extreme points (solver/side_merge.hpp), 0 sweeps them all.
  int merge_sides = 1;
  /// With rigid fragments: 1 releases only the cells around a failing check's flowing points (and
  /// one ring of neighbours) from their fragment, the rest locking again at once; 0 unlocks the
  /// whole fragment (solver::fragment_parameters::release_region).
  int release_region = 0;
  /// With rigid fragments: consecutive steps with every internal point intact and sticking before
  /// an unlocked fragment (or a released cell) rejoins the rigid solve
  /// (solver::fragment_parameters::relock_steps).
  int relock_steps = 20;
  /// 1 holds open points with no impulse that are not closing out of the sweep and checks them
  /// at every checked sweep instead (solver/open_parking.hpp; exact); 0 sweeps every point.
  int park_open = 1;
  /// How each step's contact problem is solved: "nlgs" (nonlinear Gauss-Seidel alone, the
  /// reference) or "subspace" (Gauss-Seidel sweeps alternated with a sparse linear solve on the
  /// branches they found; solver/subspace_solve.hpp) or "anderson" (Gauss-Seidel sweeps mixed by
  /// Anderson acceleration over the last 5; solver/anderson_acceleration.hpp) or "focused"
  /// (Gauss-Seidel sweeps with extra passes over the points that carry the residual;
  /// solver/focused_passes.hpp). The default since 2026-12-24 is "focused": on the demo its
  /// breakage statistics agree with Gauss-Seidel converged to the tolerance (a cap of 20 000
  /// sweeps), where "nlgs" at the default cap does not (the tension share of the events, 4.5
  /// scatter units off), at half the time (docs/validation.md, "The mill's default solve"). The
  /// library's own default (solver::solver_parameters::method) stays nlgs, the reference.
  std::string solver = "focused";
  /// With solver "focused": at most this many passes over the chosen points after a checked sweep
  /// (solver::solver_parameters::focus_sweeps).
  int focus_sweeps = 100;
  /// With solver "focused": a point is chosen when its |dU|^2 in a checked sweep is at least this
  /// fraction of the largest, in (0, 1] (solver::solver_parameters::focus_threshold).
  double focus_threshold = 0.02;
  /// With solver "focused": the passes' over-relaxation, in (0, 2)
  /// (solver::solver_parameters::focus_relaxation).
  double focus_relaxation = 1.3;
  /// With solver "focused": the largest factor by which a chain's steady drift is carried ahead
  /// between two groups of passes, >= 0; 0 switches it off
  /// (solver::solver_parameters::focus_extrapolation; docs/theory.md, "Chain extrapolation").
  /// 20, as in the library: a third of the dense bed's visits, and since the extrapolation carries
  /// only the normal impulse at a wall point the 4-ball charge cascades as without it; over 24
  /// seeds of the demo within 1.4 units of the seed scatter of the solve without it
  /// (docs/validation.md, "The extrapolation at the wall, and 24 seeds of the demo").
  double focus_extrapolation = 20;
  /// With solver "focused": the order of the passes over the chosen points, one of
  /// solver::focus_order_names: "blocks" (the default: blocks of 16 points drawn anew before every
  /// pass), "interleaved" (storage order dealt into four streams, the fastest), "alternating",
  /// "flipped", "per_selection", "sweep" or "cycled" (solver::focus_order). Over 12 seeds of the
  /// demo "blocks" agrees with converged Gauss-Seidel on every breakage statistic, "interleaved"
  /// grinds more, at two thirds of the cost (docs/validation.md, "Twelve seeds").
  std::string focus_order = "blocks";
  /// The order in which Gauss-Seidel visits the points in each sweep, one of
  /// solver::sweep::sweep_kind_names (solver/sweep/selectable.hpp): "shuffled" (the paper-run
  /// default, a fresh random permutation every sweep), "forward", "alternating", "block_shuffled"
  /// (blocks of sweep_block points in storage order, shuffled every sweep), "shuffled_per_step"
  /// (one random permutation per step) or "partitioned" (sweep_parts parts of the contact graph
  /// swept concurrently on up to as many OpenMP threads, OMP_NUM_THREADS, then the points across
  /// the cuts; the trajectory depends on sweep_parts, not on the threads).
  std::string sweep = "shuffled";
  int sweep_block = 16;  ///< points per block of the "block_shuffled" order
  int sweep_parts = 2;   ///< parts of the "partitioned" order
  /// Threads of the "partitioned" order: 0 chooses per segment of a solve between one thread and
  /// min(sweep_parts, OMP_NUM_THREADS) by measured speed (solver/sweep/thread_tuner.hpp); n >= 1
  /// uses min(n, sweep_parts, OMP_NUM_THREADS). Changes the time only, never the result.
  int sweep_threads = 0;
  /// Memberwise comparison.
  bool operator==(const numerics_config&) const = default;
};

/// What is written while the drum turns. All intervals are in simulated seconds, so that a run
/// writes the same files whatever machine it runs on and a restart lands on the same schedule.
struct output_config {
  int samples = 1000;       ///< rows of the time series over the run (the paper's 1000)
  double vtk_interval = 0;  ///< s between VTK snapshots; 0 = none
  /// s between restart checkpoints; 0 = none. 6 s is 5 revolutions at 50 rpm, ten per paper run.
  double checkpoint_interval = 6;
  double settle_max_time = 2;  ///< s of settling under gravity at most, before the drum starts
  /// Memberwise comparison.
  bool operator==(const output_config&) const = default;
};

/// Everything that defines a ball-mill run, grouped as in the JSON config files (docs/mill.md);
/// the defaults are the paper's (ball-number study at 25 balls of 15 mm).
struct mill_config {
  drum_config drum;          ///< drum.*
  powder_config powder;      ///< powder.*
  material_config material;  ///< material.*
  balls_config balls;        ///< balls.*
  numerics_config numerics;  ///< numerics.*
  output_config output;      ///< output.*
  std::uint64_t seed = 1;    ///< seeds every random draw of the run (placement, orientations, cells)

  /// Throws cdbcm::input_error naming the dotted key ("powder.d_min"), the accepted range and
  /// the value. The cross checks name the first key of the pair.
  void validate() const;

  /// Memberwise comparison.
  bool operator==(const mill_config&) const = default;
};

/// Calls visit(group, key, member) for every parameter, in file order. group is "" for the
/// top-level seed. member is a double, int, std::uint64_t or std::string lvalue (const if c is const). This
/// is the one list of keys: readers, writers and documentation tests walk it.
template <class Config, class Visitor>
requires std::same_as<std::remove_const_t<Config>, mill_config>
void for_each_field(Config& c, Visitor&& visit) {
  visit("drum", "diameter", c.drum.diameter);
  visit("drum", "rpm", c.drum.rpm);
  visit("drum", "revolutions", c.drum.revolutions);
  visit("drum", "wall_mu", c.drum.wall_mu);
  visit("powder", "area", c.powder.area);
  visit("powder", "d_min", c.powder.d_min);
  visit("powder", "d_max", c.powder.d_max);
  visit("powder", "density", c.powder.density);
  visit("material", "c_n", c.material.c_n);
  visit("material", "beta", c.material.beta);
  visit("material", "mu", c.material.mu);
  visit("material", "epsilon", c.material.epsilon);
  visit("material", "d_cell", c.material.d_cell);
  visit("material", "alpha", c.material.alpha);
  visit("material", "e_n", c.material.e_n);
  visit("material", "e_t", c.material.e_t);
  visit("material", "drift_correction", c.material.drift_correction);
  visit("material", "drift_stage", c.material.drift_stage);
  visit("balls", "diameter", c.balls.diameter);
  visit("balls", "count", c.balls.count);
  visit("balls", "ball_to_powder_ratio", c.balls.ball_to_powder_ratio);
  visit("balls", "density", c.balls.density);
  visit("balls", "sides", c.balls.sides);
  visit("numerics", "time_step", c.numerics.time_step);
  visit("numerics", "tolerance", c.numerics.tolerance);
  visit("numerics", "max_iterations", c.numerics.max_iterations);
  visit("numerics", "alert_distance", c.numerics.alert_distance);
  visit("numerics", "verlet_skin", c.numerics.verlet_skin);
  visit("numerics", "fragments", c.numerics.fragments);
  visit("numerics", "merge_sides", c.numerics.merge_sides);
  visit("numerics", "release_region", c.numerics.release_region);
  visit("numerics", "relock_steps", c.numerics.relock_steps);
  visit("numerics", "park_open", c.numerics.park_open);
  visit("numerics", "solver", c.numerics.solver);
  visit("numerics", "focus_sweeps", c.numerics.focus_sweeps);
  visit("numerics", "focus_threshold", c.numerics.focus_threshold);
  visit("numerics", "focus_relaxation", c.numerics.focus_relaxation);
  visit("numerics", "focus_extrapolation", c.numerics.focus_extrapolation);
  visit("numerics", "focus_order", c.numerics.focus_order);
  visit("numerics", "sweep", c.numerics.sweep);
  visit("numerics", "sweep_block", c.numerics.sweep_block);
  visit("numerics", "sweep_parts", c.numerics.sweep_parts);
  visit("numerics", "sweep_threads", c.numerics.sweep_threads);
  visit("output", "samples", c.output.samples);
  visit("output", "vtk_interval", c.output.vtk_interval);
  visit("output", "checkpoint_interval", c.output.checkpoint_interval);
  visit("output", "settle_max_time", c.output.settle_max_time);
  visit("", "seed", c.seed);
}

/// The groups of a config, in file order (each is a JSON object of the keys above).
inline constexpr std::array<std::string_view, 6> group_names = {"drum",  "powder",   "material",
                                                                "balls", "numerics", "output"};

// ---- derived quantities ------------------------------------------------------------------------

/// Moments of the initial size distribution of the paper: uniform by area fraction on
/// [d_min, d_max]. Each size class then holds the same area, so the number density is
/// proportional to d^-2 (area per particle ~ d^2).
/// Number mean: int d d^-2 / int d^-2 = ln(d_max / d_min) / (1/d_min - 1/d_max).
inline double number_mean_size(double d_min, double d_max) {
  if (d_max == d_min) return d_min;
  return std::log(d_max / d_min) / (1.0 / d_min - 1.0 / d_max);
}
/// Area-weighted mean: the area density is flat, so (d_min + d_max) / 2.
inline double area_weighted_mean_size(double d_min, double d_max) {
  return 0.5 * (d_min + d_max);
}
/// Number mean of d^2: (d_max - d_min) / (1/d_min - 1/d_max) = d_min d_max.
inline double number_mean_square_size(double d_min, double d_max) {
  return d_min * d_max;
}

/// Ball count when balls.count < 0: the whole number of balls closest to the requested
/// V_b / V_p (at least 0).
inline int ball_count(const mill_config& c) {
  if (c.balls.count >= 0) return c.balls.count;
  const double n =
      c.balls.ball_to_powder_ratio * c.powder.area / regular_polygon_area(c.balls.sides, c.balls.diameter);
  // Capped so that an absurd ratio reaches the filling check instead of overflowing int.
  return static_cast<int>(std::lround(std::clamp(n, 0.0, 1e9)));
}

/// Numbers that follow from a config, for the manifest and the comparison with the paper.
struct mill_derived {
  double drum_area = 0;                ///< pi R^2 (m^2)
  double omega = 0;                    ///< drum angular speed (rad/s)
  double duration = 0;                 ///< revolutions * 60 / rpm (s)
  double time_steps = 0;               ///< duration / time_step
  double froude_number = 0;            ///< omega^2 R / g
  double critical_speed_fraction = 0;  ///< omega / sqrt(g / R) = sqrt(Fr)
  int balls = 0;                       ///< number of balls
  double ball_area = 0;                ///< area of one ball, (n/2) R_b^2 sin(2 pi / n) (m^2)
  double ball_mass = 0;                ///< mass of one ball per unit thickness (kg/m)
  double balls_area = 0;               ///< V_b = balls * ball_area (m^2)
  double powder_area = 0;              ///< V_p (m^2)
  double powder_mass = 0;              ///< V_p * rho_p (kg/m)
  double ball_to_powder_ratio = 0;     ///< V_b / V_p
  double d0_number_mean = 0;           ///< number-mean initial size (m)
  double d0_area_weighted = 0;         ///< area-weighted mean initial size (m)
  double drum_to_ball_diameter = 0;    ///< D_drum / D_b (Table 2)
  double ball_to_d0 = 0;               ///< D_b / area-weighted \<d0\> (Table 2 uses 2.5 mm)
  double table2_vb_vp_column = 0;      ///< 1 + V_b / V_p: what Table 2 prints as "V_b/V_p"
  double table2_U = 0;            ///< V_p / ((1 - phi) V_b): powder over ball-bed voids; inf without balls
  double filling_degree = 0;      ///< J = (V_b + V_p) / (phi A_drum)
  double mean_particle_area = 0;  ///< number-mean pentagon area (5/8) sin 72 deg d_min d_max (m^2)
  double particles_expected = 0;  ///< V_p / mean_particle_area
  double cells_expected = 0;      ///< V_p / d_cell^2
  /// Memberwise comparison.
  bool operator==(const mill_derived&) const = default;
};

/// Pure function of the config; meaningful for a config that validates.
inline mill_derived derive(const mill_config& c) {
  mill_derived d;
  const double drum_radius = 0.5 * c.drum.diameter;
  d.drum_area = std::numbers::pi * drum_radius * drum_radius;
  d.omega = c.drum.rpm * 2.0 * std::numbers::pi / 60.0;
  d.duration = c.drum.revolutions * 60.0 / c.drum.rpm;
  d.time_steps = d.duration / c.numerics.time_step;
  d.froude_number = d.omega * d.omega * drum_radius / standard_gravity;
  d.critical_speed_fraction = std::sqrt(d.froude_number);
  d.balls = ball_count(c);
  d.ball_area = regular_polygon_area(c.balls.sides, c.balls.diameter);
  d.ball_mass = d.ball_area * c.balls.density;
  d.balls_area = d.balls * d.ball_area;
  d.powder_area = c.powder.area;
  d.powder_mass = c.powder.area * c.powder.density;
  d.ball_to_powder_ratio = d.balls_area / d.powder_area;
  d.d0_number_mean = number_mean_size(c.powder.d_min, c.powder.d_max);
  d.d0_area_weighted = area_weighted_mean_size(c.powder.d_min, c.powder.d_max);
  d.drum_to_ball_diameter = c.drum.diameter / c.balls.diameter;
  d.ball_to_d0 = c.balls.diameter / d.d0_area_weighted;
  d.table2_vb_vp_column = 1.0 + d.ball_to_powder_ratio;
  d.table2_U = d.balls_area > 0 ? d.powder_area / ((1.0 - bed_packing_fraction) * d.balls_area)
                                : std::numeric_limits<double>::infinity();
  d.filling_degree = (d.balls_area + d.powder_area) / (bed_packing_fraction * d.drum_area);
  // Regular pentagon of circumscribed diameter d: (5/8) sin(72 deg) d^2.
  d.mean_particle_area =
      regular_polygon_area(5, 1.0) * number_mean_square_size(c.powder.d_min, c.powder.d_max);
  d.particles_expected = d.powder_area / d.mean_particle_area;
  d.cells_expected = d.powder_area / (c.material.d_cell * c.material.d_cell);
  return d;
}

// ---- validation --------------------------------------------------------------------------------

namespace detail {
/// Shortest %g text that reads back as the same double ("0.004", not "0.0040000000000000001").
inline std::string shortest(double v) {
  std::string text;
  for (int digits = 1; digits <= 17; ++digits) {
    std::ostringstream os;
    os.precision(digits);
    os << v;
    text = os.str();
    double back = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), back);
    if (r.ec == std::errc() && back == v) break;
  }
  return text;
}
/// Three significant digits, for differences such as "by 0.001 m".
inline std::string rounded(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}
inline std::string range_text(double lo, bool lo_open, double hi, bool hi_open) {
  if (std::isinf(hi)) return std::string(lo_open ? "> " : ">= ") + shortest(lo);
  return std::string(lo_open ? "(" : "[") + shortest(lo) + ", " + shortest(hi) + (hi_open ? ")" : "]");
}
/// Throws unless value is finite and in the interval; the message gives the interval, the unit
/// and the value.
inline void check(std::string_view key, double value, double lo, bool lo_open, double hi, bool hi_open,
                  std::string_view unit) {
  const bool inside =
      std::isfinite(value) && (lo_open ? value > lo : value >= lo) && (hi_open ? value < hi : value <= hi);
  if (inside) return;
  std::string msg =
      "must be " + std::string(std::isinf(hi) ? "" : "in ") + range_text(lo, lo_open, hi, hi_open);
  if (!unit.empty()) msg += " " + std::string(unit);
  throw input_error(std::string(key), msg + ", got " + shortest(value));
}
inline void check_positive(std::string_view key, double value, std::string_view unit) {
  check(key, value, 0, true, std::numeric_limits<double>::infinity(), false, unit);
}
inline void check_non_negative(std::string_view key, double value, std::string_view unit) {
  check(key, value, 0, false, std::numeric_limits<double>::infinity(), false, unit);
}
inline void check_unit_interval(std::string_view key, double value) {
  check(key, value, 0, false, 1, false, "");
}
inline void check_int(std::string_view key, long long value, long long lo, long long hi) {
  if (value >= lo && value <= hi) return;
  throw input_error(std::string(key), "must be an integer in [" + std::to_string(lo) + ", " +
                                          std::to_string(hi) + "], got " + std::to_string(value));
}
}  // namespace detail

inline void mill_config::validate() const {
  using detail::check_non_negative;
  using detail::check_positive;
  using detail::check_unit_interval;

  check_positive("drum.diameter", drum.diameter, "m");
  check_positive("drum.rpm", drum.rpm, "rpm");
  check_positive("drum.revolutions", drum.revolutions, "");
  check_non_negative("drum.wall_mu", drum.wall_mu, "");

  check_positive("powder.area", powder.area, "m^2");
  check_positive("powder.d_min", powder.d_min, "m");
  check_positive("powder.d_max", powder.d_max, "m");
  check_positive("powder.density", powder.density, "kg/m^3");

  check_non_negative("material.c_n", material.c_n, "Pa");
  check_non_negative("material.beta", material.beta, "");
  check_non_negative("material.mu", material.mu, "");
  check_positive("material.epsilon", material.epsilon, "m");
  check_positive("material.d_cell", material.d_cell, "m");
  check_unit_interval("material.alpha", material.alpha);
  check_unit_interval("material.e_n", material.e_n);
  check_unit_interval("material.e_t", material.e_t);
  check_unit_interval("material.drift_correction", material.drift_correction);
  if (material.drift_stage != "position" && material.drift_stage != "envelope" &&
      material.drift_stage != "velocity")
    throw input_error("material.drift_stage", "must be \"position\", \"envelope\" or \"velocity\", got \"" +
                                                  material.drift_stage + "\"");

  check_positive("balls.diameter", balls.diameter, "m");
  // -1 is the documented "from the ratio"; other negatives are more likely typos.
  detail::check_int("balls.count", balls.count, -1, 1000000);
  check_positive("balls.ball_to_powder_ratio", balls.ball_to_powder_ratio, "");
  check_positive("balls.density", balls.density, "kg/m^3");
  detail::check_int("balls.sides", balls.sides, 3, 1024);

  check_positive("numerics.time_step", numerics.time_step, "s");
  check_positive("numerics.tolerance", numerics.tolerance, "");
  detail::check_int("numerics.max_iterations", numerics.max_iterations, 1, 1000000000);
  check_non_negative("numerics.alert_distance", numerics.alert_distance, "m");
  check_non_negative("numerics.verlet_skin", numerics.verlet_skin, "m");
  if (numerics.fragments != "cells" && numerics.fragments != "rigid")
    throw input_error("numerics.fragments",
                      "must be \"cells\" or \"rigid\", got \"" + numerics.fragments + "\"");
  if (numerics.solver != "nlgs" && numerics.solver != "subspace" && numerics.solver != "anderson" &&
      numerics.solver != "focused")
    throw input_error(
        "numerics.solver",
        "must be \"nlgs\", \"subspace\", \"anderson\" or \"focused\", got \"" + numerics.solver + "\"");
  const auto sweep_kind = solver::sweep::parse_sweep_kind(numerics.sweep, "numerics.sweep");
  detail::check_int("numerics.sweep_block", numerics.sweep_block, 1, 1000000000);
  detail::check_int("numerics.sweep_parts", numerics.sweep_parts, 1, 4096);
  detail::check_int("numerics.merge_sides", numerics.merge_sides, 0, 1);
  detail::check_int("numerics.release_region", numerics.release_region, 0, 1);
  detail::check_int("numerics.relock_steps", numerics.relock_steps, 1, 1000000000);
  detail::check_int("numerics.focus_sweeps", numerics.focus_sweeps, 1, 1000000);
  detail::check_positive("numerics.focus_threshold", numerics.focus_threshold, "");
  detail::check_unit_interval("numerics.focus_threshold", numerics.focus_threshold);
  detail::check("numerics.focus_relaxation", numerics.focus_relaxation, 0, true, 2, true, "");
  detail::check("numerics.focus_extrapolation", numerics.focus_extrapolation, 0, false, 1e6, false, "");
  solver::parse_focus_order(numerics.focus_order, "numerics.focus_order");
  detail::check_int("numerics.park_open", numerics.park_open, 0, 1);
  detail::check_int("numerics.sweep_threads", numerics.sweep_threads, 0, 4096);
  if (sweep_kind == solver::sweep::sweep_kind::partitioned && numerics.solver == "anderson")
    throw input_error("numerics.solver",
                      "anderson mixes whole sweeps of one serial order and numerics.sweep = \"partitioned\" "
                      "is a parallel one: use \"nlgs\" or \"subspace\" with it, or a serial sweep");
  if (sweep_kind == solver::sweep::sweep_kind::partitioned && numerics.solver == "focused")
    throw input_error(
        "numerics.solver",
        "\"focused\" (the default) follows the sweeps of one serial order and numerics.sweep = "
        "\"partitioned\" is a parallel one: set numerics.solver = \"nlgs\" (or \"subspace\") with it, "
        "or a serial sweep");

  detail::check_int("output.samples", output.samples, 1, 1000000000);
  check_non_negative("output.vtk_interval", output.vtk_interval, "s");
  check_non_negative("output.checkpoint_interval", output.checkpoint_interval, "s");
  check_non_negative("output.settle_max_time", output.settle_max_time, "s");

  // ---- cross checks ----
  using detail::rounded;
  using detail::shortest;
  if (powder.d_min > powder.d_max)
    throw input_error("powder.d_min", "powder.d_min " + shortest(powder.d_min) + " > powder.d_max " +
                                          shortest(powder.d_max) + " by " +
                                          rounded(powder.d_min - powder.d_max) + " m");
  // A pentagon smaller than a cell would be a single cell: it could never break.
  if (powder.d_min < material.d_cell)
    throw input_error("powder.d_min", "powder.d_min " + shortest(powder.d_min) + " < material.d_cell " +
                                          shortest(material.d_cell) + " by " +
                                          rounded(material.d_cell - powder.d_min) +
                                          " m: particles must be at least one cell across");
  if (!(balls.diameter < drum.diameter))
    throw input_error("balls.diameter", "balls.diameter " + shortest(balls.diameter) +
                                            " m must be smaller than drum.diameter " +
                                            shortest(drum.diameter) + " m");
  if (!(powder.d_max < drum.diameter))
    throw input_error("powder.d_max", "powder.d_max " + shortest(powder.d_max) +
                                          " m must be smaller than drum.diameter " + shortest(drum.diameter) +
                                          " m");
  const mill_derived d = derive(*this);
  if (d.duration < numerics.time_step)
    throw input_error("numerics.time_step", "numerics.time_step " + shortest(numerics.time_step) +
                                                " s is longer than the run (" + shortest(d.duration) + " s)");
  if (output.samples > d.time_steps)
    throw input_error("output.samples", "output.samples " + std::to_string(output.samples) +
                                            " exceeds the number of time steps of the run (" +
                                            rounded(d.time_steps) + ")");
  // The settled charge takes its solid area over the bed packing fraction; more than the drum
  // cannot be placed.
  const double apparent = (d.balls_area + d.powder_area) / bed_packing_fraction;
  if (apparent > d.drum_area)
    throw input_error(
        "filling_degree",
        "powder.area " + rounded(d.powder_area) + " m^2 plus " + std::to_string(d.balls) + " balls of " +
            rounded(d.ball_area) + " m^2 settle into (V_p + V_b) / " + shortest(bed_packing_fraction) +
            " = " + rounded(apparent) + " m^2, more than the drum area " + rounded(d.drum_area) + " m^2 by " +
            rounded(apparent - d.drum_area) + " m^2 (filling degree " + rounded(d.filling_degree) + " > 1)");
}

// ---- presets -----------------------------------------------------------------------------------

namespace detail {
inline constexpr std::array<std::string_view, 11> preset_names = {"ball_size_5mm",
                                                                  "ball_size_10mm",
                                                                  "ball_size_15mm",
                                                                  "ball_size_20mm",
                                                                  "ball_size_25mm",
                                                                  "ball_number_10",
                                                                  "ball_number_20",
                                                                  "ball_number_25",
                                                                  "ball_number_30",
                                                                  "ball_number_50",
                                                                  "demo"};

/// The paper's ball-size case: constant total ball area, so N_b D_b^2 is that of 35 balls of 15 mm.
inline mill_config ball_size_case(double ball_diameter) {
  mill_config c;
  c.balls.diameter = ball_diameter;
  const double ratio = paper_ball_diameter / ball_diameter;
  c.balls.count = static_cast<int>(std::lround(paper_ball_count_at_15mm * ratio * ratio));
  return c;
}

/// The paper's ball-number case: 15 mm balls, the paper's powder area.
inline mill_config ball_number_case(int count) {
  mill_config c;
  c.balls.count = count;
  return c;
}

/// A small case that shows grinding within minutes on two cores. The drum is a third of the
/// paper's; the rpm is scaled by sqrt(R_paper / R) to keep the paper's Froude number, so the
/// charge moves in the same regime. About 50 pentagons of the paper's sizes and six 10 mm balls
/// of the paper's density (D_b / \<d0\> = 4, like ball_size_10mm). At the same Froude number the
/// impact speeds scale as sqrt(g R), so the kinetic energy an impact brings to a particle of a
/// given size scales as R: C_n is scaled with the drum (a third of the paper's 1 MPa), which keeps
/// the ratio of impact energy to fracture energy C_n l epsilon the paper's. With the paper's C_n
/// the demo's 2 revolutions split no particle (docs/validation.md, "The whole demo"). The time step
/// is five times the paper-run default (h v stays below 0.03 d_cell) and chosen for speed. The
/// tolerance and the cap are the paper-run defaults (1e-4, 1000 sweeps): a looser solve breaks
/// several times fewer interfaces (docs/validation.md). Intact fragments are solved as rigid
/// bodies with their bonds checked exactly (numerics.fragments = "rigid"), which makes the
/// converged solve affordable: 2 revolutions take about two minutes on one core.
inline mill_config demo_case() {
  mill_config c;
  const mill_config paper;
  c.drum.diameter = 0.05;
  c.drum.rpm = paper.drum.rpm * std::sqrt(paper.drum.diameter / c.drum.diameter);
  c.drum.revolutions = 2;
  constexpr double pentagons = 50;
  c.powder.area =
      pentagons * regular_polygon_area(5, 1.0) * number_mean_square_size(c.powder.d_min, c.powder.d_max);
  c.balls.diameter = 0.010;
  c.balls.count = 6;
  c.material.d_cell = 5e-4;
  c.material.c_n = paper.material.c_n * c.drum.diameter / paper.drum.diameter;
  c.numerics.time_step = 5e-5;
  c.numerics.tolerance = 1e-4;
  c.numerics.max_iterations = 1000;
  c.numerics.fragments = "rigid";
  c.output.samples = 200;
  c.output.vtk_interval = 0.05;
  c.output.checkpoint_interval = 0;
  c.output.settle_max_time = 0.5;
  return c;
}
}  // namespace detail

/// Names accepted by preset(), in the order of the paper's Table 2, then "demo".
inline std::span<const std::string_view> preset_names() {
  return detail::preset_names;
}

/// The named case; throws input_error("preset", ...) listing the known names otherwise.
inline mill_config preset(std::string_view name) {
  if (name == "ball_size_5mm") return detail::ball_size_case(0.005);
  if (name == "ball_size_10mm") return detail::ball_size_case(0.010);
  if (name == "ball_size_15mm") return detail::ball_size_case(0.015);
  if (name == "ball_size_20mm") return detail::ball_size_case(0.020);
  if (name == "ball_size_25mm") return detail::ball_size_case(0.025);
  if (name == "ball_number_10") return detail::ball_number_case(10);
  if (name == "ball_number_20") return detail::ball_number_case(20);
  if (name == "ball_number_25") return detail::ball_number_case(25);
  if (name == "ball_number_30") return detail::ball_number_case(30);
  if (name == "ball_number_50") return detail::ball_number_case(50);
  if (name == "demo") return detail::demo_case();
  std::string known;
  for (const auto n : detail::preset_names) known += (known.empty() ? "" : ", ") + std::string(n);
  throw input_error("preset", "unknown preset '" + std::string(name) + "'; known: " + known);
}

}  // namespace cdbcm::mill

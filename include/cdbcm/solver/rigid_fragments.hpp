#pragma once
// Rigid fragments: an intact fragment of bonded cells is solved as one rigid body, and its
// bonds are checked exactly afterwards (docs/theory.md, "Rigid fragments").
//
// A bonded point is rigid until it yields, so a fragment whose internal points all stick moves
// exactly as one rigid body; Gauss-Seidel over its cells would pass its load on one cell per sweep.
// Per step, with the fragments that are locked:
//   1. reduce     each locked fragment F becomes one body of the global solve: mass M = sum m_c,
//                 centroid X, inertia I = sum (I_c + m_c |x_c - X|^2), velocity from the cells'
//                 momentum (internal impulses cancel in it). Its external contacts act on it with
//                 lever arms about X; its internal bonded points leave the sweep.
//   2. solve      the body-level NLGS of nlgs.hpp on the reduced rows.
//   3. check      per locked fragment, internal impulses that balance every cell's momentum with the
//                 external impulses fixed and the rigid motion prescribed, inside every point's
//                 envelope: first the minimum-norm solution (fragment_balance.hpp, a sufficient
//                 test), and where it fails an exact feasibility solve, the cell-level NLGS over
//                 the fragment's own points with the external impulses frozen.
//   4. unlock     a fragment without admissible internal impulses becomes cells again and the step
//                 is solved again, warm-started, until every locked fragment passes.
// A fragment that is not locked relocks once all its internal points are intact and have stuck for
// `relock_steps` consecutive steps. Yielding, Delta, breakage and breakage events stay at the
// cell level: an unlocked fragment's points are swept like any other.
// The checks of step 3 run on the parallel sweep's threads when the step's order is a parallel
// one (sweep/parallel_concepts.hpp): fragments share no point, so they are independent.
//
// The fragments' poses are kept as (X, Phi) and the cells' poses and velocities are written from
// them (x_c = X + R(Phi) s_c), at the intermediate configuration and at the end of the step, so
// that detection, outputs and checkpoints keep seeing cells, and a locked fragment moves exactly
// like the same rigid polygon.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "cdbcm/bcm/disjoint_sets.hpp"
#include "cdbcm/body/body_store.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/geometry/vec.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/detail/openmp.hpp"
#include "cdbcm/solver/fragment_balance.hpp"
#include "cdbcm/solver/nlgs.hpp"
#include "cdbcm/solver/parameters.hpp"
#include "cdbcm/solver/side_merge.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/solver/sweep/parallel_concepts.hpp"
#include "cdbcm/solver/sweep/thread_tuner.hpp"

namespace cdbcm::solver {

/// How bonded cells enter the contact solve.
enum class fragment_mode : std::uint8_t {
  cells,  ///< every cell is a body and every bonded point is swept (the reference)
  rigid,  ///< an intact fragment is one rigid body, its bonds checked exactly after the solve
};

/// Settings of the rigid-fragment solve.
struct fragment_parameters {
  /// cells or rigid. Rigid by default since 2026-12-23: on the demo over six seeds its breakage
  /// statistics agree with the cell-level solve's within the seed scatter (docs/validation.md,
  /// "The whole demo") at a fifth of the time.
  fragment_mode mode = fragment_mode::rigid;
  /// Steps with every internal point intact and sticking before an unlocked fragment relocks (>= 1).
  int relock_steps = 20;
  /// Tolerance of the exact feasibility solve over a fragment's own points (velocity norm).
  double check_tolerance = 1e-8;
  /// Sweep cap of that solve; a fragment it cannot settle with every point sticking is unlocked.
  int check_max_iterations = 2000;
  /// Whether the points of one straight side between a locked fragment and another rigid body are
  /// solved as the side's two extreme points and spread back with the same force and moment
  /// (solver/side_merge.hpp).
  bool merge_sides = true;
  /// Where a locked fragment fails its check with points that must flow, whether only the cells of
  /// those points and `release_rings` rings of their glued neighbours are released from it (swept
  /// as cells from the next step on, each rejoining once its bonded points have stuck for
  /// relock_steps steps) and the rest locks again at once; otherwise (false) the whole fragment
  /// stays unlocked until it relocks. The rest's checks stay exact, so this moves only the
  /// indeterminate part of the impulses (docs/theory.md, "Rigid fragments").
  bool release_region = false;
  /// Rings of glued neighbours released with the cells of a failing check's flowing points (>= 0).
  int release_rings = 1;

  /// Throws input_error naming the field of a value out of range.
  void validate() const {
    require_in_range("fragments.relock_steps", relock_steps, 1, 1e9);
    require_in_range("fragments.release_rings", release_rings, 0, 1e6);
    require_positive("fragments.check_tolerance", check_tolerance);
    require_in_range("fragments.check_max_iterations", check_max_iterations, 1, 1e9);
  }
};

/// What the rigid-fragment solve did in one step.
struct fragment_report {
  std::uint32_t locked = 0;        ///< fragments locked when the step ended
  std::uint32_t locked_cells = 0;  ///< cells in them
  std::uint32_t checks = 0;        ///< minimum-norm checks of locked fragments
  std::uint32_t exact_checks = 0;  ///< fragments that needed the feasibility solve
  std::uint32_t exact_sweeps = 0;  ///< sweeps of those solves
  std::uint32_t unlocks = 0;       ///< fragments unlocked in this step
  std::uint32_t relocks = 0;       ///< fragments locked at the start of this step
  std::uint32_t resolves = 0;      ///< global solves after the first (because of unlocks)
  std::uint32_t released_cells =
      0;  ///< cells released from their fragments (release_region) when the step ended
  std::uint32_t reduced_points = 0;  ///< points in the last reduced sweep (0 when nothing was locked)
  /// Of them, bonded points (of unlocked fragments and released cells), swept at the cell level.
  std::uint32_t reduced_glued_points = 0;
  std::uint32_t merged_sides = 0;   ///< straight sides solved as their two ends in the last reduced sweep
  std::uint32_t merged_points = 0;  ///< interior points those sides took out of it
  double reduce_seconds = 0;        ///< building the reduced problems and writing back (s)
  double check_seconds = 0;         ///< the internal checks (s)
};

/// An interface with both points intact: it glues cells a and b. Its points are the glue points
/// `first_point` and `first_point + 1`.
struct glued_bond {
  body::body_index a = 0;         ///< candidate cell
  body::body_index b = 0;         ///< antagonist cell
  std::uint32_t first_point = 0;  ///< glue-point id of its first point
};

/// One bonded point as the material points of its two cells (each in its cell's frame).
struct glue_point {
  body::body_index a = 0;         ///< candidate cell
  body::body_index b = 0;         ///< antagonist cell
  geometry::vec2 local_a{0, 0};   ///< the point in a's frame (m)
  geometry::vec2 local_b{0, 0};   ///< the point in b's frame (m)
  geometry::vec2 normal_b{0, 1};  ///< interface normal in b's frame, towards a
};

/// Marks a contact row that is not an intact bonded point.
inline constexpr std::uint32_t no_glue = std::numeric_limits<std::uint32_t>::max();

/// Everything of one step the rigid-fragment solve reads or writes (spans into the simulation's
/// per-step arrays; the body arrays have the ground slot at index size()).
template <class PointState>
struct fragment_step {
  std::span<contact_row> rows;                           ///< cell-level rows, warm-started impulses
  std::span<const PointState> states;                    ///< per row
  std::span<laws::contact_status> status;                ///< per row
  std::span<const std::uint32_t> active;                 ///< rows in the sweep
  std::span<const geometry::vec2> positions;             ///< per row, x_c (m)
  std::span<const std::uint32_t> row_glue;               ///< per row, its glue-point id or no_glue
  std::span<body::body_velocity> velocities;             ///< cells' velocities, warm start applied
  std::span<const body::body_velocity> free_velocities;  ///< v_free per body
  std::span<const geometry::vec2> centroids;             ///< q_m per body
};

/// The fragments of a simulation's bonded cells, which of them are locked, and the reduced solve.
/// PointState is the contact law's per-point state.
template <class PointState>
class rigid_fragments {
 public:
  /// The settings (validated).
  void set_parameters(const fragment_parameters& p) {
    p.validate();
    params_ = p;
  }
  /// The settings.
  const fragment_parameters& parameters() const { return params_; }
  /// Whether the reduction is on.
  bool enabled() const { return params_.mode == fragment_mode::rigid; }

  /// The glue changed (a bond was added or broke): the fragments are rebuilt at the next step.
  void topology_changed() { dirty_ = true; }

  /// Number of fragments (connected groups of at least two glued cells).
  std::size_t fragment_count() const { return groups_.size(); }
  /// Whether fragment g is locked.
  bool locked(std::size_t g) const { return groups_[g].locked; }
  /// The cells of fragment g, ascending.
  std::span<const body::body_index> cells(std::size_t g) const { return groups_[g].cells; }
  /// The fragment of body b, or -1.
  std::int32_t fragment_of(body::body_index b) const { return b < group_of_.size() ? group_of_[b] : -1; }
  /// A number that stays the same exactly while fragment g stays locked in one rigid pose of its
  /// cells (taken anew at every lock, and after a restore), and 0 when g is not locked: two cells
  /// of g keep their relative geometry, up to rounding, while it does not change.
  std::uint64_t lock_serial(std::size_t g) const { return groups_[g].locked ? groups_[g].lock_serial : 0; }

  // --- the step's stages, called by the simulation ----------------------------------------------

  /// Start of a step: rebuilds the fragments if the glue changed, unlocks a fragment whose cells
  /// were moved from outside since the last step, and locks the fragments that are due (their
  /// cells' velocities become the fragment's rigid motion, momentum kept). `bonds` lists every
  /// interface with both points intact; `glue(p)` returns glue point p.
  template <class Glue>
  std::uint32_t begin_step(body::body_store& bodies, std::span<const glued_bond> bonds, const Glue& glue) {
    if (!enabled()) return 0;
    if (params_.release_region) update_releases(bodies, bonds);
    if (dirty_ || group_of_.size() != bodies.size()) regroup(bodies, bonds);
    dirty_ = false;
    for (group& g : groups_) {
      if (!g.locked) continue;
      if (moved_from_outside(bodies, g)) {
        unlock(g);
      } else if (!g.balance_ready) {
        build_balance(g, glue);  // after a restore
        g.lock_serial = ++lock_serials_;
      }
    }
    std::uint32_t relocked = 0;
    for (group& g : groups_) {
      if (g.locked || g.streak < params_.relock_steps) continue;
      lock(bodies, g, glue);
      record_written(bodies, g);
      ++relocked;
    }
    return relocked;
  }

  /// The intermediate configuration of the locked fragments, q_m = q + (1 - theta) h V, written to
  /// their cells' centroids and angles; the cells' start-of-step and free velocities become the
  /// fragment's rigid motion there (`velocity_minus`, and `velocities` = v- + h g).
  void place_midpoint(std::span<geometry::vec2> q_mid, std::span<double> phi_mid,
                      std::span<body::body_velocity> velocity_minus,
                      std::span<body::body_velocity> velocities, double lag, double h,
                      const geometry::vec2& gravity) {
    if (!enabled()) return;
    for (group& g : groups_) {
      if (!g.locked) continue;
      g.x_mid = g.x + lag * g.v;
      g.phi_mid = g.phi + lag * g.omega;
      const geometry::mat2 r = geometry::rotation(g.phi_mid);
      for (std::size_t k = 0; k < g.cells.size(); ++k) {
        const body::body_index c = g.cells[k];
        q_mid[c] = g.x_mid + r * g.offsets[k];
        phi_mid[c] = g.phi_mid + g.angles[k];
        const geometry::vec2 vc = g.v + geometry::cross(g.omega, geometry::vec2(q_mid[c] - g.x_mid));
        velocity_minus[c].vx = vc.x();
        velocity_minus[c].vy = vc.y();
        velocity_minus[c].omega = g.omega;
        velocities[c].vx = vc.x() + h * gravity.x();
        velocities[c].vy = vc.y() + h * gravity.y();
        velocities[c].omega = g.omega;
      }
    }
  }

  /// The contact solve of the step: the plain NLGS when no fragment is locked, the reduced solve
  /// with its checks and re-solves otherwise. Leaves every row's impulse and status and every
  /// cell's velocity as a cell-level solve would (internal points: their checked impulses).
  /// `sweep_seed` seeds the sweep order before every solve, so that a re-solve with nothing left
  /// locked is the very solve of `cells` mode.
  /// `solver` is the contact solver of the step (solver/contact_solver.hpp): it solves the reduced
  /// problem, or the cell-level one when nothing is locked, by the method params names.
  template <laws::ContactLaw Law, sweep::SweepOrder Sweep, class ContactSolver>
  solve_report solve(const fragment_step<typename Law::point_state>& s, const body::body_store& bodies,
                     const Law& law, Sweep& order, std::uint64_t sweep_seed, double theta_h, double time_step,
                     const solver_parameters& params, double impulse_floor, double velocity_floor,
                     ContactSolver& solver, fragment_report& report) {
    using clock = std::chrono::steady_clock;
    const auto seconds = [](clock::time_point a, clock::time_point b) {
      return std::chrono::duration<double>(b - a).count();
    };
    classify(s);
    for (group& g : groups_) g.unlocked_now = false;
    warm_.resize(s.rows.size());
    for (const std::uint32_t a : s.active) warm_[a] = {s.rows[a].r_t, s.rows[a].r_n};
    solve_report total;
    total.active_points = static_cast<std::uint32_t>(s.active.size());
    for (int round = 0;; ++round) {
      if (round > 0) {
        ++report.resolves;
        order.begin_step(sweep_seed);
        reapply_impulses(s);
      }
      const auto t0 = clock::now();
      const bool reduced = build_reduced(s, bodies);
      const auto t1 = clock::now();
      report.reduce_seconds += seconds(t0, t1);
      if (!reduced) {
        const solve_report r =
            solver.template solve<Law, Sweep>(s.rows, s.states, s.status, s.active, s.velocities, law, order,
                                              theta_h, time_step, params, impulse_floor, velocity_floor);
        total.iterations += r.iterations;
        total.subspace_solves += r.subspace_solves;
        total.converged = r.converged;
        total.mean_change = r.mean_change;
        total.max_change = r.max_change;
        total.parked_points = r.parked_points;
        total.released_points += r.released_points;
        total.focus_visits += r.focus_visits;
        total.focus_extrapolations += r.focus_extrapolations;
        break;
      }
      merge_sides(s, law, order, time_step, velocity_floor, report);
      report.reduced_points = static_cast<std::uint32_t>(reduced_active_.size());
      report.reduced_glued_points = static_cast<std::uint32_t>(
          std::count_if(reduced_index_.begin(), reduced_index_.end(),
                        [&](std::uint32_t a) { return s.row_glue[a] != no_glue; }));
      const solve_report r = solver.template solve<Law, Sweep>(
          reduced_rows_, reduced_states_, reduced_status_, reduced_active_, reduced_velocities_, law, order,
          theta_h, time_step, params, impulse_floor, velocity_floor);
      total.iterations += r.iterations;
      total.subspace_solves += r.subspace_solves;
      total.converged = r.converged;
      total.mean_change = r.mean_change;
      total.max_change = r.max_change;
      total.parked_points = r.parked_points;
      total.released_points += r.released_points;
      total.focus_visits += r.focus_visits;
      total.focus_extrapolations += r.focus_extrapolations;
      const auto t2 = clock::now();
      write_back(s, bodies);
      const auto t3 = clock::now();
      report.reduce_seconds += seconds(t2, t3);
      const bool unlocked = check_all(s, bodies, law, theta_h, time_step, impulse_floor, velocity_floor,
                                      check_threads(order), report);
      report.check_seconds += seconds(t3, clock::now());
      if (!unlocked) break;
    }
    note_statuses(s);
    for (const group& g : groups_)
      if (g.locked) {
        ++report.locked;
        report.locked_cells += static_cast<std::uint32_t>(g.cells.size());
      }
    report.released_cells =
        static_cast<std::uint32_t>(std::count(released_.begin(), released_.end(), std::uint8_t{1}));
    return total;
  }

  /// End of a step: the locked fragments' poses q+ = q_m + theta h V+, written to their cells with
  /// the rigid velocities; the unlocked fragments count their sticking steps.
  void end_step(body::body_store& bodies, double theta_h) {
    if (!enabled()) return;
    for (std::size_t b = 0; b < released_.size(); ++b)
      if (released_[b] != 0) released_streak_[b] = released_stuck_[b] != 0 ? released_streak_[b] + 1 : 0;
    auto vel = bodies.velocities();
    for (group& g : groups_) {
      if (!g.locked) {
        g.streak = g.all_stuck ? std::min(g.streak + 1, params_.relock_steps) : 0;
        continue;
      }
      g.x = g.x_mid + theta_h * g.v;
      g.phi = g.phi_mid + theta_h * g.omega;
      const geometry::mat2 r = geometry::rotation(g.phi);
      for (std::size_t k = 0; k < g.cells.size(); ++k) {
        const body::body_index c = g.cells[k];
        const geometry::vec2 xc = g.x + r * g.offsets[k];
        bodies.set_position(c, xc, g.phi + g.angles[k]);
        const geometry::vec2 vc = g.v + geometry::cross(g.omega, geometry::vec2(xc - g.x));
        vel[c].vx = vc.x();
        vel[c].vy = vc.y();
        vel[c].omega = g.omega;
      }
      record_written(bodies, g);
    }
  }

  /// Saves or restores the fragments, their locks and poses (the balance matrices are rebuilt).
  template <class Archive>
  void serialize(Archive& ar) {
    ar.io(dirty_);
    ar.io(built_);
    ar.io(group_of_);
    ar.io(local_of_);
    ar.io(groups_);
    ar.io(released_);
    ar.io(released_streak_);
    ar.io(to_release_);
  }

 private:
  // What one fragment's check found (tallied into the report in fragment order after the checks).
  struct check_outcome {
    bool exact = false;                           // the minimum-norm test failed: the feasibility solve ran
    bool unlocked = false;                        // that solve failed too
    std::uint32_t exact_sweeps = 0;               // its sweeps
    std::vector<body::body_index> flowing_cells;  // release_region: the cells of its flowing points
  };
  // One thread's work arrays for the checks.
  struct check_workspace {
    std::vector<double> rhs, internal_impulses;  // a fragment's balance: B and R_0
    std::vector<std::uint32_t> local_active;     // its internal points
    std::vector<laws::velocity2> saved_shift;    // their drift corrections, off during the solve
    nlgs_workspace work;
    sweep::forward order;
  };
  struct group {
    std::vector<body::body_index> cells;  // ascending
    std::vector<std::uint32_t> points;    // internal glue points
    bool locked = false;
    std::uint64_t lock_serial = 0;  // lock_serial(); not saved, taken anew after a restore
    bool all_stuck = false;         // this step: every internal point intact and sticking
    bool unlocked_now = false;      // unlocked by this round's check
    int streak = 0;
    double mass = 0, inertia = 0;  // kg/m; kg m about the centroid
    geometry::vec2 x{0, 0}, x_mid{0, 0}, v{0, 0};
    double phi = 0, phi_mid = 0, omega = 0;
    std::vector<geometry::vec2> offsets;  // s_c, the cells' centroids in the fragment frame
    std::vector<double> angles;           // psi_c, the cells' angles relative to phi
    // Not saved: rebuilt from the glue after a restore (deterministically, so bitwise alike).
    fragment_balance balance;
    bool balance_ready = false;
    std::vector<geometry::vec2> written_x;  // the poses and velocities this class wrote last,
    std::vector<double> written_phi;        // to notice a cell moved from outside
    std::vector<body::body_velocity> written_v;

    template <class Archive>
    void serialize(Archive& ar) {
      ar.io(cells);
      ar.io(points);
      ar.io(locked);
      ar.io(all_stuck);
      ar.io(streak);
      ar.io(mass);
      ar.io(inertia);
      ar.io(x);
      ar.io(x_mid);
      ar.io(v);
      ar.io(phi);
      ar.io(phi_mid);
      ar.io(omega);
      ar.io(offsets);
      ar.io(angles);
      ar.io(written_x);
      ar.io(written_phi);
      ar.io(written_v);
      if constexpr (Archive::loading) {
        balance_ready = false;
        lock_serial = 0;  // a fresh one at the next begin_step
      }
    }
  };

  // Connected components of at least two cells under the glued bonds. A component identical to an
  // old one keeps its lock and history (bonds only break in unlocked fragments, so a locked one
  // never changes); the others start unlocked, except at the first build, when every fragment is
  // intact and locks at once.
  void regroup(const body::body_store& bodies, std::span<const glued_bond> bonds) {
    const auto n = static_cast<std::uint32_t>(bodies.size());
    const bool first = !built_;
    built_ = true;
    sets_.reset(n);
    const auto joins = [&](const glued_bond& b) { return !is_released(b.a) && !is_released(b.b); };
    for (const glued_bond& b : bonds)
      if (joins(b)) sets_.unite(b.a, b.b);
    std::vector<std::int32_t> root_group(n, -1);
    std::vector<group> fresh;
    std::vector<std::int32_t> group_of(n, -1);
    // Sizes first, so that singletons are skipped.
    std::vector<std::uint32_t> size(n, 0);
    for (std::uint32_t c = 0; c < n; ++c) ++size[sets_.find(c)];
    for (std::uint32_t c = 0; c < n; ++c) {
      const std::uint32_t r = sets_.find(c);
      if (size[r] < 2) continue;
      if (root_group[r] < 0) {
        root_group[r] = static_cast<std::int32_t>(fresh.size());
        fresh.emplace_back();
      }
      group_of[c] = root_group[r];
      fresh[static_cast<std::size_t>(root_group[r])].cells.push_back(c);
    }
    for (const glued_bond& b : bonds) {
      if (!joins(b)) continue;
      const std::int32_t g = group_of[b.a];
      fresh[static_cast<std::size_t>(g)].points.push_back(b.first_point);
      fresh[static_cast<std::size_t>(g)].points.push_back(b.first_point + 1);
    }
    for (group& g : fresh) {
      std::sort(g.points.begin(), g.points.end());
      const body::body_index c0 = g.cells.front();
      const std::int32_t old = c0 < group_of_.size() ? group_of_[c0] : -1;
      if (old >= 0 && groups_[static_cast<std::size_t>(old)].cells == g.cells &&
          groups_[static_cast<std::size_t>(old)].points == g.points) {
        g = std::move(groups_[static_cast<std::size_t>(old)]);
      } else {
        // A part left by released cells locks again at once (its checks decide each step).
        g.streak = first || params_.release_region ? params_.relock_steps : 0;
      }
    }
    groups_ = std::move(fresh);
    group_of_ = std::move(group_of);
    local_of_.assign(n, 0);
    for (const group& g : groups_)
      for (std::size_t k = 0; k < g.cells.size(); ++k) local_of_[g.cells[k]] = static_cast<std::uint32_t>(k);
  }

  static bool moved_from_outside(const body::body_store& bodies, const group& g) {
    const auto vel = bodies.velocities();
    for (std::size_t k = 0; k < g.cells.size(); ++k) {
      const body::body_index c = g.cells[k];
      // Exact comparison on purpose: these are the very values written by end_step(); anything
      // else means a caller changed the cell between steps.
      if (bodies.position(c) != g.written_x[k] || bodies.angle(c) != g.written_phi[k] ||
          vel[c].vx != g.written_v[k].vx || vel[c].vy != g.written_v[k].vy ||
          vel[c].omega != g.written_v[k].omega)
        return true;
    }
    return false;
  }

  void record_written(const body::body_store& bodies, group& g) {
    const auto vel = bodies.velocities();
    g.written_x.resize(g.cells.size());
    g.written_phi.resize(g.cells.size());
    g.written_v.resize(g.cells.size());
    for (std::size_t k = 0; k < g.cells.size(); ++k) {
      g.written_x[k] = bodies.position(g.cells[k]);
      g.written_phi[k] = bodies.angle(g.cells[k]);
      g.written_v[k] = vel[g.cells[k]];
    }
  }

  // Locks g: the mass properties and pose of the union of its cells, the velocity from their
  // linear and angular momentum (both kept), the cells placed and moving rigidly.
  template <class Glue>
  void lock(body::body_store& bodies, group& g, const Glue& glue) {
    auto vel = bodies.velocities();
    double mass = 0;
    geometry::vec2 x(0, 0), p(0, 0);
    for (const body::body_index c : g.cells) {
      mass += bodies.mass(c);
      x += bodies.mass(c) * bodies.position(c);
      p += bodies.mass(c) * geometry::vec2(vel[c].vx, vel[c].vy);
    }
    x /= mass;
    double inertia = 0, spin = 0;
    for (const body::body_index c : g.cells) {
      const geometry::vec2 r = bodies.position(c) - x;
      inertia += bodies.inertia(c) + bodies.mass(c) * r.squaredNorm();
      spin += bodies.inertia(c) * vel[c].omega +
              bodies.mass(c) * geometry::cross(r, geometry::vec2(vel[c].vx, vel[c].vy));
    }
    g.mass = mass;
    g.inertia = inertia;
    g.x = x;
    g.phi = bodies.angle(g.cells.front());
    g.v = p / mass;
    g.omega = spin / inertia;
    const geometry::mat2 to_frame = geometry::rotation(-g.phi), r = geometry::rotation(g.phi);
    g.offsets.resize(g.cells.size());
    g.angles.resize(g.cells.size());
    for (std::size_t k = 0; k < g.cells.size(); ++k) {
      const body::body_index c = g.cells[k];
      g.offsets[k] = to_frame * (bodies.position(c) - x);
      g.angles[k] = bodies.angle(c) - g.phi;
      const geometry::vec2 xc = x + r * g.offsets[k];
      bodies.set_position(c, xc, g.phi + g.angles[k]);
      const geometry::vec2 vc = g.v + geometry::cross(g.omega, geometry::vec2(xc - x));
      vel[c].vx = vc.x();
      vel[c].vy = vc.y();
      vel[c].omega = g.omega;
    }
    build_balance(g, glue);
    g.locked = true;
    g.lock_serial = ++lock_serials_;
    g.streak = 0;
  }

  template <class Glue>
  void build_balance(group& g, const Glue& glue) {
    std::vector<fragment_point> points(g.points.size());
    double extent = 0;
    for (std::size_t k = 0; k < g.points.size(); ++k) {
      const glue_point gp = glue(g.points[k]);
      const std::uint32_t la = local_of_[gp.a], lb = local_of_[gp.b];
      const geometry::vec2 xa = g.offsets[la] + geometry::rotation(g.angles[la]) * gp.local_a;
      const geometry::vec2 xb = g.offsets[lb] + geometry::rotation(g.angles[lb]) * gp.local_b;
      points[k] = {la, lb, 0.5 * (xa + xb), geometry::rotation(g.angles[lb]) * gp.normal_b};
      extent = std::max(extent, points[k].position.norm());
    }
    g.balance.build(g.offsets, points, extent > 0 ? extent : 1.0);
    g.balance_ready = true;
  }

  // Whether a point's status means relative motion (sliding, plastic flow).
  static bool is_flowing(laws::contact_status status) {
    return status == laws::contact_status::slide_positive || status == laws::contact_status::slide_negative ||
           status == laws::contact_status::yielding;
  }

  // Whether row a is one of the glued points of g's balance matrix.
  template <class State>
  bool in_balance(const group& g, std::uint32_t a, const fragment_step<State>& s) const {
    const std::uint32_t p = s.row_glue[a];
    return p != no_glue && std::binary_search(g.points.begin(), g.points.end(), p);
  }

  bool just_unlocked(std::size_t g) const { return groups_[g].unlocked_now; }

  void unlock(group& g) {
    g.unlocked_now = g.locked;
    g.locked = false;
    g.streak = 0;
  }

  // Per step: which active rows are internal to which fragment (its glued points, and any other
  // point between two of its cells: a half-broken interface, cells that touch without sharing a
  // side), listed per fragment.
  template <class State>
  void classify(const fragment_step<State>& s) {
    for (group& g : groups_) g.all_stuck = true;
    internal_of_.assign(s.rows.size(), -1);
    internal_start_.assign(groups_.size() + 1, 0);
    for (const std::uint32_t a : s.active) {
      const contact_row& c = s.rows[a];
      const std::int32_t gi = fragment_of(c.i), gj = fragment_of(c.j);
      if (gi < 0 || gi != gj) continue;
      internal_of_[a] = gi;
      ++internal_start_[static_cast<std::size_t>(gi) + 1];
    }
    for (std::size_t g = 0; g < groups_.size(); ++g) internal_start_[g + 1] += internal_start_[g];
    internal_rows_.resize(internal_start_.back());
    fill_.assign(internal_start_.begin(), internal_start_.end() - 1);
    for (const std::uint32_t a : s.active)
      if (internal_of_[a] >= 0) internal_rows_[fill_[static_cast<std::size_t>(internal_of_[a])]++] = a;
    glue_row_.assign(glue_row_.size(), no_glue);
    for (std::size_t a = 0; a < s.rows.size(); ++a) {
      const std::uint32_t p = s.row_glue[a];
      if (p == no_glue) continue;
      if (p >= glue_row_.size()) glue_row_.resize(p + 1, no_glue);
      glue_row_[p] = static_cast<std::uint32_t>(a);
    }
    for (group& g : groups_) {
      if (g.locked) {
        // Every internal glue point must have its row (bonded points are always active).
        for (const std::uint32_t p : g.points)
          if (p >= glue_row_.size() || glue_row_[p] == no_glue) {
            unlock(g);
            break;
          }
      }
    }
  }

  // v = v_free + M^-1 H R over every active point: the cell-level velocities of the current
  // impulses, from which a re-solve starts.
  template <class State>
  void reapply_impulses(const fragment_step<State>& s) {
    std::copy(s.free_velocities.begin(), s.free_velocities.end(), s.velocities.begin());
    for (const std::uint32_t a : s.active) {
      const contact_row& c = s.rows[a];
      apply_impulse(c, s.velocities[c.i], s.velocities[c.j], c.r_t, c.r_n);
    }
  }

  // The reduced problem: one body per locked fragment after the n + 1 cell slots; the rows that
  // touch a locked fragment get its lever arms and Delassus blocks. Returns false when nothing is
  // locked (the caller then solves the cells directly).
  template <class State>
  bool build_reduced(const fragment_step<State>& s, const body::body_store& bodies) {
    const std::size_t slots = s.velocities.size();
    slot_of_.assign(groups_.size(), 0);
    std::size_t locked = 0;
    for (std::size_t g = 0; g < groups_.size(); ++g)
      if (groups_[g].locked) slot_of_[g] = static_cast<body::body_index>(slots + locked++);
    if (locked == 0) return false;
    reduced_velocities_.assign(s.velocities.begin(), s.velocities.end());
    reduced_velocities_.resize(slots + locked);
    for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
      const group& g = groups_[gi];
      if (!g.locked) continue;
      geometry::vec2 p(0, 0);
      double spin = 0;
      for (const body::body_index c : g.cells) {
        const auto& vc = s.velocities[c];
        const geometry::vec2 v(vc.vx, vc.vy);
        p += bodies.mass(c) * v;
        spin += bodies.inertia(c) * vc.omega + bodies.mass(c) * geometry::cross(s.centroids[c] - g.x_mid, v);
      }
      body::body_velocity& f = reduced_velocities_[slot_of_[gi]];
      f.vx = p.x() / g.mass;
      f.vy = p.y() / g.mass;
      f.omega = spin / g.inertia;
      f.inv_mass = 1.0 / g.mass;
      f.inv_inertia = 1.0 / g.inertia;
    }
    // The reduced rows are packed: the sweep then walks a contiguous array, not the scattered
    // external rows among every internal one.
    reduced_rows_.clear();
    reduced_states_.clear();
    reduced_status_.clear();
    reduced_index_.clear();
    for (const std::uint32_t a : s.active) {
      const std::int32_t inside = internal_of_[a];
      if (inside >= 0 && groups_[static_cast<std::size_t>(inside)].locked) continue;
      reduced_index_.push_back(a);
      reduced_rows_.push_back(s.rows[a]);
      reduced_states_.push_back(s.states[a]);
      reduced_status_.push_back(s.status[a]);
      contact_row& c = reduced_rows_.back();
      const std::int32_t gi = fragment_of(c.i), gj = fragment_of(c.j);
      const bool li = gi >= 0 && groups_[static_cast<std::size_t>(gi)].locked;
      const bool lj = gj >= 0 && groups_[static_cast<std::size_t>(gj)].locked;
      if (!li && !lj) continue;
      const geometry::vec2 n(c.nx, c.ny), t(-c.ny, c.nx);
      if (li) {
        const geometry::vec2 r = s.positions[a] - groups_[static_cast<std::size_t>(gi)].x_mid;
        c.i = slot_of_[static_cast<std::size_t>(gi)];
        c.rti = geometry::cross(r, t);
        c.rni = geometry::cross(r, n);
      }
      if (lj) {
        const geometry::vec2 r = s.positions[a] - groups_[static_cast<std::size_t>(gj)].x_mid;
        c.j = slot_of_[static_cast<std::size_t>(gj)];
        c.rtj = geometry::cross(r, t);
        c.rnj = geometry::cross(r, n);
      }
      set_delassus_block(c, reduced_velocities_[c.i], reduced_velocities_[c.j]);
    }
    reduced_active_.resize(reduced_rows_.size());
    for (std::size_t k = 0; k < reduced_active_.size(); ++k)
      reduced_active_[k] = static_cast<std::uint32_t>(k);
    return true;
  }

  // The straight sides of the reduced problem solved as their two ends (solver/side_merge.hpp),
  // when the law says which points obey one law and the parameters ask for it. An offset may lie
  // 1e-3 of the velocity floor from the ends' interpolation (gaps affine to about 1e-12 m).
  // With every sweep order, parallel ones included: merging was serial only for a while, after a
  // partitioned run's trajectory had changed with the thread count; with the parts as they are now
  // (the boundary in parts, the velocities copied one per cache line) the rigid-fragment walls of
  // solver/sweep/partitioned merge sides and give the same bits on one, two and measured threads.
  template <laws::ContactLaw Law, class Sweep>
  void merge_sides(const fragment_step<typename Law::point_state>& s, const Law& law, const Sweep& /*order*/,
                   double time_step, double velocity_floor, fragment_report& report) {
    report.merged_sides = report.merged_points = 0;
    side_merge_.clear();
    if constexpr (laws::HasMergeablePoints<Law>) {
      if (!params_.merge_sides) return;
      side_merge_.merge(
          reduced_rows_, reduced_states_, reduced_status_, reduced_index_, s.positions,
          std::span<body::body_velocity>(reduced_velocities_), law,
          [&](std::uint32_t k) { return s.row_glue[reduced_index_[k]] == no_glue; }, 1e-3 * velocity_floor,
          time_step);
      report.merged_sides = side_merge_.sides();
      report.merged_points = side_merge_.removed_points();
      reduced_active_.resize(reduced_rows_.size());
    }
  }

  // The reduced solution back to the cells: external impulses to their rows (a merged side's
  // spread over its points), free bodies' velocities as solved, the locked cells' velocities from
  // their fragment's rigid motion.
  template <class State>
  void write_back(const fragment_step<State>& s, const body::body_store& bodies) {
    for (std::size_t k = 0; k < reduced_index_.size(); ++k) {
      const std::uint32_t a = reduced_index_[k];
      s.rows[a].r_t = reduced_rows_[k].r_t;
      s.rows[a].r_n = reduced_rows_[k].r_n;
      s.status[a] = reduced_status_[k];
    }
    if (params_.merge_sides) side_merge_.spread(reduced_rows_, reduced_status_, s.rows, s.status);
    const std::size_t slots = s.velocities.size();
    for (std::size_t b = 0; b < slots; ++b) {
      const std::int32_t g = b < bodies.size() ? fragment_of(static_cast<body::body_index>(b)) : -1;
      if (g >= 0 && groups_[static_cast<std::size_t>(g)].locked) continue;
      s.velocities[b] = reduced_velocities_[b];
    }
    for (std::size_t gi = 0; gi < groups_.size(); ++gi) {
      group& g = groups_[gi];
      if (!g.locked) continue;
      const body::body_velocity& f = reduced_velocities_[slot_of_[gi]];
      g.v = {f.vx, f.vy};
      g.omega = f.omega;
      for (const body::body_index c : g.cells) {
        const geometry::vec2 vc = g.v + geometry::cross(g.omega, geometry::vec2(s.centroids[c] - g.x_mid));
        s.velocities[c].vx = vc.x();
        s.velocities[c].vy = vc.y();
        s.velocities[c].omega = g.omega;
      }
    }
  }

  // Threads for the internal checks: those the parallel sweep uses when the step's order is one
  // (sweep/parallel_concepts.hpp) and its thread tuner prefers them; one otherwise, so that the
  // default serial orders keep a serial step and a busy machine is not asked for a second core.
  // The checks of different fragments share nothing (a fragment's internal points join its own
  // cells), so the count changes no bit.
  template <class Sweep>
  static int check_threads(const Sweep& order) {
    if constexpr (sweep::ParallelSweepOrder<Sweep>) {
      if constexpr (requires { order.parallel(); })
        if (!order.parallel()) return 1;
      const int available = std::max(1, detail::max_threads());
      if constexpr (requires { order.thread_choice(); }) {
        const sweep::thread_tuner& tuner = order.thread_choice();
        if (tuner.fixed() > 0) return std::min(tuner.fixed(), available);
        return tuner.prefers_many() ? available : 1;
      }
      return available;
    } else {
      return 1;
    }
  }

  // The internal check of every locked fragment, on `threads` threads; true if one was unlocked.
  template <laws::ContactLaw Law>
  bool check_all(const fragment_step<typename Law::point_state>& s, const body::body_store& bodies,
                 const Law& law, double theta_h, double time_step, double impulse_floor,
                 double velocity_floor, int threads, fragment_report& report) {
    // External impulse on each cell of a locked fragment (F_x, F_y, torque about its centroid).
    external_.assign(3 * s.velocities.size(), 0.0);
    for (const std::uint32_t a : s.active) {
      const std::int32_t inside = internal_of_[a];
      if (inside >= 0 && groups_[static_cast<std::size_t>(inside)].locked) continue;
      const contact_row& c = s.rows[a];
      const double px = -c.ny * c.r_t + c.nx * c.r_n, py = c.nx * c.r_t + c.ny * c.r_n;
      external_[3 * c.i] += px;
      external_[3 * c.i + 1] += py;
      external_[3 * c.i + 2] += c.r_t * c.rti + c.r_n * c.rni;
      external_[3 * c.j] -= px;
      external_[3 * c.j + 1] -= py;
      external_[3 * c.j + 2] -= c.r_t * c.rtj + c.r_n * c.rnj;
    }
    // The feasibility solves write the velocities of their own fragment's cells only.
    if (local_velocities_.size() != s.velocities.size())
      local_velocities_.assign(s.velocities.begin(), s.velocities.end());
    to_check_.clear();
    for (std::uint32_t gi = 0; gi < groups_.size(); ++gi)
      if (groups_[gi].locked) to_check_.push_back(gi);
    outcome_.assign(to_check_.size(), check_outcome{});
    threads = std::max(1, std::min<int>(threads, static_cast<int>(to_check_.size())));
    if (check_work_.size() < static_cast<std::size_t>(threads))
      check_work_.resize(static_cast<std::size_t>(threads));
    const auto count = static_cast<std::ptrdiff_t>(to_check_.size());
    // Dynamic chunks of a few fragments: their costs differ by orders of magnitude (a passing
    // minimum-norm test against a feasibility solve of up to check_max_iterations sweeps).
    CDBCM_OMP(parallel for schedule(dynamic, 4) num_threads(threads) if (threads > 1))
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      check_workspace& w = check_work_[static_cast<std::size_t>(detail::thread_index())];
      group& g = groups_[to_check_[static_cast<std::size_t>(k)]];
      check_outcome& out = outcome_[static_cast<std::size_t>(k)];
      if (minimum_norm_admissible(s, bodies, law, g, theta_h, time_step, w)) continue;
      out.exact = true;
      if (feasible(s, law, g, theta_h, time_step, impulse_floor, velocity_floor, w, out.exact_sweeps))
        continue;
      unlock(g);
      out.unlocked = true;
      out.flowing_cells.clear();
      if (params_.release_region)
        for (const std::uint32_t a : w.local_active)
          if (is_flowing(s.status[a])) {
            out.flowing_cells.push_back(s.rows[a].i);
            out.flowing_cells.push_back(s.rows[a].j);
          }
    }
    bool unlocked = false;
    for (const check_outcome& out : outcome_) {
      ++report.checks;
      report.exact_checks += out.exact ? 1 : 0;
      report.exact_sweeps += out.exact_sweeps;
      report.unlocks += out.unlocked ? 1 : 0;
      unlocked = unlocked || out.unlocked;
      to_release_.insert(to_release_.end(), out.flowing_cells.begin(), out.flowing_cells.end());
    }
    // The points of an unlocked fragment and its contacts restart from the step's warm start (the
    // previous step's impulses), as the cell-level solve does: the reduced solve's impulses were
    // found for a body that could not deform.
    if (unlocked)
      for (const std::uint32_t a : s.active) {
        const contact_row& c = s.rows[a];
        const std::int32_t gi = fragment_of(c.i), gj = fragment_of(c.j);
        const bool touches = (gi >= 0 && just_unlocked(static_cast<std::size_t>(gi))) ||
                             (gj >= 0 && just_unlocked(static_cast<std::size_t>(gj)));
        if (!touches) continue;
        s.rows[a].r_t = warm_[a].t;
        s.rows[a].r_n = warm_[a].n;
      }
    for (group& g : groups_) g.unlocked_now = false;
    return unlocked;
  }

  // The minimum-norm internal impulses; if every point's impulse lies in its law's envelope (the
  // law's own local solve, with the velocity the rigid motion gives it, zero, returns it as
  // sticking), they are the fragment's internal impulses and the check passes.
  template <laws::ContactLaw Law>
  bool minimum_norm_admissible(const fragment_step<typename Law::point_state>& s,
                               const body::body_store& bodies, const Law& law, group& g, double theta_h,
                               double time_step, check_workspace& w) {
    if (!g.balance_ready) return false;  // rebuilt at the next lock; the exact solve decides now
    const std::size_t nc = g.cells.size();
    std::vector<double>& rhs = w.rhs;
    std::vector<double>& internal_impulses = w.internal_impulses;
    rhs.resize(3 * nc);
    const geometry::mat2 to_frame = geometry::rotation(-g.phi_mid);
    for (std::size_t k = 0; k < nc; ++k) {
      const body::body_index c = g.cells[k];
      const auto& v = s.velocities[c];
      const auto& f = s.free_velocities[c];
      const geometry::vec2 force(bodies.mass(c) * (v.vx - f.vx) - external_[3 * c],
                                 bodies.mass(c) * (v.vy - f.vy) - external_[3 * c + 1]);
      const geometry::vec2 local = to_frame * force;
      rhs[3 * k] = local.x();
      rhs[3 * k + 1] = local.y();
      rhs[3 * k + 2] = bodies.inertia(c) * (v.omega - f.omega) - external_[3 * c + 2];
    }
    internal_impulses.resize(2 * g.points.size());
    g.balance.solve(rhs, internal_impulses);
    for (std::size_t k = 0; k < g.points.size(); ++k) {
      const std::uint32_t a = glue_row_[g.points[k]];
      const contact_row& c = s.rows[a];
      laws::local_problem p;
      p.w_tt = c.w_tt;
      p.w_tn = c.w_tn;
      p.w_nn = c.w_nn;
      const double rt = internal_impulses[2 * k], rn = internal_impulses[2 * k + 1];
      p.b_t = -(c.w_tt * rt + c.w_tn * rn);
      p.b_n = -(c.w_tn * rt + c.w_nn * rn);
      p.gap = c.gap;
      p.theta_h = theta_h;
      p.time_step = time_step;
      if (law.solve_local(p, s.states[a]).status != laws::contact_status::stick) return false;
    }
    // The fragment's other internal points (not in its balance) carry nothing: admissible if the law
    // gives a point at rest no impulse (a unilateral contact at rest, an intact point of a
    // half-broken interface).
    const std::uint32_t g_index = static_cast<std::uint32_t>(&g - groups_.data());
    for (std::uint32_t k = internal_start_[g_index]; k < internal_start_[g_index + 1]; ++k) {
      const std::uint32_t a = internal_rows_[k];
      if (in_balance(g, a, s)) continue;
      const contact_row& c = s.rows[a];
      laws::local_problem p;
      p.w_tt = c.w_tt;
      p.w_tn = c.w_tn;
      p.w_nn = c.w_nn;
      p.gap = c.gap;
      p.theta_h = theta_h;
      p.time_step = time_step;
      const laws::local_solution z = law.solve_local(p, s.states[a]);
      if (z.r.t != 0 || z.r.n != 0 || is_flowing(z.status)) return false;
    }
    for (std::uint32_t k = internal_start_[g_index]; k < internal_start_[g_index + 1]; ++k) {
      const std::uint32_t a = internal_rows_[k];
      if (in_balance(g, a, s)) continue;
      s.rows[a].r_t = s.rows[a].r_n = 0;
      s.status[a] = laws::contact_status::open;
    }
    for (std::size_t k = 0; k < g.points.size(); ++k) {
      const std::uint32_t a = glue_row_[g.points[k]];
      s.rows[a].r_t = internal_impulses[2 * k];
      s.rows[a].r_n = internal_impulses[2 * k + 1];
      s.status[a] = laws::contact_status::stick;
    }
    return true;
  }

  // The exact decision: the cell-level NLGS over the fragment's own points, external impulses
  // frozen, warm-started from the points' current impulses. Admissible internal impulses exist
  // (to the solve's tolerance) if it settles with every point sticking; then its impulses are the
  // fragment's. Otherwise the fragment must deform and is unlocked, its points keeping these
  // impulses as the re-solve's warm start. The points' drift correction is off here as in the
  // minimum-norm test: a locked fragment's internal displacements do not change.
  template <laws::ContactLaw Law>
  bool feasible(const fragment_step<typename Law::point_state>& s, const Law& law, group& g, double theta_h,
                double time_step, double impulse_floor, double velocity_floor, check_workspace& w,
                std::uint32_t& sweeps) {
    for (const body::body_index c : g.cells) {
      body::body_velocity v = s.free_velocities[c];
      v.vx += v.inv_mass * external_[3 * c];
      v.vy += v.inv_mass * external_[3 * c + 1];
      v.omega += v.inv_inertia * external_[3 * c + 2];
      local_velocities_[c] = v;
    }
    w.local_active.clear();
    w.saved_shift.clear();
    const std::uint32_t g_index = static_cast<std::uint32_t>(&g - groups_.data());
    for (std::uint32_t k = internal_start_[g_index]; k < internal_start_[g_index + 1]; ++k) {
      const std::uint32_t a = internal_rows_[k];
      w.local_active.push_back(a);
      contact_row& c = s.rows[a];
      w.saved_shift.push_back(c.shift);
      c.shift = {0, 0};
      apply_impulse(c, local_velocities_[c.i], local_velocities_[c.j], c.r_t, c.r_n);
    }
    solver_parameters tight;
    tight.tolerance = params_.check_tolerance;
    tight.max_iterations = params_.check_max_iterations;
    const solve_report r = nlgs_solve<Law, sweep::forward>(
        s.rows, s.states, s.status, w.local_active, local_velocities_, law, w.order, theta_h, time_step,
        tight, impulse_floor, velocity_floor, w.work);
    sweeps = static_cast<std::uint32_t>(r.iterations);
    bool stuck = r.converged;
    for (std::size_t k = 0; k < w.local_active.size(); ++k) {
      const std::uint32_t a = w.local_active[k];
      if (is_flowing(s.status[a])) stuck = false;
      s.rows[a].shift = w.saved_shift[k];
    }
    return stuck;
  }

  bool is_released(body::body_index b) const { return b < released_.size() && released_[b] != 0; }

  // release_region, at the start of a step: the cells of the last checks' flowing points and
  // release_rings rings of their glued neighbours leave their fragments; a released cell whose
  // bonded points have all stuck for relock_steps steps (or that has no intact bond left) rejoins.
  void update_releases(const body::body_store& bodies, std::span<const glued_bond> bonds) {
    const std::size_t n = bodies.size();
    if (released_.size() != n) {
      released_.resize(n, 0);
      released_streak_.resize(n, 0);
      released_stuck_.resize(n, 1);
    }
    // Nothing to release and nobody to rejoin: the common step allocates nothing.
    if (to_release_.empty() &&
        std::find(released_.begin(), released_.end(), std::uint8_t{1}) == released_.end())
      return;
    std::vector<std::uint8_t> glued(n, 0);
    for (const glued_bond& b : bonds) glued[b.a] = glued[b.b] = 1;
    for (std::size_t b = 0; b < n; ++b)
      if (released_[b] != 0 && (released_streak_[b] >= params_.relock_steps || glued[b] == 0)) {
        released_[b] = 0;
        released_streak_[b] = 0;
        dirty_ = true;
      }
    if (to_release_.empty()) return;
    std::vector<std::uint8_t> ring(n, 0);
    for (const body::body_index c : to_release_)
      if (c < n) ring[c] = 1;
    to_release_.clear();
    for (int k = 0; k < params_.release_rings; ++k) {
      std::vector<std::uint8_t> next = ring;
      for (const glued_bond& b : bonds)
        if (ring[b.a] != 0 || ring[b.b] != 0) next[b.a] = next[b.b] = 1;
      ring.swap(next);
    }
    for (std::size_t b = 0; b < n; ++b)
      if (ring[b] != 0 && glued[b] != 0 && released_[b] == 0) {
        released_[b] = 1;
        released_streak_[b] = 0;
        dirty_ = true;
      }
  }

  // After the solve: whether every internal point of each unlocked fragment is an intact bonded
  // point that sticks (what relocking counts).
  template <class State>
  void note_statuses(const fragment_step<State>& s) {
    released_stuck_.assign(released_.size(), 1);
    for (const std::uint32_t a : s.active) {
      if (s.row_glue[a] == no_glue || s.status[a] == laws::contact_status::stick) continue;
      const contact_row& c = s.rows[a];
      if (is_released(c.i)) released_stuck_[c.i] = 0;
      if (is_released(c.j)) released_stuck_[c.j] = 0;
    }
    for (const std::uint32_t a : s.active) {
      const std::int32_t g = internal_of_.empty() ? -1 : internal_of_[a];
      if (g < 0) continue;
      group& gr = groups_[static_cast<std::size_t>(g)];
      if (gr.locked) continue;
      // Glued points must stick; other internal points (frictional) must not slide.
      if (s.row_glue[a] != no_glue ? s.status[a] != laws::contact_status::stick : is_flowing(s.status[a]))
        gr.all_stuck = false;
    }
  }

  fragment_parameters params_;
  bool dirty_ = true;
  bool built_ = false;
  std::uint64_t lock_serials_ = 0;  // the last lock_serial handed out (not saved)
  std::vector<group> groups_;
  std::vector<std::int32_t> group_of_;   // per body
  std::vector<std::uint32_t> local_of_;  // per body: its index in its fragment
  bcm::disjoint_sets sets_;
  // release_region: per body, released from its fragment; the steps its bonded points have stuck
  // since; whether they all stuck in this step. And the cells the last checks asked to release.
  std::vector<std::uint8_t> released_;
  std::vector<int> released_streak_;
  std::vector<std::uint8_t> released_stuck_;
  std::vector<body::body_index> to_release_;
  // Per-step work arrays.
  std::vector<std::int32_t> internal_of_;  // per row: the fragment it is internal to, or -1
  std::vector<std::uint32_t> internal_start_, internal_rows_, fill_;  // per fragment, its internal rows
  std::vector<std::uint32_t> glue_row_;                               // per glue point: its row this step
  std::vector<body::body_index> slot_of_;  // per fragment: its body slot in the reduced problem
  std::vector<contact_row> reduced_rows_;  // packed: the active rows outside locked fragments
  std::vector<PointState> reduced_states_;
  std::vector<laws::contact_status> reduced_status_;
  std::vector<std::uint32_t> reduced_index_;  // packed row -> row
  std::vector<std::uint32_t> reduced_active_;
  side_merge side_merge_;  // straight sides of the reduced problem solved as their two ends
  std::vector<body::body_velocity> reduced_velocities_;
  std::vector<double> external_;
  std::vector<body::body_velocity> local_velocities_;
  std::vector<laws::impulse2> warm_;         // per row: the step's warm-start impulse
  std::vector<std::uint32_t> to_check_;      // the locked fragments of this round's checks
  std::vector<check_outcome> outcome_;       // per entry of to_check_
  std::vector<check_workspace> check_work_;  // per thread of the checks
};

}  // namespace cdbcm::solver

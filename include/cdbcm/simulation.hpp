#pragma once
// The composed Contact Dynamics simulator of rigid convex polygons: simulation<Config>.
//
// One step of the Moreau-Jean theta scheme (docs/theory.md, "Time stepping"), h the step:
//   1. free velocity        v_free = v- + h g                          (dynamic bodies)
//   2. intermediate config  q_m = q- + (1 - theta) h v-                 detection happens here
//   3. detection            Verlet list (search distance alert + skin) and narrow phase
//   4. prepare              frames, lever arms, W blocks, u-, restitution shifts, activity,
//                           warm start from the previous step's impulses by contact identity
//   5. solve                nonlinear Gauss-Seidel (solver/nlgs.hpp) with the config's law,
//                           restitution rule and sweep order
//   6. positions            q+ = q_m + theta h v+
// Contacts with a positive predicted gap carry no force (the velocity-gap rule of the law).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/body/walls.hpp"
#include "cdbcm/config.hpp"
#include "cdbcm/contact/broad_phase.hpp"
#include "cdbcm/contact/contact_point.hpp"
#include "cdbcm/contact/polygon_drum.hpp"
#include "cdbcm/contact/polygon_half_plane.hpp"
#include "cdbcm/contact/polygon_polygon.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/contact_solver.hpp"
#include "cdbcm/solver/drift_projection.hpp"
#include "cdbcm/solver/linear_solver.hpp"
#include "cdbcm/solver/nlgs.hpp"
#include "cdbcm/solver/parameters.hpp"
#include "cdbcm/solver/rigid_fragments.hpp"
#include "cdbcm/solver/warm_start.hpp"

namespace cdbcm {

/// Time integration, detection and solver settings of a simulation (not its policies).
struct simulation_parameters {
  double time_step = 1e-5;           ///< h (s), > 0
  double theta = 0.5;                ///< theta of the Moreau-Jean scheme, in [0.5, 1]
  geometry::vec2 gravity{0, -9.81};  ///< m/s^2
  double alert_distance = 5e-5;      ///< points with a gap below it are kept (m), >= 0
  double verlet_skin = 1.25e-4;      ///< extra broad-phase margin (m), >= 0
  std::uint64_t seed = 0;            ///< seeds the sweep order (and nothing else here)
  solver::solver_parameters solver;  ///< NLGS tolerance, sweep cap, convergence norm
  /// Bonded cells as cells (the reference) or intact fragments as rigid bodies (solver/rigid_fragments.hpp).
  solver::fragment_parameters fragments;

  /// Throws input_error naming the field of the first parameter out of range.
  void validate() const {
    require_positive("time_step", time_step);
    require_in_range("theta", theta, 0.5, 1.0);
    require_finite("gravity.x", gravity.x());
    require_finite("gravity.y", gravity.y());
    require_non_negative("alert_distance", alert_distance);
    require_non_negative("verlet_skin", verlet_skin);
    solver.validate();
    fragments.validate();
  }
};

/// Where a contact point comes from; used to split observables by contact class.
enum class contact_source : std::uint8_t { body_body, drum, plane, bond };

/// How an interface point failed: by opening (|Delta_n| >= |Delta_t|) or by sliding.
enum class breakage_mode : std::uint8_t { tension, shear };

/// One bonded point reaching its distance threshold.
struct breakage_event {
  double time = 0;                              ///< end of the step in which it broke (s)
  geometry::vec2 position{0, 0};                ///< x_c at the step's intermediate configuration (m)
  body::body_index cell_i = 0;                  ///< first cell of the bond
  body::body_index cell_j = 0;                  ///< second cell of the bond
  std::uint32_t bond = 0;                       ///< index of the bond (add_bond's return value)
  breakage_mode mode = breakage_mode::tension;  ///< opening or sliding
};

/// Where one contact point of the last step comes from (parallel to contacts()).
struct contact_info {
  solver::contact_key key;                            ///< bodies and feature: the warm-start identity
  contact_source source = contact_source::body_body;  ///< body pair, drum, plane or bond
  std::uint32_t source_index = 0;  ///< the drum or plane of a wall contact, the bond point of a bond contact
  geometry::vec2 position{0, 0};   ///< x_c at the intermediate configuration (m)
};

/// What one call of simulation::step() did: contacts, solver convergence, energy budget,
/// breakage and the time spent per stage.
struct step_report {
  std::uint64_t step = 0;               ///< index of the step just done (0-based)
  double time = 0;                      ///< simulated time at the end of the step (s)
  std::uint32_t contacts = 0;           ///< points found by the narrow phase
  std::uint32_t warm_started = 0;       ///< active points that found their previous impulse
  bool neighbour_list_rebuilt = false;  ///< the Verlet list was rebuilt in this step
  solver::solve_report solve;           ///< sweeps, residuals, convergence
  // Energy budget of the step (J/m), exact for theta = 1/2: the change of kinetic plus potential
  // energy equals contact_work + wall_work + applied_work.
  double contact_work =
      0;  ///< sum of R.(u+ + u-)/2 over the points: minus the dissipation, <= 0 when dissipative
  double wall_work = 0;     ///< work of the driven walls, sum of R.(v_wall at x_c)
  double applied_work = 0;  ///< work of the applied forces (simulation::set_applied_force)
  /// Active points that were already separating at the start of the step (u_n- > 0) and carried
  /// a compressive impulse: the theta scheme may credit them a small O(h) positive work.
  std::uint32_t separating_points = 0;
  std::uint32_t broken_points = 0;  ///< bonded points that broke in this step
  // Wall-clock time spent in each stage (s), for profiling and the benchmarks' counters.
  double detection_seconds = 0;       ///< broad and narrow phase
  double prepare_seconds = 0;         ///< contact rows, warm start, restitution shifts
  double solve_seconds = 0;           ///< the NLGS sweeps (with the rigid fragments' reduction and checks)
  solver::fragment_report fragments;  ///< locks, checks, unlocks and re-solves of the rigid fragments
};

/// The composed Contact Dynamics simulator: rigid convex polygons, drum and plane walls, and the
/// contact law, restitution rule and sweep order named by Config. Each step() is one
/// Moreau-Jean step: free velocities, detection at the intermediate configuration
/// \f$ q_m = q + (1-\theta) h v^- \f$, the impulses by nonlinear Gauss-Seidel with warm start, then
/// \f$ v^+ = v_{free} + M^{-1} H R \f$ and \f$ q^+ = q_m + \theta h v^+ \f$.
template <SimulatorConfig Config = default_config>
class simulation {
 public:
  using config = Config;                                  ///< the policies
  using law_type = typename Config::contact_law;          ///< models laws::ContactLaw
  using restitution_type = typename Config::restitution;  ///< models restitution::RestitutionRule
  using sweep_type = typename Config::sweep_order;        ///< models solver::sweep::SweepOrder
  using point_state = typename law_type::point_state;     ///< the law's per-point memory

  /// Validates every parameter and policy (input_error names the first bad field).
  explicit simulation(const simulation_parameters& params = {}, const law_type& law = {},
                      const restitution_type& restitution = {}, const sweep_type& sweep = {})
      : params_(params), law_(law), restitution_(restitution), sweep_(sweep) {
    params_.validate();
    solver::require_method_available<law_type, solver::linear_solver_of_t<Config>>(params_.solver, sweep_);
    law_.validate();
    restitution_.validate();
    fragments_.set_parameters(params_.fragments);
  }

  // --- scene ---------------------------------------------------------------------------------
  /// A dynamic body: outline in world coordinates, density (kg/m^3), velocity (m/s), omega (rad/s).
  body::body_index add_body(const geometry::convex_polygon& shape, double density,
                            const geometry::vec2& velocity = {0, 0}, double omega = 0) {
    return bodies_.add(shape, density, body::motion::dynamic, velocity, omega);
  }
  /// A body that moves at a prescribed constant velocity whatever the contacts do.
  body::body_index add_kinematic_body(const geometry::convex_polygon& shape, const geometry::vec2& velocity,
                                      double omega = 0) {
    return bodies_.add(shape, 1.0, body::motion::kinematic, velocity, omega);
  }
  /// Makes the contacts of body b take the walls' law parameters (laws::pair_kind::against_wall:
  /// for the default laws, the wall friction wall_mu) instead of those between bodies: a dynamic
  /// body that stands for a machine part, such as a load-controlled platen or a piston. Throws
  /// input_error naming body.index for an index out of range.
  void set_wall_material(body::body_index b, bool on = true) {
    if (b >= bodies_.size())
      throw input_error("body.index", std::to_string(b) + " is not a body (there are " +
                                          std::to_string(bodies_.size()) + ")");
    if (wall_material_.size() <= b) wall_material_.resize(b + 1, 0);
    wall_material_[b] = on ? 1 : 0;
  }
  /// Whether body b's contacts take the walls' law parameters (set_wall_material).
  bool wall_material(body::body_index b) const { return b < wall_material_.size() && wall_material_[b] != 0; }
  /// A force (N/m) and a torque (N m/m) on dynamic body b, held from the next step on until set
  /// again: they enter its free velocity like gravity, v_free = v- + h (g + F / m) and
  /// omega_free = omega- + h T / I (a load-controlled platen or piston). Their work is
  /// step_report::applied_work. A bonded cell takes none: its fragment may move as one rigid body
  /// (solver/rigid_fragments.hpp). Throws input_error naming body.index for a body that is not
  /// dynamic or is bonded, and body.force for a value that is not finite.
  void set_applied_force(body::body_index b, const geometry::vec2& force, double torque = 0) {
    if (b >= bodies_.size() || !bodies_.is_dynamic(b))
      throw input_error("body.index", std::to_string(b) + " is not a dynamic body");
    for (const bond_record& bond : bonds_)
      if (bond.alive && (bond.a == b || bond.b == b))
        throw input_error("body.index",
                          std::to_string(b) + " is a bonded cell; a force on it is not supported");
    require_finite("body.force.x", force.x());
    require_finite("body.force.y", force.y());
    require_finite("body.force.torque", torque);
    if (applied_.size() <= b) applied_.resize(b + 1);
    applied_[b] = {force.x(), force.y(), torque};
  }
  /// A drum wall; returns its index in drums().
  std::size_t add_drum(const body::drum_wall& drum) {
    drum.validate();
    drums_.push_back(drum);
    return drums_.size() - 1;
  }
  /// A plane wall; returns its index in planes().
  std::size_t add_plane(const body::plane_wall& plane) {
    plane.validate();
    planes_.push_back(plane);
    return planes_.size() - 1;
  }

  /// Glues bodies a and b along their shared side with end points p and q (world coordinates at the
  /// current configuration): one interface of length |q - p| with a bonded point at each end
  /// (available when the contact law models laws::BondingLaw). While the bond lives, the pair is
  /// left out of the generic contact detection. Returns the bond index. Throws input_error naming
  /// bond.bodies for a body that carries an applied force (set_applied_force).
  std::uint32_t add_bond(body::body_index a, body::body_index b, const geometry::vec2& p,
                         const geometry::vec2& q) requires laws::BondingLaw<law_type> {
    if (a >= bodies_.size() || b >= bodies_.size() || a == b)
      throw input_error("bond.bodies", "needs two different existing bodies, got " + std::to_string(a) +
                                           " and " + std::to_string(b));
    for (const body::body_index x : {a, b})
      if (x < applied_.size() && (applied_[x].fx != 0 || applied_[x].fy != 0 || applied_[x].torque != 0))
        throw input_error("bond.bodies", std::to_string(x) +
                                             " carries an applied force (set_applied_force); a bonded cell "
                                             "takes none");
    require_finite("bond.p.x", p.x());
    require_finite("bond.p.y", p.y());
    require_finite("bond.q.x", q.x());
    require_finite("bond.q.y", q.y());
    const double length = (q - p).norm();
    require_positive("bond.length", length);
    // Normal of the side as seen from b (the antagonist), pointing towards a.
    geometry::vec2 n = geometry::perp(q - p) / length;
    if (n.dot(bodies_.position(a) - bodies_.position(b)) < 0) n = -n;
    const geometry::mat2 to_a = geometry::rotation(-bodies_.angle(a)),
                         to_b = geometry::rotation(-bodies_.angle(b));
    const auto index = static_cast<std::uint32_t>(bonds_.size());
    bonds_.push_back({a, b, length, true});
    for (const geometry::vec2& x : {p, q}) {
      bond_points_.push_back({to_a * (x - bodies_.position(a)), to_b * (x - bodies_.position(b)), to_b * n,
                              law_.make_bond_point(length)});
    }
    exclude_pair(a, b);
    fragments_.topology_changed();
    return index;
  }

  /// Leaves the pair (a, b) out of the generic contact detection until restore_pair(a, b) (for
  /// example two cells of one fragment that share only a vertex, physics.md section 5.3).
  /// Exclusions count: a pair excluded twice needs two restores.
  void exclude_pair(body::body_index a, body::body_index b) {
    if (a >= bodies_.size() || b >= bodies_.size() || a == b)
      throw input_error("excluded_pair", "needs two different existing bodies, got " + std::to_string(a) +
                                             " and " + std::to_string(b));
    if (excluded_partners_.size() < bodies_.size()) excluded_partners_.resize(bodies_.size());
    excluded_partners_[a].push_back(b);
    excluded_partners_[b].push_back(a);
  }
  /// Undoes one exclude_pair(a, b); returns false if the pair was not excluded.
  bool restore_pair(body::body_index a, body::body_index b) {
    if (a >= excluded_partners_.size() || b >= excluded_partners_.size()) return false;
    auto& pa = excluded_partners_[a];
    auto& pb = excluded_partners_[b];
    const auto ia = std::find(pa.begin(), pa.end(), b);
    const auto ib = std::find(pb.begin(), pb.end(), a);
    if (ia == pa.end() || ib == pb.end()) return false;
    pa.erase(ia);
    pb.erase(ib);
    return true;
  }
  /// True if the pair (a, b) is excluded from detection.
  bool pair_excluded(body::body_index a, body::body_index b) const {
    if (a >= excluded_partners_.size()) return false;
    const auto& pa = excluded_partners_[a];
    return std::find(pa.begin(), pa.end(), b) != pa.end();
  }

  /// Breaks both points of bond k at once (a pre-cracked particle, or a test), without a
  /// breakage event; the pair returns to the generic detection. No-op on a dead bond.
  void break_bond(std::uint32_t k) requires laws::BondingLaw<law_type> {
    if (k >= bonds_.size()) throw input_error("bond", "no bond " + std::to_string(k));
    if (!bonds_[k].alive) return;
    for (int e = 0; e < 2; ++e) {
      if constexpr (laws::HasPointStateFactory<law_type>)
        bond_points_[2 * k + e].state = law_.make_point_state(laws::pair_kind::between_bodies);
      else
        bond_points_[2 * k + e].state = point_state{};
    }
    bonds_[k].alive = false;
    restore_pair(bonds_[k].a, bonds_[k].b);
    fragments_.topology_changed();
  }

  /// Number of bonds ever added.
  std::size_t bond_count() const { return bonds_.size(); }
  /// Whether bond k still has an intact point.
  bool bond_alive(std::uint32_t k) const { return bonds_[k].alive; }
  /// The two bodies bond k glues (in add_bond's order).
  std::pair<body::body_index, body::body_index> bond_bodies(std::uint32_t k) const {
    return {bonds_[k].a, bonds_[k].b};
  }
  /// The interface length of bond k (m).
  double bond_length(std::uint32_t k) const { return bonds_[k].length; }
  /// State of point `end` (0 or 1) of bond k.
  const point_state& bond_point_state(std::uint32_t k, int end) const {
    return bond_points_[2 * k + end].state;
  }
  /// Whether point `end` (0 or 1) of bond k is still intact.
  bool bond_point_intact(std::uint32_t k, int end) const requires laws::BondingLaw<law_type> {
    return law_type::is_bonded(bond_points_[2 * k + end].state);
  }
  /// Every bonded point that broke so far, in order.
  std::span<const breakage_event> breakage_events() const { return events_; }

  /// The bodies (positions and velocities may be changed between steps).
  body::body_store& bodies() { return bodies_; }
  /// The contact solver and its work arrays (solver/contact_solver.hpp), e.g. to set on_problem.
  auto& contact_solver() { return contact_solver_; }
  /// The bodies, read-only.
  const body::body_store& bodies() const { return bodies_; }
  /// The drum walls (rate and angle may be changed between steps).
  std::span<body::drum_wall> drums() { return drums_; }
  /// The plane walls (velocity may be changed between steps).
  std::span<body::plane_wall> planes() { return planes_; }
  /// The drum walls, read-only.
  std::span<const body::drum_wall> drums() const { return drums_; }
  /// The plane walls, read-only.
  std::span<const body::plane_wall> planes() const { return planes_; }
  /// The parameters given at construction (and later solver settings).
  const simulation_parameters& parameters() const { return params_; }
  /// Changes the solver settings between steps (for example a tighter tolerance for a phase of a run).
  void set_solver_parameters(const solver::solver_parameters& solver) {
    solver.validate();
    solver::require_method_available<law_type, solver::linear_solver_of_t<Config>>(solver, sweep_);
    params_.solver = solver;
  }
  /// The contact law instance.
  const law_type& law() const { return law_; }
  /// The restitution rule instance.
  const restitution_type& restitution() const { return restitution_; }
  /// The sweep order instance.
  const sweep_type& sweep_order() const { return sweep_; }
  /// Replaces the sweep order from the next step on (a study that solves one state in several
  /// orders); throws input_error naming solver.method when the solver cannot take it.
  void set_sweep_order(const sweep_type& order) {
    solver::require_method_available<law_type, solver::linear_solver_of_t<Config>>(params_.solver, order);
    sweep_ = order;
  }
  /// Turns side merging of the rigid-fragment solve on or off from the next step on (a study that
  /// solves one state both ways; solver/side_merge.hpp).
  void set_merge_sides(bool on) {
    params_.fragments.merge_sides = on;
    fragments_.set_parameters(params_.fragments);
  }
  /// The fragments of glued cells and which are solved as rigid bodies (with fragments.mode = rigid).
  const solver::rigid_fragments<point_state>& fragments() const { return fragments_; }

  /// Simulated time (s).
  double time() const { return time_; }
  /// Steps done so far.
  std::uint64_t step_count() const { return step_; }

  // --- last step's contacts (at its intermediate configuration) ------------------------------
  /// Every contact point of the last step with its impulse (N s/m) and frame.
  std::span<const solver::contact_row> contacts() const { return rows_; }
  /// Where each point of contacts() comes from.
  std::span<const contact_info> contact_infos() const { return infos_; }
  /// The branch of the law each point of contacts() ended on.
  std::span<const laws::contact_status> contact_statuses() const { return status_; }
  /// Work of each point's impulse in the last step, R.(u+ + u-)/2 (J/m; <= 0 when it dissipates;
  /// 0 for inactive points). Sums to step_report::contact_work.
  std::span<const double> contact_work() const { return point_work_; }

  // --- energies (J/m) ------------------------------------------------------------------------
  /// Kinetic energy of the dynamic bodies (J/m).
  double kinetic_energy() const {
    double e = 0;
    for (body::body_index b = 0; b < bodies_.size(); ++b) {
      if (!bodies_.is_dynamic(b)) continue;
      e += 0.5 * bodies_.mass(b) * bodies_.velocity(b).squaredNorm() +
           0.5 * bodies_.inertia(b) * bodies_.omega(b) * bodies_.omega(b);
    }
    return e;
  }
  /// Gravitational potential energy of the dynamic bodies, zero at the origin (J/m).
  double potential_energy() const {
    double e = 0;
    for (body::body_index b = 0; b < bodies_.size(); ++b)
      if (bodies_.is_dynamic(b)) e -= bodies_.mass(b) * params_.gravity.dot(bodies_.position(b));
    return e;
  }

  // --- restart checkpoints (io/checkpoint.hpp) -------------------------------------------------
  /// Saves or restores the complete dynamic state: time, step, bodies, walls, the Verlet list,
  /// the warm-start impulses, the manifold cache, bonds and bond points, excluded pairs, events,
  /// and the last step's contacts and work arrays (what the accessors report and what the next
  /// step reuses), so that a restored simulation continues bitwise like the original. The
  /// configuration (parameters, law, restitution, sweep) is not saved: construct the simulation
  /// with the run's own, then load. The numbers of the parameters are stored and checked: a
  /// checkpoint of a run with another time step, theta, gravity, alert distance, skin, seed or
  /// solver settings is refused.
  template <class Archive>
  void serialize(Archive& ar) {
    const solver::solver_parameters& sp = params_.solver;
    // The depth only where it matters, so that the checkpoints of the other methods stay as they were.
    const double method =
        static_cast<double>(sp.method) + 1e-9 * sp.subspace_interval +
        (sp.method == solver::solver_method::anderson ? 1e-12 * sp.anderson_depth : 0.0) +
        (sp.method == solver::solver_method::focused
             ? 1e-12 * sp.focus_sweeps * (1 + sp.focus_threshold) * (1 + sp.focus_relaxation) *
                   (1 + static_cast<int>(sp.focus_pass_order)) * (1 + sp.focus_extrapolation)
             : 0.0) +
        0.25 * sp.park_open;
    const double tag[15] = {params_.time_step,
                            params_.theta,
                            params_.gravity.x(),
                            params_.gravity.y(),
                            params_.alert_distance,
                            params_.verlet_skin,
                            static_cast<double>(params_.seed),
                            sp.tolerance,
                            sp.max_factor,
                            static_cast<double>(sp.max_iterations),
                            static_cast<double>(sp.min_iterations) + 1e-3 * sp.check_every,
                            sp.relaxation,
                            static_cast<double>(params_.fragments.mode) +
                                0.5 * params_.fragments.merge_sides + 0.25 * params_.fragments.release_region,
                            params_.fragments.relock_steps + 1e-6 * params_.fragments.check_max_iterations,
                            method};
    if constexpr (Archive::loading)
      ar.expect(
          tag,
          "simulation parameters (time step, theta, gravity, alert distance, skin, seed, solver, fragments)");
    else
      ar.io(tag);
    ar.io(time_);
    ar.io(step_);
    ar.io(bodies_);
    ar.io(drums_);
    ar.io(planes_);
    ar.io(wall_material_);
    ar.io(applied_);
    ar.io(velocity_minus_);
    ar.io(q_mid_);
    ar.io(phi_mid_);
    ar.io(neighbours_);
    ar.io(rows_);
    ar.io(infos_);
    ar.io(states_);
    ar.io(status_);
    ar.io(active_);
    ar.io(contact_solver_.nlgs.order);
    ar.io(contact_solver_.nlgs.settled);
    ar.io(impulses_);
    ar.io(bond_impulses_);
    ar.io(manifold_cache_);
    ar.io(bonds_);
    ar.io(bond_points_);
    ar.io(excluded_partners_);
    ar.io(events_);
    ar.io(just_broke_);
    ar.io(point_work_);
    ar.io(bond_offset_t_);
    ar.io(impulse_floor_);
    ar.io(velocity_floor_);
    ar.io(fragments_);
    if constexpr (requires { sweep_.serialize(ar); }) sweep_.serialize(ar);
    if constexpr (Archive::loading) {  // the restored pairs are tested again
      apart_in_fragment_.clear();
      apart_pairs_.clear();
    }
  }

  // --- time stepping -------------------------------------------------------------------------
  /// Advances one time step h and reports what happened.
  step_report step() {
    const double h = params_.time_step, theta = params_.theta;
    const std::size_t n = bodies_.size();
    // The ground slot (index n) is never written: walls act through zero inverse masses.
    auto vel = bodies_.velocities();

    step_report report;
    report.step = step_;
    if (fragments_.enabled()) begin_fragments(report);

    // 1-2. Free velocity and intermediate configuration.
    velocity_minus_.assign(vel.begin(), vel.end());
    q_mid_.resize(n);
    phi_mid_.resize(n);
    for (body::body_index b = 0; b < n; ++b) {
      const auto& vm = velocity_minus_[b];
      q_mid_[b] = bodies_.position(b) + (1 - theta) * h * geometry::vec2(vm.vx, vm.vy);
      phi_mid_[b] = bodies_.angle(b) + (1 - theta) * h * vm.omega;
      if (bodies_.is_dynamic(b)) {
        vel[b].vx += h * params_.gravity.x();
        vel[b].vy += h * params_.gravity.y();
        if (b < applied_.size()) {
          vel[b].vx += h * vel[b].inv_mass * applied_[b].fx;
          vel[b].vy += h * vel[b].inv_mass * applied_[b].fy;
          vel[b].omega += h * vel[b].inv_inertia * applied_[b].torque;
        }
      }
    }
    // A locked fragment's cells sit where its rigid motion puts them (solver/rigid_fragments.hpp).
    fragments_.place_midpoint(q_mid_, phi_mid_, velocity_minus_, vel, (1 - theta) * h, h, params_.gravity);
    for (body::body_index b = 0; b < n; ++b) bodies_.update_world_geometry(b, q_mid_[b], phi_mid_[b]);
    advance_planes((1 - theta) * h);

    // 3. Detection.
    using clock = std::chrono::steady_clock;
    const auto seconds = [](clock::time_point a, clock::time_point b) {
      return std::chrono::duration<double>(b - a).count();
    };
    const auto t0 = clock::now();
    report.neighbour_list_rebuilt = detect();
    report.contacts = static_cast<std::uint32_t>(rows_.size());

    // 4. Prepare frames, blocks, shifts, activity and the warm start.
    const auto t1 = clock::now();
    if (fragments_.enabled()) velocity_free_.assign(vel.begin(), vel.end());
    report.warm_started = prepare(theta * h);

    // 5. Solve.
    const auto t2 = clock::now();
    sweep_.begin_step(derive_seed(params_.seed, step_));
    if (fragments_.enabled())
      report.solve = solve_with_fragments(report.fragments);
    else
      report.solve = contact_solver_.template solve<law_type, sweep_type>(
          rows_, states_, status_, active_, vel, law_, sweep_, theta * h, h, params_.solver, impulse_floor_,
          velocity_floor_);
    const auto t3 = clock::now();
    just_broke_.assign(rows_.size(), 0);
    advance_bonds(report);
    remember_impulses();
    account_energy(report);
    report.detection_seconds = seconds(t0, t1);
    report.prepare_seconds = seconds(t1, t2);
    report.solve_seconds = seconds(t2, t3);

    // 6. Positions at the end of the step.
    for (body::body_index b = 0; b < n; ++b) {
      const geometry::vec2 x = q_mid_[b] + theta * h * geometry::vec2(vel[b].vx, vel[b].vy);
      bodies_.set_position(b, x, phi_mid_[b] + theta * h * vel[b].omega);
    }
    fragments_.end_step(bodies_, theta * h);
    if constexpr (laws::HasDriftProjection<law_type>) project_bond_drift();
    advance_planes(theta * h);
    for (auto& d : drums_) d.angle += d.omega * h;

    time_ += h;
    ++step_;
    report.time = time_;
    return report;
  }

 private:
  // Rebuilds the fragments from the interfaces whose two points are intact (when they changed) and
  // locks those that are due.
  void begin_fragments(step_report& report) {
    glued_bonds_.clear();
    if constexpr (laws::BondingLaw<law_type>) {
      for (std::uint32_t k = 0; k < bonds_.size(); ++k)
        if (bonds_[k].alive && bodies_.is_dynamic(bonds_[k].a) && bodies_.is_dynamic(bonds_[k].b) &&
            law_type::is_bonded(bond_points_[2 * k].state) &&
            law_type::is_bonded(bond_points_[2 * k + 1].state))
          glued_bonds_.push_back({bonds_[k].a, bonds_[k].b, 2 * k});
    }
    const auto glue = [this](std::uint32_t p) {
      const auto& bp = bond_points_[p];
      return solver::glue_point{bonds_[p / 2].a, bonds_[p / 2].b, bp.local_a, bp.local_b, bp.normal_b};
    };
    report.fragments.relocks = fragments_.begin_step(bodies_, glued_bonds_, glue);
  }

  // The solve with locked fragments as rigid bodies (solver/rigid_fragments.hpp).
  solver::solve_report solve_with_fragments(solver::fragment_report& report) {
    row_positions_.resize(rows_.size());
    row_glue_.resize(rows_.size());
    for (std::size_t a = 0; a < rows_.size(); ++a) {
      row_positions_[a] = infos_[a].position;
      row_glue_[a] = solver::no_glue;
      if constexpr (laws::BondingLaw<law_type>)
        if (infos_[a].source == contact_source::bond && law_type::is_bonded(states_[a]))
          row_glue_[a] = infos_[a].source_index;
    }
    const solver::fragment_step<point_state> s{
        rows_,          states_, status_, active_, row_positions_, row_glue_, bodies_.velocities(),
        velocity_free_, q_mid_};
    const double h = params_.time_step;
    return fragments_.solve(s, bodies_, law_, sweep_, derive_seed(params_.seed, step_), params_.theta * h, h,
                            params_.solver, impulse_floor_, velocity_floor_, contact_solver_, report);
  }

  void advance_planes(double dt) {
    for (auto& p : planes_) p.point += dt * p.velocity;
  }

  bool detect() {
    const std::size_t n = bodies_.size();
    rows_.clear();
    infos_.clear();
    const double alert = params_.alert_distance;
    const bool rebuilt = neighbours_.update(q_mid_, bodies_.bounding_radii(), alert, params_.verlet_skin);

    // Sized by the last step's manifolds (it grows if more come): most neighbour pairs are
    // bonded cells, which never reach the narrow phase.
    manifold_cache_next_.reset(manifold_cache_.size());
    const auto& pairs = neighbours_.pairs();
    if (rebuilt || apart_in_fragment_.size() != pairs.size()) carry_apart_pairs(pairs);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto [a, b] = pairs[k];
      if (!bodies_.is_dynamic(a) && !bodies_.is_dynamic(b)) continue;
      // A bonded pair is handled by its bond points only (no double constraint at gap 0).
      if (a < excluded_partners_.size() && !excluded_partners_[a].empty() && pair_excluded(a, b)) continue;
      // Two cells of one locked fragment found apart since it locked stay apart: their relative
      // geometry is the fragment's rigid pose (up to rounding). About half of the narrow phase's
      // pairs at full scale (docs/performance.md, "The dense bed and the bonded step, measured again").
      std::uint64_t rigid_pose = 0;
      if (fragments_.enabled()) {
        const std::int32_t g = fragments_.fragment_of(a);
        if (g >= 0 && g == fragments_.fragment_of(b))
          rigid_pose = fragments_.lock_serial(static_cast<std::size_t>(g));
      }
      if (rigid_pose != 0 && apart_in_fragment_[k] == rigid_pose) continue;
      const solver::contact_key pair{solver::pair_key(a, b), 0};
      const contact::pair_manifold* previous = manifold_cache_.find(pair);
      const contact::pair_manifold m = contact::collide_polygons(view(a), view(b), alert, previous);
      if (m.count == 0) {
        apart_in_fragment_[k] = rigid_pose;
        continue;
      }
      manifold_cache_next_.insert(pair, m);
      const body::body_index cand = m.first_is_candidate ? a : b;
      const body::body_index anta = m.first_is_candidate ? b : a;
      for (int k = 0; k < m.count; ++k)
        push_point(m.points[k], cand, anta, {solver::pair_key(a, b), m.points[k].feature},
                   contact_source::body_body, 0);
    }
    std::swap(manifold_cache_, manifold_cache_next_);

    for (std::uint32_t w = 0; w < drums_.size(); ++w) {
      const auto& d = drums_[w];
      for (body::body_index b = 0; b < n; ++b) {
        if (!bodies_.is_dynamic(b)) continue;
        if ((q_mid_[b] - d.center).norm() + bodies_.bounding_radius(b) < d.radius - alert) continue;
        scratch_.clear();
        contact::collide_polygon_drum(view(b), d.center, d.radius, alert, scratch_);
        for (const auto& p : scratch_)
          push_point(p, b, bodies_.ground(), {solver::pair_key(b, solver::wall_id_base + w), p.feature},
                     contact_source::drum, w);
      }
    }
    for (std::uint32_t w = 0; w < planes_.size(); ++w) {
      const auto& pl = planes_[w];
      for (body::body_index b = 0; b < n; ++b) {
        if (!bodies_.is_dynamic(b)) continue;
        if ((q_mid_[b] - pl.point).dot(pl.normal) - bodies_.bounding_radius(b) > alert) continue;
        scratch_.clear();
        contact::collide_polygon_half_plane(view(b), pl.point, pl.normal, alert, scratch_);
        const auto wall_id = static_cast<std::uint32_t>(solver::wall_id_base + drums_.size() + w);
        for (const auto& p : scratch_)
          push_point(p, b, bodies_.ground(), {solver::pair_key(b, wall_id), p.feature}, contact_source::plane,
                     w);
      }
    }
    push_bond_points();
    return rebuilt;
  }

  // The Verlet list was rebuilt: the pairs found apart inside a locked fragment keep their mark
  // under the new list's order (both lists are sorted, so one merge walk), the new pairs start
  // unmarked. In a flowing charge the list is rebuilt every few steps while most fragments stay
  // locked for hundreds.
  void carry_apart_pairs(const std::vector<contact::body_pair>& pairs) {
    apart_carried_.assign(pairs.size(), 0);
    if (apart_pairs_.size() == apart_in_fragment_.size())
      for (std::size_t k = 0, o = 0; k < pairs.size() && o < apart_pairs_.size(); ++k) {
        while (o < apart_pairs_.size() && apart_pairs_[o] < pairs[k]) ++o;
        if (o < apart_pairs_.size() && apart_pairs_[o] == pairs[k]) apart_carried_[k] = apart_in_fragment_[o];
      }
    apart_in_fragment_.swap(apart_carried_);
    apart_pairs_.assign(pairs.begin(), pairs.end());
  }

  // Bonded points are persistent: their frame is rebuilt each step from the material points
  // stored in both bodies' frames, at the intermediate configuration.
  void push_bond_points() {
    bond_offset_t_.resize(bond_points_.size());
    for (std::uint32_t k = 0; k < bonds_.size(); ++k) {
      const auto& bond = bonds_[k];
      if (!bond.alive) continue;
      const geometry::mat2 ra = geometry::rotation(phi_mid_[bond.a]),
                           rb = geometry::rotation(phi_mid_[bond.b]);
      for (std::uint32_t e = 0; e < 2; ++e) {
        const auto& bp = bond_points_[2 * k + e];
        const geometry::vec2 xi = ra * bp.local_a + q_mid_[bond.a], xj = rb * bp.local_b + q_mid_[bond.b];
        const geometry::vec2 n = rb * bp.normal_b;
        const contact::contact_point point{0.5 * (xi + xj), n, (xi - xj).dot(n), 0x80000000u | (2 * k + e)};
        bond_offset_t_[2 * k + e] = (xi - xj).dot(geometry::perp(n));
        const solver::contact_key key{solver::pair_key(std::min(bond.a, bond.b), std::max(bond.a, bond.b)),
                                      point.feature};
        push_point(point, bond.a, bond.b, key, contact_source::bond, 2 * k + e);
      }
    }
  }

  // The drift of the intact points that stuck, corrected on the cells' positions after the step
  // (solver/drift_projection.hpp). The cells of locked fragments stay where their rigid motion put
  // them.
  void project_bond_drift() {
    const auto vel = bodies_.velocities();
    drift_mobility_.assign(vel.begin(), vel.end());
    if (fragments_.enabled())
      for (body::body_index b = 0; b < bodies_.size(); ++b) {
        const std::int32_t g = fragments_.fragment_of(b);
        if (g >= 0 && fragments_.locked(static_cast<std::size_t>(g)))
          drift_mobility_[b].inv_mass = drift_mobility_[b].inv_inertia = 0;
      }
    drift_targets_.clear();
    const double h = params_.time_step, theta_h = params_.theta * h;
    for (std::uint32_t a = 0; a < rows_.size(); ++a) {
      if (infos_[a].source != contact_source::bond || status_[a] != laws::contact_status::stick) continue;
      // A point between two cells that may not move (the inside of a locked fragment: most intact
      // points at full scale) has a zero block, which the projection skips (det W = 0): leaving it
      // out changes no other point's correction and saves the law's call and ten visits.
      if (!body::is_movable(drift_mobility_[rows_[a].i]) && !body::is_movable(drift_mobility_[rows_[a].j]))
        continue;
      const point_state& state = bond_points_[infos_[a].source_index].state;
      if (!law_type::is_bonded(state)) continue;
      // The law reads the point's block, gap and time step; b (the free velocity) does not enter.
      const laws::local_problem p = solver::local_problem_of(rows_[a], {0, 0}, theta_h, h);
      const laws::velocity2 d = law_.drift_to_project(p, state);
      if (d.t != 0 || d.n != 0) drift_targets_.push_back({a, d});
    }
    if (drift_targets_.empty()) return;
    solver::project_drift(rows_, drift_targets_, drift_mobility_, drift_projection_sweeps, drift_);
    for (body::body_index b = 0; b < bodies_.size(); ++b) {
      const body::body_velocity& m = drift_.moves[b];
      if (m.vx == 0 && m.vy == 0 && m.omega == 0) continue;
      bodies_.set_position(b, bodies_.position(b) + geometry::vec2(m.vx, m.vy), bodies_.angle(b) + m.omega);
    }
  }
  // Gauss-Seidel sweeps of the drift projection per step: the correction repeats every step, so a
  // partial projection suffices (solver/drift_projection.hpp).
  static constexpr int drift_projection_sweeps = 10;

  // End-of-step update of the bonded points; a bond whose two points broke is deleted and its
  // pair returns to the generic detection.
  void advance_bonds(step_report& report) {
    if constexpr (laws::BondingLaw<law_type>) {
      const auto vel = bodies_.velocities();
      const double h = params_.time_step, theta = params_.theta;
      for (std::size_t a = 0; a < rows_.size(); ++a) {
        if (infos_[a].source != contact_source::bond) continue;
        auto& bp = bond_points_[infos_[a].source_index];
        if (!law_type::is_bonded(bp.state)) continue;
        const auto& c = rows_[a];
        const laws::velocity2 u_plus = solver::relative_velocity(c, vel[c.i], vel[c.j]);
        const laws::velocity2 u_minus =
            solver::relative_velocity(c, velocity_minus_[c.i], velocity_minus_[c.j]);
        if (!law_.advance(bp.state, u_minus, u_plus, status_[a], h, theta)) continue;
        ++report.broken_points;
        just_broke_[a] = 1;
        fragments_.topology_changed();
        const std::uint32_t k = infos_[a].source_index / 2;
        const breakage_mode mode = std::abs(bp.state.delta_n) >= std::abs(bp.state.delta_t)
                                       ? breakage_mode::tension
                                       : breakage_mode::shear;
        events_.push_back({time_ + h, infos_[a].position, c.i, c.j, k, mode});
        if (!law_type::is_bonded(bond_points_[2 * k].state) &&
            !law_type::is_bonded(bond_points_[2 * k + 1].state)) {
          bonds_[k].alive = false;
          restore_pair(bonds_[k].a, bonds_[k].b);
        }
      }
    }
  }

  contact::polygon_view view(body::body_index b) const {
    return {bodies_.world_vertices(b), bodies_.world_normals(b)};
  }

  void push_point(const contact::contact_point& p, body::body_index i, body::body_index j,
                  solver::contact_key key, contact_source source, std::uint32_t source_index) {
    solver::contact_row row;
    row.i = i;
    row.j = j;
    row.nx = p.normal.x();
    row.ny = p.normal.y();
    row.gap = p.gap;
    rows_.push_back(row);
    infos_.push_back({key, source, source_index, p.position});
  }

  geometry::vec2 wall_velocity(const contact_info& info) const {
    switch (info.source) {
      case contact_source::drum:
        return drums_[info.source_index].velocity_at(info.position);
      case contact_source::plane:
        return planes_[info.source_index].velocity_at(info.position);
      default:
        return {0, 0};
    }
  }

  std::uint32_t prepare(double theta_h) {
    std::uint32_t warm = 0;
    const std::size_t m = rows_.size();
    states_.resize(m);
    status_.assign(m, laws::contact_status::inactive);
    active_.clear();
    auto vel = bodies_.velocities();
    const body::body_index ground = bodies_.ground();
    double min_mass = std::numeric_limits<double>::infinity();

    for (std::size_t a = 0; a < m; ++a) {
      auto& c = rows_[a];
      const auto& info = infos_[a];
      if (info.source == contact_source::bond)
        states_[a] = bond_points_[info.source_index].state;
      else if constexpr (laws::HasPointStateFactory<law_type>)
        states_[a] = law_.make_point_state(info.source == contact_source::body_body && !wall_material(c.i) &&
                                                   !wall_material(c.j)
                                               ? laws::pair_kind::between_bodies
                                               : laws::pair_kind::against_wall);
      else
        states_[a] = point_state{};
      const geometry::vec2 n(c.nx, c.ny), t(-c.ny, c.nx);
      const geometry::vec2 ri = info.position - q_mid_[c.i];
      const geometry::vec2 rj =
          c.j == ground ? geometry::vec2(0, 0) : geometry::vec2(info.position - q_mid_[c.j]);
      c.rti = geometry::cross(ri, t);
      c.rni = geometry::cross(ri, n);
      c.rtj = geometry::cross(rj, t);
      c.rnj = geometry::cross(rj, n);
      const auto& bi = vel[c.i];
      const auto& bj = vel[c.j];
      solver::set_delassus_block(c, bi, bj);
      if (bodies_.is_dynamic(c.i)) min_mass = std::min(min_mass, bodies_.mass(c.i));

      // Constant-velocity walls: the material velocity is the same at both ends of the step.
      const geometry::vec2 vw = wall_velocity(info);
      c.wall_t = t.dot(vw);
      c.wall_n = n.dot(vw);
      const laws::velocity2 u_minus =
          solver::relative_velocity(c, velocity_minus_[c.i], velocity_minus_[c.j]);
      c.shift = restitution_.shift(u_minus);
      if constexpr (laws::BondingLaw<law_type>) {
        // An intact point carries no restitution; its shift is the drift velocity of (B4): the
        // displacement at the start of the step (geometric, from the intermediate configuration)
        // minus the plastic one, over theta h.
        if (info.source == contact_source::bond && law_type::is_bonded(states_[a])) {
          const laws::velocity2 plastic = law_type::plastic_displacement(states_[a]);
          const double lag = (1 - params_.theta) * params_.time_step;
          c.shift = {(bond_offset_t_[info.source_index] - lag * u_minus.t - plastic.t) / theta_h,
                     (c.gap - lag * u_minus.n - plastic.n) / theta_h};
        }
      }

      laws::local_problem p;
      p.w_tt = c.w_tt;
      p.w_tn = c.w_tn;
      p.w_nn = c.w_nn;
      p.gap = c.gap;
      p.theta_h = theta_h;
      p.time_step = params_.time_step;
      p.restitution_shift = c.shift;
      c.r_t = c.r_n = 0;
      if (!law_.is_active(p, states_[a])) continue;
      status_[a] = laws::contact_status::open;
      active_.push_back(static_cast<std::uint32_t>(a));
      if (const laws::impulse2* old = previous_impulse(info)) {
        c.r_t = old->t;
        c.r_n = old->n;
        solver::apply_impulse(c, vel[c.i], vel[c.j], c.r_t, c.r_n);
        ++warm;
      }
    }
    const double g = params_.gravity.norm();
    impulse_floor_ = std::isfinite(min_mass) ? min_mass * g * params_.time_step : 0.0;
    velocity_floor_ = g * params_.time_step;
    return warm;
  }

  void account_energy(step_report& report) {
    const auto vel = bodies_.velocities();
    point_work_.assign(rows_.size(), 0.0);
    for (const std::uint32_t a : active_) {
      const auto& c = rows_[a];
      if (c.r_t == 0 && c.r_n == 0) continue;
      const laws::velocity2 u_plus = solver::relative_velocity(c, vel[c.i], vel[c.j]);
      const laws::velocity2 u_minus =
          solver::relative_velocity(c, velocity_minus_[c.i], velocity_minus_[c.j]);
      point_work_[a] = 0.5 * (c.r_t * (u_plus.t + u_minus.t) + c.r_n * (u_plus.n + u_minus.n));
      report.contact_work += point_work_[a];
      report.wall_work += c.r_t * c.wall_t + c.r_n * c.wall_n;
      if (u_minus.n > 0 && c.r_n > 0) ++report.separating_points;
    }
    // The applied forces over the step's displacement h (v- + v+) / 2 (exact for theta = 1/2).
    const double h = params_.time_step;
    for (body::body_index b = 0; b < applied_.size(); ++b) {
      const auto& f = applied_[b];
      const auto& vm = velocity_minus_[b];
      report.applied_work +=
          0.5 * h *
          (f.fx * (vm.vx + vel[b].vx) + f.fy * (vm.vy + vel[b].vy) + f.torque * (vm.omega + vel[b].omega));
    }
  }

  // The warm start of a point: its impulse of the last step if it was active and carried one.
  // Bonded points keep theirs by bond point (persistent, one array slot each), the others by
  // contact identity in the hash table: the table then holds the few thousand frictional points,
  // not the bed's 10^4-10^5 bonded ones.
  const laws::impulse2* previous_impulse(const contact_info& info) const {
    if (info.source == contact_source::bond) {
      if (info.source_index >= bond_impulses_.size()) return nullptr;
      const laws::impulse2& r = bond_impulses_[info.source_index];
      return r.t != 0 || r.n != 0 ? &r : nullptr;
    }
    return impulses_.find(info.key);
  }

  void remember_impulses() {
    impulses_.reset(impulses_.size());
    bond_impulses_.assign(bond_points_.size(), laws::impulse2{0, 0});
    for (const std::uint32_t a : active_) {
      const auto& c = rows_[a];
      // A point that just broke restarts as a frictional contact from its compressive part only.
      const laws::impulse2 r =
          just_broke_[a] ? laws::impulse2{0, std::max(c.r_n, 0.0)} : laws::impulse2{c.r_t, c.r_n};
      if (r.t == 0 && r.n == 0) continue;
      if (infos_[a].source == contact_source::bond)
        bond_impulses_[infos_[a].source_index] = r;
      else
        impulses_.insert(infos_[a].key, r);
    }
  }

  simulation_parameters params_;
  law_type law_;
  restitution_type restitution_;
  sweep_type sweep_;

  body::body_store bodies_;
  std::vector<body::drum_wall> drums_;
  std::vector<body::plane_wall> planes_;
  std::vector<std::uint8_t> wall_material_;  // per body, 1 where set_wall_material made it a machine part
  struct applied_load {
    double fx = 0, fy = 0, torque = 0;  // N/m, N/m, N m/m
  };
  std::vector<applied_load> applied_;  // per body, set_applied_force
  double time_ = 0;
  std::uint64_t step_ = 0;

  // Per-step work arrays, kept to avoid reallocation.
  std::vector<body::body_velocity> velocity_minus_;
  std::vector<geometry::vec2> q_mid_;
  std::vector<double> phi_mid_;
  contact::verlet_list neighbours_;
  std::vector<contact::contact_point> scratch_;
  std::vector<solver::contact_row> rows_;
  std::vector<contact_info> infos_;
  std::vector<point_state> states_;
  std::vector<laws::contact_status> status_;
  std::vector<std::uint32_t> active_;
  solver::contact_solver<solver::linear_solver_of_t<Config>> contact_solver_;
  solver::contact_table<laws::impulse2> impulses_;  // warm start of the points that are not bonded
  std::vector<laws::impulse2> bond_impulses_;       // warm start per bond point (0, 0: none)
  solver::contact_table<contact::pair_manifold> manifold_cache_, manifold_cache_next_;
  struct bond_record {
    body::body_index a, b;  ///< candidate and antagonist
    double length;          ///< interface length (m)
    bool alive;
  };
  struct bond_point_record {
    geometry::vec2 local_a, local_b;  ///< the material point in a's and in b's frame
    geometry::vec2 normal_b;          ///< interface normal in b's frame, pointing towards a
    point_state state;
  };
  std::vector<bond_record> bonds_;
  std::vector<bond_point_record> bond_points_;
  // Per body, the partners it must not be detected against (a handful at most: its bonded and
  // vertex-sharing neighbours), scanned linearly instead of hashing every candidate pair.
  std::vector<std::vector<body::body_index>> excluded_partners_;
  std::vector<breakage_event> events_;
  std::vector<std::uint8_t> just_broke_;
  // Per neighbour pair (the Verlet list's order, carried over when it is rebuilt): the lock_serial
  // of the locked fragment whose two cells the narrow phase found apart, or 0 (detect()). Not
  // saved: after a restore the pairs are tested again, with the same result.
  std::vector<std::uint64_t> apart_in_fragment_, apart_carried_;
  std::vector<contact::body_pair> apart_pairs_;      // the pairs apart_in_fragment_ is indexed by
  std::vector<solver::drift_target> drift_targets_;  // the drift projection's points, its
  std::vector<body::body_velocity> drift_mobility_;  // bodies' mobilities
  solver::drift_workspace drift_;                    // and its buffers
  std::vector<double> point_work_;
  std::vector<double> bond_offset_t_;  // per bond point: tangential offset t.(x_i - x_j) (m)
  double impulse_floor_ = 0;
  double velocity_floor_ = 0;
  // Rigid fragments (fragments.mode = rigid): the reduction and its per-step inputs.
  solver::rigid_fragments<point_state> fragments_;
  std::vector<solver::glued_bond> glued_bonds_;
  std::vector<body::body_velocity> velocity_free_;
  std::vector<geometry::vec2> row_positions_;
  std::vector<std::uint32_t> row_glue_;
};

}  // namespace cdbcm

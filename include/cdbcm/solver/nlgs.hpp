#pragma once
// Body-level nonlinear Gauss-Seidel ("exchange local-global" form): the contact points are
// visited one at a time in the order the sweep policy gives; each solves its 2x2 local problem
// exactly with every other impulse frozen and pushes the impulse change straight into the two
// body velocities, so the global Delassus matrix is never built (Jean, Moreau; Box2D's
// sequential impulses are the same loop).
//
//   u   = H^T v (+ wall term)     current relative velocity of the point
//   b   = u - W R                 velocity without the point's own impulse
//   R*  = law.solve_local(W, b)   exact local solution (with the quotients that stay the same for
//                                 the step taken once per solve, where the law has them:
//                                 laws/local_factors.hpp)
//   R  <- w R* + (1 - w) R        relaxation (w = 1 by default)
//   v_i += M_i^-1 H_i dR, v_j -= M_j^-1 H_j dR
//
// With a sweep order that models sweep::ParallelSweepOrder (sweep/partitioned.hpp, or a run-time
// choice that is parallel now: sweep::sweeps_in_parts) each sweep visits the policy's parts concurrently
// under OpenMP (parts share no movable body, so no two threads touch the same velocity; immovable bodies such
// as the walls' ground slot are read but never written), then its boundary parts concurrently where the
// order splits its boundary, and the rest of the boundary on one thread. The
// convergence sums are combined in part order, never in thread order, so the result depends on the parts
// only. Without OpenMP the same loop runs serially and gives the same bits.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/local_factors.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/detail/openmp.hpp"
#include "cdbcm/solver/open_parking.hpp"
#include "cdbcm/solver/parameters.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"
#include "cdbcm/solver/sweep/parallel_concepts.hpp"

namespace cdbcm::solver {

namespace detail {

/// The sweep loop's attributes: one out-of-line body per law and velocity record (noinline), into
/// which every call of a visit is inlined (flatten), in particular the law's local solve. Left to
/// the inliner, the choice depended on how many places call the loop: a third call site (the
/// boundary parts of the partitioned order) made GCC call bonded_cell::solve_local out of line,
/// and every visit cost 28 % more (35.2 against 27.4 ns on the mill's reduced solve).
#if defined(__GNUC__) || defined(__clang__)
#define CDBCM_SWEEP_LOOP [[gnu::flatten, gnu::noinline]]
#else
#define CDBCM_SWEEP_LOOP
#endif

#if defined(__GNUC__) || defined(__clang__)
#define CDBCM_PREFETCH(address) __builtin_prefetch(address)
#else
#define CDBCM_PREFETCH(address) ((void)(address))
#endif

/// How far ahead in the visiting sequence the sweep loop prefetches: the rows this many visits
/// ahead, and the two bodies and point state half as far (their indices are read from the row,
/// which must have arrived first). A random visit waits a memory latency (about 100 ns when the
/// rows no longer fit the caches, docs/performance.md "Roofline") several times; with the next
/// visits' addresses known from the sequence, those loads overlap. 16 visits at about 30 ns
/// each cover the latency twice.
inline constexpr std::size_t prefetch_rows_ahead = 16;

/// Hints the three cache lines of a row (136 bytes, not line-aligned).
inline void prefetch_row(const contact_row* row) {
  const char* bytes = reinterpret_cast<const char*>(row);
  CDBCM_PREFETCH(bytes);
  CDBCM_PREFETCH(bytes + 64);
  CDBCM_PREFETCH(bytes + sizeof(contact_row) - 1);
}

/// Convergence sums of one sweep, or of one part of it.
struct sweep_sums {
  double change = 0, impulse = 0, max_change = 0;
};

/// Adds the impulse increment like apply_impulse but leaves immovable bodies (zero inverse mass
/// and inertia: the ground slot, kinematic bodies) unwritten, so that concurrent parts sharing a
/// wall do not race on it; the values of movable bodies are the same bits.
inline void apply_impulse_to_movable(const contact_row& c, body::body_velocity& bi, body::body_velocity& bj,
                                     double d_t, double d_n) {
  const double px = -c.ny * d_t + c.nx * d_n, py = c.nx * d_t + c.ny * d_n;
  if (body::is_movable(bi)) {
    bi.vx += bi.inv_mass * px;
    bi.vy += bi.inv_mass * py;
    bi.omega += bi.inv_inertia * (d_t * c.rti + d_n * c.rni);
  }
  if (body::is_movable(bj)) {
    bj.vx -= bj.inv_mass * px;
    bj.vy -= bj.inv_mass * py;
    bj.omega -= bj.inv_inertia * (d_t * c.rtj + d_n * c.rnj);
  }
}

/// A body's velocity record alone on a 64-byte cache line. The parallel sweep works on a copy of
/// the velocities in this form: the parts' bodies are interleaved in storage (a part is a region of
/// the contact graph, not a range of indices), so with 40-byte records half the lines the parts
/// write hold bodies of both, and every visit would bounce such a line between the cores (false
/// sharing: measured, each part's sweep 35 % slower on two threads than on one).
struct alignas(64) line_velocity : body::body_velocity {};
static_assert(sizeof(line_velocity) == 64);

/// The inputs of a sweep shared by the serial and the parallel loops; run() visits a sequence.
/// Body is the velocity record: body::body_velocity, or line_velocity for the parallel copy.
template <class Law, class Body = body::body_velocity>
struct nlgs_pass {
  std::span<contact_row> rows;
  std::span<const typename Law::point_state> states;
  std::span<laws::contact_status> status;
  std::span<Body> bodies;
  const Law& law;
  laws::velocity2* settled;
  double theta_h, time_step, relax;
  bool by_velocity;
  /// Where a measured sweep of the velocity norm stores each point's |dU|^2 (indexed like rows), or
  /// nothing (nullptr): the focused passes' choice of points (solver/focused_passes.hpp).
  double* point_change = nullptr;
  /// The points' step-constant quotients (laws/local_factors.hpp), indexed like rows, where the law
  /// has them (requirement (10)); without them (nullptr) every visit divides.
  const laws::local_factors* factors = nullptr;

  /// Visits the points of `sequence` in turn. With `prefetch`, each visit first hints the memory of
  /// the visits ahead (prefetch_rows_ahead): the same loads and arithmetic, hence the same bits.
  /// The choice is a run-time flag inside one compiled loop, not a second instantiation: with
  /// contraction allowed (-ffp-contract=fast, -march=native) GCC fused the arithmetic of two
  /// instantiations differently, and the bits parted (tests/solver/sweep/partitioned.test.cpp).
  template <bool SkipImmovable>
  sweep_sums run(std::span<const std::uint32_t> sequence, bool measure, bool record,
                 bool prefetch = false) const {
    if (!measure && !record) return visit<SkipImmovable, true>(sequence, false, false, prefetch);
    return visit<SkipImmovable, false>(sequence, measure, record, prefetch);
  }

  /// run() with the prefetching chosen at run time (`far`: the rows outgrow the private caches).
  template <bool SkipImmovable>
  sweep_sums run_at(std::span<const std::uint32_t> sequence, bool measure, bool record, bool far) const {
    return run<SkipImmovable>(sequence, measure, record, far);
  }

 private:
  /// The loop of run(). Plain: a sequence that neither measures nor records (most of a solve's
  /// visits: 3 sweeps in 5, 3 passes in 5), compiled without those branches and the sums they keep
  /// live, which took registers from the visit (stack spills; measured in docs/performance.md,
  /// "The local solve's divisions"). The same arithmetic, hence the same bits as one loop for both
  /// (in a build that contracts, which sweeps are plain is still fixed by the schedule alone).
  template <bool SkipImmovable, bool Plain>
  CDBCM_SWEEP_LOOP sweep_sums visit(std::span<const std::uint32_t> sequence, bool measure_arg,
                                    bool record_arg, bool prefetch) const {
    const bool measure = !Plain && measure_arg, record = !Plain && record_arg;
    double sum_change = 0, sum_impulse = 0, max_change = 0;
    const std::size_t n = sequence.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t a = sequence[k];
      if (prefetch) {
        constexpr std::size_t far = prefetch_rows_ahead, near = prefetch_rows_ahead / 2;
        if (k + far < n) prefetch_row(&rows[sequence[k + far]]);
        if (k + near < n) {
          const std::uint32_t b = sequence[k + near];
          const contact_row& ahead = rows[b];
          CDBCM_PREFETCH(&bodies[ahead.i]);
          CDBCM_PREFETCH(&bodies[ahead.j]);
          CDBCM_PREFETCH(&states[b]);
          if (factors != nullptr) CDBCM_PREFETCH(&factors[b]);
          if (by_velocity && (measure || record)) CDBCM_PREFETCH(&settled[b]);
        }
      }
      contact_row& c = rows[a];
      body::body_velocity& bi = bodies[c.i];  // a line_velocity is one
      body::body_velocity& bj = bodies[c.j];
      const laws::velocity2 u = relative_velocity(c, bi, bj);
      const laws::local_problem p = local_problem_of(c, u, theta_h, time_step);
      laws::local_solution s;
      if constexpr (laws::HasLocalFactors<Law>) {
        s = factors != nullptr ? law.solve_local(p, states[a], factors[a]) : law.solve_local(p, states[a]);
      } else {
        s = law.solve_local(p, states[a]);
      }
      if (measure && by_velocity) {
        const laws::velocity2 last = settled[a];
        const double du2 = (u.t - last.t) * (u.t - last.t) + (u.n - last.n) * (u.n - last.n);
        sum_change += du2;
        max_change = std::max(max_change, du2);
        if (point_change != nullptr) point_change[a] = du2;
        const double wr_t = c.w_tt * s.r.t + c.w_tn * s.r.n, wr_n = c.w_tn * s.r.t + c.w_nn * s.r.n;
        sum_impulse += wr_t * wr_t + wr_n * wr_n;
      }
      double new_t = s.r.t, new_n = s.r.n;
      if (relax != 1.0) {
        new_t = relax * new_t + (1 - relax) * c.r_t;
        new_n = relax * new_n + (1 - relax) * c.r_n;
      }
      const double d_t = new_t - c.r_t, d_n = new_n - c.r_n;
      c.r_t = new_t;
      c.r_n = new_n;
      if constexpr (SkipImmovable) {
        // One status byte per point: 64 points of both parts share a cache line, so an
        // unconditional store would bounce the line between the cores at every visit (false
        // sharing); the status rarely changes after the first sweeps.
        if (status[a] != s.status) status[a] = s.status;
      } else {
        status[a] = s.status;
      }
      if constexpr (SkipImmovable)
        apply_impulse_to_movable(c, bi, bj, d_t, d_n);
      else
        apply_impulse(c, bi, bj, d_t, d_n);
      if (record) {
        // The velocity this point is left with: W R + b with the new impulse.
        settled[a] = {p.b_t + c.w_tt * new_t + c.w_tn * new_n, p.b_n + c.w_tn * new_t + c.w_nn * new_n};
      }
      if (measure && !by_velocity) {
        const double change = std::hypot(d_t, d_n);
        sum_change += change;
        max_change = std::max(max_change, change);
        sum_impulse += std::hypot(new_t, new_n);
      }
    }
    return {sum_change, sum_impulse, max_change};
  }
};

/// Whether a sweep over `rows` prefetches (solver_parameters::prefetch_above_bytes): below the
/// bound the rows, states and bodies stay in the private caches, where the hints would only cost
/// instructions.
inline bool rows_outgrow_caches(std::span<const contact_row> rows, const solver_parameters& params) {
  return rows.size() * sizeof(contact_row) > params.prefetch_above_bytes;
}

/// Residuals of a checked sweep into report; true when both are below their bounds.
inline bool residuals_converged(solve_report& report, const sweep_sums& sums, bool by_velocity,
                                double n_active, const solver_parameters& params, double impulse_floor,
                                double velocity_floor) {
  // The floors keep the ratios finite and meaningful when nearly every point is unloaded.
  if (by_velocity) {
    const double scale =
        std::max({std::sqrt(sums.impulse / n_active), velocity_floor, std::numeric_limits<double>::min()});
    report.mean_change = std::sqrt(sums.change / n_active) / scale;
    report.max_change = std::sqrt(sums.max_change) / scale;
  } else {
    const double mean_impulse =
        std::max({sums.impulse / n_active, impulse_floor, std::numeric_limits<double>::min()});
    report.mean_change = sums.change / (n_active * mean_impulse);
    report.max_change = sums.max_change / mean_impulse;
  }
  return report.mean_change < params.tolerance && report.max_change < params.max_factor * params.tolerance;
}

}  // namespace detail

/// Point visits per segment of a parallel solve, the unit in which its thread count is chosen
/// (sweep/thread_tuner.hpp): about 4 ms of sweeping at 30 ns per visit, long against the cost of
/// opening a parallel region (microseconds), short against a solve (up to 3000 sweeps).
inline constexpr std::size_t parallel_segment_visits = std::size_t{1} << 17;

/// Work arrays of the solver, kept between steps so that a step allocates nothing once sized.
struct nlgs_workspace {
  std::vector<std::uint32_t> order;           ///< the points in the order of the current sweep
  std::vector<laws::velocity2> settled;       ///< each point's relative velocity right after its last solve
  std::vector<detail::sweep_sums> part_sums;  ///< per part of a parallel sweep order
  std::vector<detail::line_velocity> lines;   ///< the velocities, one per cache line, for a parallel sweep
  open_parking parking;                       ///< the open points held out of the sweep
  std::vector<std::uint32_t> released;        ///< parked points released during a parallel solve
  std::vector<double> point_change;  ///< |dU|^2 per point of the last measured sweep (hooks that ask)
  std::vector<laws::local_factors>
      factors;  ///< per row: the law's step-constant quotients (requirement (10))
};

namespace detail {
/// Takes the law's step-constant quotients of the points in `active` into work.factors (sized to
/// rows, so that a pointer taken before stays valid) and returns its data, or nullptr for a law
/// without requirement (10). Four divisions per point once per solve, against two or three per
/// visit (laws/local_factors.hpp).
template <class Law>
const laws::local_factors* take_local_factors(std::span<const contact_row> rows,
                                              std::span<const typename Law::point_state> states,
                                              std::span<const std::uint32_t> active, const Law& law,
                                              double theta_h, double time_step, nlgs_workspace& work) {
  if constexpr (laws::HasLocalFactors<Law>) {
    work.factors.resize(rows.size());
    for (const std::uint32_t a : active)
      work.factors[a] =
          law.local_factors_of(local_problem_of(rows[a], {0, 0}, theta_h, time_step), states[a]);
    return work.factors.data();
  } else {
    return nullptr;
  }
}
}  // namespace detail

/// What a solver built on nlgs_solve's serial sweeps does around each sweep; this default does
/// nothing (plain Gauss-Seidel). Anderson mixing (solver/anderson_acceleration.hpp) and the
/// focused passes (solver/focused_passes.hpp) are others. A hooks type with a member
/// `static constexpr bool wants_point_changes = true` gets work.point_change filled by every
/// measured sweep of the velocity norm.
struct plain_sweeps {
  /// Whether the sweep order is arranged before every sweep (true) or before the first only.
  static constexpr bool arrange_every_sweep = true;
  /// Called before sweep number `sweep` (0-based).
  void before_sweep(int /*sweep*/) {}
  /// Called after sweep number `sweep` when it did not meet the tolerance.
  void after_sweep(int /*sweep*/) {}
};

/// Sweeps the points listed in `active` (indices into rows) until convergence or the cap.
/// Impulses in rows are the starting point (warm start) and must already be applied to the
/// body velocities. `impulse_floor` (N s/m) is the smallest meaningful mean impulse (the weight
/// impulse of the lightest body over one step) and `velocity_floor` (m/s) the smallest
/// meaningful velocity change (gravity over one step). `hooks` (plain_sweeps' interface) acts
/// around each sweep of a serial order; a parallel order takes plain sweeps only.
template <laws::ContactLaw Law, sweep::SweepOrder Sweep, class Hooks = plain_sweeps>
solve_report nlgs_solve(std::span<contact_row> rows, std::span<const typename Law::point_state> states,
                        std::span<laws::contact_status> status, std::span<const std::uint32_t> active,
                        std::span<body::body_velocity> bodies, const Law& law, Sweep& order, double theta_h,
                        double time_step, const solver_parameters& params, double impulse_floor,
                        double velocity_floor, nlgs_workspace& work, Hooks&& hooks = Hooks{}) {
  using hooks_type = std::remove_cvref_t<Hooks>;
  solve_report report;
  report.active_points = static_cast<std::uint32_t>(active.size());
  if (active.empty()) return report;

  const bool by_velocity = params.norm == convergence_norm::velocity_change;
  if (by_velocity) work.settled.resize(rows.size());
  const double n_active = static_cast<double>(active.size());
  double* point_change = nullptr;
  if constexpr (requires { hooks_type::wants_point_changes; }) {
    if (hooks_type::wants_point_changes && by_velocity) {
      work.point_change.assign(rows.size(), 0.0);
      point_change = work.point_change.data();
    }
  }
  const laws::local_factors* factors =
      detail::take_local_factors<Law>(rows, states, active, law, theta_h, time_step, work);
  const detail::nlgs_pass<Law> pass{rows,        states,       status,
                                    bodies,      law,          work.settled.data(),
                                    theta_h,     time_step,    params.relaxation,
                                    by_velocity, point_change, factors};
  // Which sweeps measure the residual: the velocity norm compares a point's velocity at this
  // visit with the one it settled at in the previous sweep, so that sweep must record it.
  const auto checked = [&](int sweep) {
    return (sweep + 1) >= params.min_iterations &&
           ((sweep + 1) % params.check_every == 0 || sweep + 1 == params.max_iterations);
  };
  // The watch of the parked points after sweep `sweep` (solver/open_parking.hpp), the same in the
  // serial and the parallel loops. On a checked sweep each parked point's velocity change enters
  // `sums` (if measured) and a point its law asks an impulse of moves to `swept`; a release at the
  // cap's checked sweep earns the solve check_every more sweeps (`limit`), once (`extended`). The
  // sweep before a checked one records their velocities. `view` is the velocity records swept.
  // Returns whether a point was released.
  const auto watch_parked = [&](int sweep, bool measure, bool record, auto view, detail::sweep_sums& sums,
                                std::vector<std::uint32_t>& swept, int& limit, bool& extended) {
    bool released = false;
    if (checked(sweep)) {
      const parked_sums extra =
          work.parking.check(std::span<const contact_row>(rows), states, view, law, theta_h, time_step,
                             by_velocity, work.settled, swept, released);
      if (measure) {
        sums.change += extra.change;
        sums.max_change = std::max(sums.max_change, extra.max_change);
      }
      if (released && sweep + 1 >= limit && !extended) {
        limit = sweep + 1 + params.check_every;
        extended = true;
      }
    }
    if (record) work.parking.record(std::span<const contact_row>(rows), view, std::span(work.settled));
    return released;
  };

  report.converged = false;
  bool in_parts = false;
  if constexpr (sweep::ParallelSweepOrder<Sweep>) {
    in_parts = sweep::sweeps_in_parts(order);
    if constexpr (!std::is_same_v<hooks_type, plain_sweeps>) {
      // A run-time order that is parallel now (contact_solver refuses the combination earlier,
      // with the field to blame); a compile-time one never gets here with hooks.
      if (in_parts) throw std::invalid_argument("nlgs_solve: a parallel sweep order takes plain sweeps only");
    }
  }
  if constexpr (sweep::ParallelSweepOrder<Sweep> && std::is_same_v<hooks_type, plain_sweeps>) {
    if (in_parts) {
      // Open points parked as in a serial sweep (solver/open_parking.hpp): the parts are cut from
      // the points swept; the parked ones are checked on one thread at every checked sweep, and a
      // point released joins the points swept on one thread at the end of every sweep.
      work.order.clear();
      work.released.clear();
      work.parking.reset_released();
      if (params.park_open)
        work.parking.split(std::span<const contact_row>(rows), states, active,
                           std::span<const body::body_velocity>(bodies), law, theta_h, time_step, work.order);
      else
        work.order.assign(active.begin(), active.end());
      const bool parking = params.park_open && work.parking.parked() > 0;
      order.partition(rows, std::span<const std::uint32_t>(work.order), bodies);
      const std::uint32_t parts = order.parts();
      std::uint32_t boundary_parts = 0;
      if constexpr (sweep::SplitsBoundary<Sweep>) boundary_parts = order.boundary_parts();
      work.part_sums.resize(parts + boundary_parts);
      // The sweeps work on a copy of the velocities with one body per cache line (line_velocity);
      // same values, same arithmetic, same bits.
      work.lines.resize(bodies.size());
      for (std::size_t b = 0; b < bodies.size(); ++b)
        static_cast<body::body_velocity&>(work.lines[b]) = bodies[b];
      const std::span<const detail::line_velocity> lines_read(work.lines);
      const detail::nlgs_pass<Law, detail::line_velocity> lined{rows,        states,    status,
                                                                work.lines,  law,       work.settled.data(),
                                                                theta_h,     time_step, params.relaxation,
                                                                by_velocity, nullptr,   factors};
      const bool far_rows = detail::rows_outgrow_caches(rows, params);
      const int available = std::max(1, std::min(static_cast<int>(parts), detail::max_threads()));
      // Segments of about parallel_segment_visits visits, each with the thread count the order's
      // tuner chooses (optional requirement (11); without one, every available thread).
      const std::size_t swept = std::max<std::size_t>(1, work.order.size());
      const int per_segment = static_cast<int>(std::max<std::size_t>(1, parallel_segment_visits / swept));
      bool stop = false;
      // A point released at the cap's checked sweep earns the solve check_every more sweeps, once,
      // as in the serial loop.
      int limit = params.max_iterations;
      bool extended = false;
      for (int first = 0, last = 0; first < limit && !stop; first = last) {
        int length = per_segment;
        [[maybe_unused]] int threads = available;
        if constexpr (requires { order.thread_choice(); }) threads = order.thread_choice().choose(available);
        // A probe of the other count may be a shorter segment (on a busy machine two threads can
        // cost 30 times one): the trajectory does not depend on where segments end.
        if constexpr (requires { order.thread_choice().segment_length(1); })
          length = order.thread_choice().segment_length(per_segment);
        last = std::min(limit, first + length);
        const auto started = std::chrono::steady_clock::now();
        // One parallel region per segment (one thread: no team, the same loop); per sweep a
        // barrier after the parts, one after the boundary parts (optional requirement (12)) and
        // one after the remainder of the boundary (the end of `single`), which also publishes
        // `stop` to every thread. Parts are handed out one at a time: with more parts than
        // threads, a thread that the system holds back delays the sweep by one part, not by a
        // fixed share of it.
        CDBCM_OMP(parallel num_threads(threads) if (threads > 1))
        for (int sweep = first; sweep < last && !stop; ++sweep) {
          const bool measure = checked(sweep) && (!by_velocity || sweep > 0);
          const bool record = by_velocity && checked(sweep + 1);
          CDBCM_OMP(for schedule(dynamic, 1))
          for (int k = 0; k < static_cast<int>(parts); ++k)
            work.part_sums[k] = lined.template run_at<true>(order.part(static_cast<std::uint32_t>(k), sweep),
                                                            measure, record, far_rows);
          if constexpr (sweep::SplitsBoundary<Sweep>) {
            CDBCM_OMP(for schedule(dynamic, 1))
            for (int q = 0; q < static_cast<int>(boundary_parts); ++q)
              work.part_sums[parts + q] = lined.template run_at<true>(
                  order.boundary_part(static_cast<std::uint32_t>(q), sweep), measure, record, far_rows);
          }
          CDBCM_OMP(single) {
            detail::sweep_sums total;
            for (const detail::sweep_sums& s : work.part_sums) {
              total.change += s.change;
              total.impulse += s.impulse;
              total.max_change = std::max(total.max_change, s.max_change);
            }
            const auto add = [&](const detail::sweep_sums& s) {
              total.change += s.change;
              total.impulse += s.impulse;
              total.max_change = std::max(total.max_change, s.max_change);
            };
            add(lined.template run_at<true>(order.boundary(sweep), measure, record, far_rows));
            if (!work.released.empty())
              add(lined.template run_at<true>(std::span<const std::uint32_t>(work.released), measure, record,
                                              far_rows));
            report.iterations = sweep + 1;
            const bool released = parking && watch_parked(sweep, measure, record, lines_read, total,
                                                          work.released, limit, extended);
            if (measure &&
                detail::residuals_converged(report, total, by_velocity, n_active, params, impulse_floor,
                                            velocity_floor) &&
                !released) {
              report.converged = true;
              stop = true;
            }
          }
        }
        if constexpr (requires { order.thread_choice(); }) {
          const double seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
          order.thread_choice().record(threads, seconds,
                                       static_cast<std::uint64_t>(report.iterations - first) * swept);
        }
      }
      for (std::size_t b = 0; b < bodies.size(); ++b) bodies[b] = work.lines[b];
      report.parked_points = static_cast<std::uint32_t>(parking ? work.parking.parked() : 0);
      report.released_points = parking ? work.parking.released() : 0;
      return report;
    }
  }
  {
    // Open points parked out of the sweep (solver/open_parking.hpp), checked at every checked sweep.
    work.order.clear();
    work.parking.reset_released();
    if (params.park_open)
      work.parking.split(std::span<const contact_row>(rows), states, active,
                         std::span<const body::body_velocity>(bodies), law, theta_h, time_step, work.order);
    else
      work.order.assign(active.begin(), active.end());
    const bool parking = params.park_open && work.parking.parked() > 0;
    // Prefetch where the rows outgrow the private caches (the choice touches no arithmetic).
    const bool far_rows = detail::rows_outgrow_caches(rows, params);
    // A point released at the cap's checked sweep earns the solve check_every more sweeps, once, so
    // that it is visited like the others before an unconverged solve stops.
    int limit = params.max_iterations;
    bool extended = false;
    for (int sweep = 0; sweep < limit; ++sweep) {
      hooks.before_sweep(sweep);
      const std::span<std::uint32_t> sequence(work.order);
      if (hooks_type::arrange_every_sweep || sweep == 0) order.arrange(sequence, sweep);
      const bool measure = checked(sweep) && (!by_velocity || sweep > 0);
      const bool record = by_velocity && checked(sweep + 1);
      detail::sweep_sums sums = pass.template run_at<false>(sequence, measure, record, far_rows);
      report.iterations = sweep + 1;
      const bool released =
          parking && watch_parked(sweep, measure, record, std::span<const body::body_velocity>(bodies), sums,
                                  work.order, limit, extended);
      if (measure &&
          detail::residuals_converged(report, sums, by_velocity, n_active, params, impulse_floor,
                                      velocity_floor) &&
          !released) {
        report.converged = true;
        break;
      }
      hooks.after_sweep(sweep);
    }
    report.parked_points = static_cast<std::uint32_t>(parking ? work.parking.parked() : 0);
    report.released_points = parking ? work.parking.released() : 0;
  }
  return report;
}

}  // namespace cdbcm::solver

#pragma once
// Focused passes: Gauss-Seidel sweeps over all points, and after every checked sweep extra passes
// over the few points that carry the residual (docs/theory.md, "Focused passes";
// docs/performance.md, "The dense bed").
//
// On the mill's dense bed the error that Gauss-Seidel leaves is not spread over the bed: it sits in
// chains, a 15 mm ball driving light pentagons into each other and into the drum wall, whose
// impulses grow by a constant amount per sweep, a fraction of about m/M of the ball's momentum.
// Each sweep spends nearly all its visits on points that have already converged. After a checked
// sweep (at most one in sweeps_between = 5 sweeps), which measures every point's velocity change
// |dU|^2, the quantity of the convergence test, the points with
//     |dU_a|^2 >= focus_threshold * max_b |dU_b|^2
// and every point that shares a movable body with one of them (so that a chain's neighbours move
// with it; walls and drums do not join) are swept focus_sweeps more times before the next full
// sweep, in the order params.focus_pass_order says (by default blocks of 16 points in storage
// order, the blocks drawn anew before every pass; storage order dealt into streams, below, is
// the fastest). The
// passes are Gauss-Seidel visits like the others (the same local solves, the same law), so a
// converged solution is the same problem's solution; only where the work goes changes.
// Convergence is still decided by a full checked sweep. Which of a hyperstatic packing's solutions
// the solve ends with does depend on the order of the passes: a fixed order carries a load along a
// chain coherently and settles its indeterminate part where that order puts it, a drawn one
// spreads it as random Gauss-Seidel does (docs/validation.md, "The order of the focused passes").
//
// Two things make a pass cheaper than a sweep's visits to the same points. Over-relaxation
// (focus_relaxation, w = 1.3): a ball of mass M pressing a pentagon of mass m against the wall is a
// two-point problem whose Gauss-Seidel error shrinks by 1/(1 + m/M) per pass, so its impulses
// grow by a nearly constant amount per pass for about M/m passes; R <- w R* + (1 - w) R_old
// extrapolates that growth (successive over-relaxation, whose fixed point is Gauss-Seidel's: R =
// R* there), as long as the solve progresses (stall_sweeps: a frictional problem can cycle under
// over-relaxation). The iterate may leave the law's admissible set between passes, never at the
// end: the full sweeps keep `relaxation` (1), and a solve ends on a checked full sweep. And the order of the
// chosen points, storage order dealt into interleave_ways streams (the 1st, the (n/4+1)th, ...):
// points that follow each other in storage share their bodies (the two points of a side-side
// contact), so in plain storage order each visit waits for the velocity the previous one wrote;
// dealt out, consecutive visits are independent and the core overlaps them.
//
// Between two groups of passes, a chain whose impulses drift steadily is carried ahead by the
// geometric sum of its remaining increments (solver/chain_extrapolation.hpp, focus_extrapolation).
//
// Measured on 40 steps of the flowing bed written out as FC2D problems (one pass of residuals per
// selection counted as a sweep): 1 150-1 190 sweep-equivalents per step on average to the
// natural-map error 1e-6 against 3 542 for plain forward sweeps.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/solver/chain_extrapolation.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/nlgs.hpp"
#include "cdbcm/solver/parameters.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver {

/// Work arrays of the focused passes, kept between steps.
struct focus_workspace {
  std::vector<std::uint32_t> hot;         ///< the points of the current passes
  std::vector<std::uint32_t> body_start;  ///< CSR offsets of the swept points by movable body
  std::vector<std::uint32_t> body_point;  ///< the swept points of each body
  std::vector<std::uint8_t> chosen;       ///< per row: already in `hot`
  std::vector<std::uint32_t> sequence;    ///< `hot` in the order of the passes
  std::vector<std::uint32_t> reversed;    ///< `sequence` backwards (focus_order::alternating)
  std::vector<std::uint32_t> blocks;      ///< the blocks' order (focus_order::blocks)
  std::vector<std::uint32_t> cycle;       ///< the orders of focus_order::cycled, one after another
  std::uint64_t visits = 0;               ///< visits of the passes in the current solve
  std::uint32_t extrapolations = 0;       ///< chains extrapolated in the current solve
  chain_extrapolation_workspace chains;   ///< solver/chain_extrapolation.hpp
};

namespace detail {

/// nlgs_solve's hooks for the focused passes (the file comment); `order` is the solve's sweep order,
/// which arranges the passes of the drawn focus_orders (per_selection, sweep, cycled, blocks).
template <class Law, class Sweep>
class focused_passes {
 public:
  /// The sweep order is drawn as the reference's.
  static constexpr bool arrange_every_sweep = true;
  /// nlgs_solve fills work.point_change on every measured sweep.
  static constexpr bool wants_point_changes = true;

  /// The hooks of one solve over `rows` and `bodies` (nlgs_solve's spans), with its law, time step
  /// and parameters; `work` is the solve's workspace (its order and point changes), `focus` the
  /// passes' own.
  focused_passes(std::span<contact_row> rows, std::span<const typename Law::point_state> states,
                 std::span<laws::contact_status> status, std::span<body::body_velocity> bodies,
                 const Law& law, Sweep& order, double theta_h, double time_step,
                 const solver_parameters& params, nlgs_workspace& work, focus_workspace& focus)
      : rows_(rows),
        bodies_(bodies),
        params_(params),
        work_(work),
        focus_(focus),
        order_(order),
        pass_{rows, states, status, bodies, law, work.settled.data(), theta_h, time_step,
              params.focus_relaxation, params.norm == convergence_norm::velocity_change, nullptr,
              // Sized by focused_solve before the hooks are made, filled by nlgs_solve before the
              // first sweep (detail::take_local_factors).
              laws::HasLocalFactors<Law> ? work.factors.data() : nullptr} {
    focus_.visits = 0;
    focus_.extrapolations = 0;
  }

  /// Nothing before a sweep.
  void before_sweep(int /*sweep*/) {}

  /// Full sweeps at least between two selections: with a check after every sweep (check_every = 1)
  /// the passes would otherwise follow every sweep and cost ten sweeps each.
  static constexpr int sweeps_between = 5;
  /// Passes between two measures of the chosen points.
  static constexpr int group_passes = 5;
  /// Streams the chosen points are dealt into (the file comment). Measured on the flowing bed,
  /// 2 000 steps each: 21.0 ns per pass visit in storage order, 17.6 with 2 streams, 17.3 with 4.
  static constexpr std::size_t interleave_ways = 4;
  /// Orders drawn per selection by focus_order::cycled.
  static constexpr std::size_t cycle_orders = 4;
  /// Consecutive chosen points per block of focus_order::blocks.
  static constexpr std::size_t block_points = 16;
  /// Over-relaxation can make Gauss-Seidel cycle on a frictional problem (docs/theory.md,
  /// "Focused passes"). So the passes are over-relaxed (focus_relaxation) only while the solve
  /// progresses: once the largest |dU|^2 at a selection has not fallen below its smallest value so
  /// far for stall_sweeps sweeps, the rest of the solve takes `relaxation` (plain passes). The chain
  /// extrapolation stops with it: a cycling iterate has changes that stay aligned from group to
  /// group without converging, which the extrapolation takes for steady drift and amplifies
  /// (docs/performance.md, "Where it cycles": 13 of 1 000 steps at the cap with 5 mm balls,
  /// against 3 without it).
  static constexpr int stall_sweeps = 100;

  /// After a checked sweep that did not converge, sweeps_between sweeps or more after the previous
  /// selection: choose the points and sweep them.
  void after_sweep(int sweep) {
    const bool measured =
        sweep > 0 && (sweep + 1) >= params_.min_iterations && ((sweep + 1) % params_.check_every == 0);
    if (!measured || sweep - last_ < sweeps_between || params_.norm != convergence_norm::velocity_change ||
        work_.point_change.size() != rows_.size())
      return;
    last_ = sweep;
    const std::span<const std::uint32_t> swept(work_.order);
    double largest = 0;
    for (const std::uint32_t a : swept) largest = std::max(largest, work_.point_change[a]);
    if (!(largest > 0)) return;
    const double bound = params_.focus_threshold * largest;
    if (largest < smallest_) {
      smallest_ = largest;
      smallest_at_ = sweep;
    } else if (sweep - smallest_at_ >= stall_sweeps) {
      stalled_ = true;  // plain passes, no extrapolation, for the rest of the solve
      pass_.relax = params_.relaxation;
    }
    index_bodies(swept);
    focus_.chosen.assign(rows_.size(), 0);
    focus_.hot.clear();
    for (const std::uint32_t a : swept)
      if (work_.point_change[a] >= bound) add(a);
    const std::size_t seeds = focus_.hot.size();
    for (std::size_t k = 0; k < seeds; ++k) {
      const contact_row& c = rows_[focus_.hot[k]];
      for (const body::body_index b : {c.i, c.j})
        if (movable(b))
          for (std::uint32_t p = focus_.body_start[b]; p < focus_.body_start[b + 1]; ++p)
            add(focus_.body_point[p]);
    }
    std::sort(focus_.hot.begin(), focus_.hot.end());
    lay_out(params_.focus_pass_order, sweep);
    // In groups of group_passes: the group's last pass measures the chosen points' |dU|^2 (the pass
    // before it records their velocities), and the passes stop once the largest has fallen below
    // the bound that chose them: the chosen points are then no further from convergence than the
    // points left out were. The last pass records the velocities the next checked sweep compares
    // with when that is the next sweep (check_every = 1), as a full sweep before a checked one does.
    const bool record_last = params_.check_every == 1;
    // Between the groups, the chains whose impulses drift steadily are carried ahead
    // (solver/chain_extrapolation.hpp; off at focus_extrapolation = 0).
    const bool extrapolate = params_.focus_extrapolation > 0 && !stalled_;
    std::optional<chain_extrapolation<Law>> chains;
    if (extrapolate)
      chains.emplace(rows_, pass_.states, bodies_, std::span<const std::uint32_t>(focus_.hot),
                     params_.focus_extrapolation, focus_.chains);
    int done = 0;
    while (done < params_.focus_sweeps) {
      const int group = std::min(group_passes, params_.focus_sweeps - done);
      if (extrapolate) chains->before_group();
      sweep_sums sums;
      for (int k = 0; k < group; ++k) {
        const bool last = k + 1 == group;
        const bool measure = last && group >= 2;
        const bool record = (k + 2 == group) || (last && record_last);
        sums = pass_.template run<false>(pass_order(params_.focus_pass_order, done + k), measure, record);
      }
      done += group;
      if (group >= 2 && sums.max_change < bound) break;
      if (extrapolate) focus_.extrapolations += chains->after_group();
    }
    focus_.visits += static_cast<std::uint64_t>(done) * focus_.hot.size();
  }

 private:
  bool movable(body::body_index b) const { return body::is_movable(bodies_[b]); }

  // `sorted` dealt into interleave_ways streams: sorted[0], sorted[s], sorted[2s], sorted[3s],
  // sorted[1], ... with s = ceil(n / interleave_ways).
  static void deal_out(const std::vector<std::uint32_t>& sorted, std::vector<std::uint32_t>& out) {
    const std::size_t n = sorted.size(), stride = (n + interleave_ways - 1) / interleave_ways;
    out.clear();
    for (std::size_t k = 0; k < stride; ++k)
      for (std::size_t w = 0; w < interleave_ways; ++w)
        if (k + w * stride < n) out.push_back(sorted[k + w * stride]);
  }

  // The selection's orders, from the chosen points `hot` in storage order (focus_order): what every
  // pass of the selection shares, drawn once here.
  void lay_out(focus_order kind, int sweep) {
    const std::size_t n = focus_.hot.size();
    switch (kind) {
      case focus_order::interleaved:
        deal_out(focus_.hot, focus_.sequence);
        break;
      case focus_order::alternating:
        deal_out(focus_.hot, focus_.sequence);
        focus_.reversed.assign(focus_.sequence.rbegin(), focus_.sequence.rend());
        break;
      case focus_order::flipped: {
        deal_out(focus_.hot, focus_.sequence);
        // The coin comes from the selection itself (FNV-style hash of the chosen indices and the
        // sweep, mixed by splitmix64), so a resumed run draws the same coins without saved state.
        std::uint64_t h = static_cast<std::uint64_t>(sweep) * 0x9E3779B97F4A7C15ull;
        for (const std::uint32_t a : focus_.hot) h = (h ^ a) * 0x100000001B3ull;
        if (cdbcm::splitmix64(h) & 1) std::reverse(focus_.sequence.begin(), focus_.sequence.end());
        break;
      }
      case focus_order::per_selection:
        focus_.sequence.assign(focus_.hot.begin(), focus_.hot.end());
        order_.arrange(std::span<std::uint32_t>(focus_.sequence), passes_++);
        break;
      case focus_order::sweep:
        focus_.sequence.assign(focus_.hot.begin(), focus_.hot.end());  // arranged before each pass
        break;
      case focus_order::cycled:
        focus_.cycle.resize(cycle_orders * n);
        for (std::size_t c = 0; c < cycle_orders; ++c) {
          const std::span<std::uint32_t> one(focus_.cycle.data() + c * n, n);
          std::copy(focus_.hot.begin(), focus_.hot.end(), one.begin());
          order_.arrange(one, passes_++);
        }
        break;
      case focus_order::blocks:
        focus_.sequence.resize(n);  // written out before each pass
        focus_.blocks.resize((n + block_points - 1) / block_points);
        for (std::size_t b = 0; b < focus_.blocks.size(); ++b)
          focus_.blocks[b] = static_cast<std::uint32_t>(b);
        break;
    }
  }

  // The points of pass number `pass` of the selection, in their order (arranged now where the
  // order is drawn per pass).
  std::span<const std::uint32_t> pass_order(focus_order kind, int pass) {
    const std::size_t n = focus_.hot.size();
    switch (kind) {
      case focus_order::alternating:
        return pass % 2 == 1 ? focus_.reversed : focus_.sequence;
      case focus_order::sweep:
        order_.arrange(std::span<std::uint32_t>(focus_.sequence), passes_++);
        return focus_.sequence;
      case focus_order::cycled:
        return {focus_.cycle.data() + static_cast<std::size_t>(pass) % cycle_orders * n, n};
      case focus_order::blocks: {
        // The blocks of block_points consecutive chosen points (storage order within) in the order
        // the solve's sweep order gives them.
        order_.arrange(std::span<std::uint32_t>(focus_.blocks), passes_++);
        std::size_t k = 0;
        for (const std::uint32_t b : focus_.blocks)
          for (std::size_t p = b * block_points; p < std::min(n, (b + 1) * block_points); ++p)
            focus_.sequence[k++] = focus_.hot[p];
        return focus_.sequence;
      }
      default:
        return focus_.sequence;
    }
  }

  void add(std::uint32_t a) {
    if (focus_.chosen[a]) return;
    focus_.chosen[a] = 1;
    focus_.hot.push_back(a);
  }

  // The swept points of each movable body (counting sort).
  void index_bodies(std::span<const std::uint32_t> swept) {
    focus_.body_start.assign(bodies_.size() + 1, 0);
    for (const std::uint32_t a : swept) {
      const contact_row& c = rows_[a];
      if (movable(c.i)) ++focus_.body_start[c.i + 1];
      if (c.j != c.i && movable(c.j)) ++focus_.body_start[c.j + 1];
    }
    for (std::size_t b = 0; b < bodies_.size(); ++b) focus_.body_start[b + 1] += focus_.body_start[b];
    focus_.body_point.resize(focus_.body_start.back());
    std::vector<std::uint32_t>& fill = focus_.hot;  // reused as the cursors, cleared by the caller
    fill.assign(focus_.body_start.begin(), focus_.body_start.end() - 1);
    for (const std::uint32_t a : swept) {
      const contact_row& c = rows_[a];
      if (movable(c.i)) focus_.body_point[fill[c.i]++] = a;
      if (c.j != c.i && movable(c.j)) focus_.body_point[fill[c.j]++] = a;
    }
  }

  std::span<contact_row> rows_;
  std::span<body::body_velocity> bodies_;
  const solver_parameters& params_;
  nlgs_workspace& work_;
  focus_workspace& focus_;
  Sweep& order_;
  nlgs_pass<Law> pass_;
  int passes_ = 0;              // passes arranged by order_ in this solve (its `sweep` argument)
  int last_ = -sweeps_between;  // the sweep after which the last selection was made
  double smallest_ = std::numeric_limits<double>::infinity();  // the smallest largest |dU|^2 so far
  int smallest_at_ = 0;                                        // the sweep it was measured at
  bool stalled_ = false;  // the solve stalled (stall_sweeps): plain passes from here on
};

}  // namespace detail

/// nlgs_solve with focused passes after every checked sweep (the file comment). Serial sweep
/// orders only (require_method_available refuses a parallel one before any step), and the
/// velocity norm only (params.norm; the impulse norm measures no per-point velocity change, so
/// that solve is plain Gauss-Seidel). report.focus_visits counts the passes' visits.
template <laws::ContactLaw Law, sweep::SweepOrder Sweep>
solve_report focused_solve(std::span<contact_row> rows, std::span<const typename Law::point_state> states,
                           std::span<laws::contact_status> status, std::span<const std::uint32_t> active,
                           std::span<body::body_velocity> bodies, const Law& law, Sweep& order,
                           double theta_h, double time_step, const solver_parameters& params,
                           double impulse_floor, double velocity_floor, nlgs_workspace& work,
                           focus_workspace& focus) {
  if (params.norm == convergence_norm::velocity_change) work.settled.resize(rows.size());
  if constexpr (laws::HasLocalFactors<Law>) work.factors.resize(rows.size());
  solve_report r =
      nlgs_solve<Law, Sweep>(rows, states, status, active, bodies, law, order, theta_h, time_step, params,
                             impulse_floor, velocity_floor, work,
                             detail::focused_passes<Law, Sweep>(rows, states, status, bodies, law, order,
                                                                theta_h, time_step, params, work, focus));
  r.focus_visits = focus.visits;
  r.focus_extrapolations = focus.extrapolations;
  return r;
}

}  // namespace cdbcm::solver

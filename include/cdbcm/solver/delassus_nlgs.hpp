#pragma once
// Nonlinear Gauss-Seidel on an assembled Delassus problem u = W r + q (physics.md 4.1-4.2,
// 4.7-4.8): in every sweep, for each contact c in the SweepOrder,
//     b_c = q_c + sum_{d != c} W_cd r_d           velocity without c's own impulse
//     r_c <- omega LocalSolve(W_cc, b_c, mu_c) + (1 - omega) r_c
// with the exact 2x2 Signorini-Coulomb solve of laws/coulomb_local_solver.hpp. Convergence is
// judged by the natural-map error itself (solver/natural_map_error.hpp), evaluated before the
// first sweep and then every check_every sweeps (default: every sweep, so that the solver stops
// at the first sweep that reaches the tolerance). With the incremental update the evaluation
// reads the kept u = W r + q and costs O(contacts), no product; u is recomputed from W, r and q
// (one product, the exact error) whenever that estimate reaches the tolerance, at the sweep cap
// and at least every refresh_every sweeps, so that the reported error, and the decision to
// stop, always come from the recomputed u, and the round-off drift of the kept u stays
// bounded. With row_recompute each evaluation is one product W r.
//
// A diagonal block that is not exactly symmetric (round-off in recorded problems) is split as
// W_cc = S_cc + A_cc with S symmetric: the local solver sees S, and A_cc r_c (with the impulse
// of the previous visit) goes into b_c. The fixed point of the sweep is then the exact solution
// for the full W, so the natural-map error can reach zero.
//
// Two ways to obtain b_c, same iterates up to round-off:
//   row_recompute: b_c from block row c of W at each visit (reads the row, writes r_c);
//   incremental:   keeps u = W r + q and, after each visit, u += W_{.c} dr_c (walks block
//                  column c of a column-major copy of W).
// incremental is the default: on fc2d_granularflowonwall_02020_00213 a sweep costs 5.5 vs
// 5.8 ns per contact visit in forward order and 18 vs 21 ns shuffled (CPU time,
// benchmarks/solver/fc2d_nlgs.bench.cpp), because an open contact whose impulse stays zero
// costs no update at all and u_c is read in place instead of gathering every r_d of the row.
// Nothing is allocated once the solver is built.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/laws/coulomb_local_solver.hpp"
#include "cdbcm/laws/local_problem.hpp"
#include "cdbcm/solver/delassus.hpp"
#include "cdbcm/solver/natural_map_error.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"

namespace cdbcm::solver {

enum class velocity_update : std::uint8_t {
  row_recompute,  ///< b_c from block row c at every visit
  incremental,    ///< u kept up to date by impulse increments
};

/// Settings of the Delassus-level NLGS (the FC2D suite's defaults: tolerance 1e-5, 10000 sweeps).
struct delassus_nlgs_options {
  double tolerance = 1e-5;     ///< natural-map error to reach (relative to |q|, dimensionless)
  int max_iterations = 10000;  ///< sweep cap
  int check_every = 1;      ///< sweeps between two error evaluations (O(contacts) each, incremental update)
  int refresh_every = 50;   ///< incremental update: most sweeps between two recomputations of u = W r + q
  double relaxation = 1.0;  ///< omega in (0, 2); 1 is plain Gauss-Seidel
  std::uint64_t seed = 0x2C0FFEE5EEDull;  ///< handed to SweepOrder::begin_step (the shuffled permutations)
  velocity_update update = velocity_update::incremental;  ///< how b_c is obtained at each visit
  /// Focused passes (docs/theory.md, "Focused passes"): after every fifth sweep, at most this many
  /// passes over the contacts whose local natural-map error |e_c|^2 is at least focus_threshold of
  /// the largest, and their neighbours in W; 0 (the default) sweeps only. Incremental update only.
  int focus_sweeps = 0;
  double focus_threshold = 0.01;  ///< in (0, 1]: which contacts the passes take
  /// The passes' over-relaxation in (0, 2), in place of `relaxation` (the sweeps keep that one), as
  /// solver::solver_parameters::focus_relaxation in the body-level solver.
  double focus_relaxation = 1.3;

  /// Throws input_error naming the option (delassus_nlgs_options.tolerance, ...) if out of range.
  void validate() const {
    require_non_negative("delassus_nlgs_options.tolerance", tolerance);
    if (max_iterations < 0)
      throw input_error("delassus_nlgs_options.max_iterations",
                        "must be >= 0, got " + std::to_string(max_iterations));
    if (check_every < 1)
      throw input_error("delassus_nlgs_options.check_every",
                        "must be >= 1, got " + std::to_string(check_every));
    if (refresh_every < 1)
      throw input_error("delassus_nlgs_options.refresh_every",
                        "must be >= 1, got " + std::to_string(refresh_every));
    if (focus_sweeps < 0)
      throw input_error("delassus_nlgs_options.focus_sweeps",
                        "must be >= 0, got " + std::to_string(focus_sweeps));
    if (!(focus_threshold > 0 && focus_threshold <= 1))
      throw input_error("delassus_nlgs_options.focus_threshold",
                        "must lie in (0, 1], got " + cdbcm::detail::format_value(focus_threshold));
    if (focus_sweeps > 0 && update != velocity_update::incremental)
      throw input_error("delassus_nlgs_options.focus_sweeps",
                        "focused passes keep u = W r + q up to date: they need the incremental update");
    require_finite("delassus_nlgs_options.relaxation", relaxation);
    if (!(relaxation > 0 && relaxation < 2))
      throw input_error("delassus_nlgs_options.relaxation",
                        "must lie in (0, 2), got " + cdbcm::detail::format_value(relaxation));
    require_finite("delassus_nlgs_options.focus_relaxation", focus_relaxation);
    if (!(focus_relaxation > 0 && focus_relaxation < 2))
      throw input_error("delassus_nlgs_options.focus_relaxation",
                        "must lie in (0, 2), got " + cdbcm::detail::format_value(focus_relaxation));
  }
};

/// What solve() found: the impulses and how well they solve the problem.
struct delassus_nlgs_result {
  std::vector<laws::impulse2> r;                           ///< impulses per contact, (t, n) (N s/m)
  int iterations = 0;                                      ///< sweeps performed
  double error = std::numeric_limits<double>::infinity();  ///< natural-map error of r
  bool converged = false;                                  ///< error <= tolerance
  std::uint64_t focus_visits = 0;                          ///< contact visits of the focused passes
  double solve_seconds = 0;                                ///< wall time of solve() (s)
};

/// NLGS solver bound to one problem (which must outlive it). Construction validates the
/// problem and allocates every buffer but the column-major copy of W that the incremental
/// update walks: that copy is made by reset() or by the first call of sweep(), and solve()
/// makes its first sweep from the rows of W, so that a problem that the starting impulses
/// (r = 0 for a packing at rest, or all contacts opening) or a single sweep solve costs no
/// copy. Once it exists, solve(), sweep() and residual() allocate nothing.
template <sweep::SweepOrder Order = sweep::shuffled>
class delassus_nlgs {
 public:
  /// Validates the problem and the options (input_error names the field) and sizes every buffer.
  explicit delassus_nlgs(const delassus_problem& problem, delassus_nlgs_options options = {},
                         Order order = {})
      : problem_(problem), options_(options), order_(std::move(order)) {
    options_.validate();
    problem_.validate();
    const std::size_t nc = problem_.contacts();
    local_.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      const block2 w = problem_.W.diagonal(c);
      const double tn = 0.5 * (w.tn + w.nt);
      // The local solver divides by these: a contact without a positive definite diagonal
      // block has no well-posed local problem.
      if (!problem_.W.has_diagonal(c) || !(w.tt > 0) || !(w.nn > 0) || !(w.tt * w.nn - tn * tn > 0))
        throw input_error("W block (" + std::to_string(c) + ", " + std::to_string(c) + ")",
                          "must have a symmetric part that is positive definite, got (tt, tn, nt, nn) = (" +
                              cdbcm::detail::format_value(w.tt) + ", " + cdbcm::detail::format_value(w.tn) +
                              ", " + cdbcm::detail::format_value(w.nt) + ", " +
                              cdbcm::detail::format_value(w.nn) + ")");
      local_[c] = {w.tt, tn, w.nn, laws::coulomb_local_factors_of(w.tt, tn, w.nn, problem_.mu[c])};
    }
    r_.assign(nc, {});
    u_.assign(nc, {});
    visit_.resize(nc);
    q_norm_ = velocity_norm(problem_.q);
  }

  /// Sets the starting impulses (zero if empty) and restarts the sweep order from the seed.
  void reset(std::span<const laws::impulse2> warm_start = {}) {
    restart(warm_start);
    make_column_copy();
  }

  /// One sweep over every contact.
  void sweep() {
    make_column_copy();  // no-op once made
    order_.arrange(visit_, sweeps_);
    if (options_.update == velocity_update::incremental)
      sweep_incremental();
    else
      sweep_rows();
    ++sweeps_;
  }

  /// Natural-map residual of the current impulses; refreshes u = W r + q exactly.
  natural_map_residual residual() {
    problem_.W.multiply_add(r_, problem_.q, u_);
    return natural_map(r_, u_, problem_.mu, q_norm_);
  }

  /// Sweeps from warm_start (or zero) until the natural-map error reaches the tolerance or
  /// max_iterations sweeps are done.
  delassus_nlgs_result solve(std::span<const laws::impulse2> warm_start = {}) {
    const auto start = std::chrono::steady_clock::now();
    restart(warm_start);
    delassus_nlgs_result out;
    const bool kept_u = options_.update == velocity_update::incremental;
    // After restart() the kept u is exact (q itself, or a fresh product for a warm start).
    out.error = kept_u ? natural_map(r_, u_, problem_.mu, q_norm_).error() : residual().error();
    // The estimate from the kept u is compared as a sum of squares, sum_c |e_c|^2 against
    // (tolerance |q|)^2: no square root and division per check (a quarter of the time of a
    // 2-contact solve). The margin 1e-6 keeps the round-off of the kept u from hiding a sweep
    // that the exact error accepts; an estimate inside it only costs one exact evaluation.
    const double scale = q_norm_ > natural_map_absolute_below ? q_norm_ : 1.0;
    const double accept_squared = (options_.tolerance * scale) * (options_.tolerance * scale) * (1 + 1e-6);
    int refreshed_at = 0;
    if (kept_u && !column_copy_made_ && !(out.error <= options_.tolerance) && std::isfinite(out.error) &&
        sweeps_ < options_.max_iterations) {
      // The first sweep reads b_c from the rows of W (same iterate as the incremental update),
      // and the exact check after it refreshes u: a problem that one sweep solves then needs
      // no column-major copy, which costs more than the sweep itself on a small dense W
      // (mostly the first touch of the copy's memory).
      order_.arrange(visit_, sweeps_);
      sweep_rows();
      ++sweeps_;
      out.error = residual().error();
      refreshed_at = sweeps_;
    }
    while (!(out.error <= options_.tolerance) && std::isfinite(out.error) &&
           sweeps_ < options_.max_iterations) {
      const int block = std::min(options_.check_every, options_.max_iterations - sweeps_);
      for (int k = 0; k < block; ++k) {
        sweep();
        if (options_.focus_sweeps > 0 && sweeps_ % focus_every == 0) focus();
      }
      // out.error keeps the last exact value (> tolerance) while the estimate says "not yet";
      // a NaN estimate fails the comparison and goes to the exact evaluation too.
      if (kept_u && sweeps_ < options_.max_iterations && sweeps_ - refreshed_at < options_.refresh_every &&
          kept_squared_error() > accept_squared)
        continue;
      out.error = residual().error();
      refreshed_at = sweeps_;
    }
    out.converged = out.error <= options_.tolerance;
    out.iterations = sweeps_;
    out.focus_visits = focus_visits_;
    out.r = r_;
    out.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

  /// The current impulses, (t, n) per contact (N s/m).
  std::span<const laws::impulse2> impulses() const { return r_; }
  /// Sweeps done since the last reset().
  int sweeps() const { return sweeps_; }
  /// The options in use.
  const delassus_nlgs_options& options() const { return options_; }

 private:
  struct symmetric_block {
    double tt, tn, nn;
    laws::coulomb_local_factors factors;  // the local solve's reciprocals, computed once
  };

  // reset() without the column copy: solve() needs no copy when the start is already a solution.
  void restart(std::span<const laws::impulse2> warm_start) {
    if (!warm_start.empty() && warm_start.size() != r_.size())
      throw input_error("delassus_nlgs.warm_start", "has " + std::to_string(warm_start.size()) +
                                                        " contacts, the problem has " +
                                                        std::to_string(r_.size()));
    if (warm_start.empty())
      std::fill(r_.begin(), r_.end(), laws::impulse2{});
    else
      std::copy(warm_start.begin(), warm_start.end(), r_.begin());
    std::iota(visit_.begin(), visit_.end(), std::uint32_t{0});
    order_.begin_step(options_.seed);
    sweeps_ = 0;
    focus_visits_ = 0;
    if (options_.update == velocity_update::incremental) {
      if (warm_start.empty())
        std::copy(problem_.q.begin(), problem_.q.end(), u_.begin());  // W 0 + q, exactly
      else
        problem_.W.multiply_add(r_, problem_.q, u_);
    }
  }

  // sum_c |e_c|^2 from the kept u (incremental update), without recomputing W r + q.
  double kept_squared_error() const {
    double sum = 0;
    for (std::size_t c = 0; c < r_.size(); ++c) sum += natural_map_squared(r_[c], u_[c], problem_.mu[c]);
    return sum;
  }

  void make_column_copy() {
    if (options_.update == velocity_update::incremental && !column_copy_made_) {
      by_column_ = problem_.W.column_major();
      column_copy_made_ = true;
    }
  }

  static laws::impulse2 relax(const laws::impulse2& solved, const laws::impulse2& old, double w) {
    if (w == 1.0) return solved;
    return {w * solved.t + (1 - w) * old.t, w * solved.n + (1 - w) * old.n};
  }

  // The local solve of contact c with the others' impulses in u_c, relaxed by w.
  laws::impulse2 visit(std::uint32_t c, const laws::velocity2& u_c, double w) const {
    const symmetric_block& s = local_[c];
    const laws::impulse2& rc = r_[c];
    const double b_t = u_c.t - (s.tt * rc.t + s.tn * rc.n);
    const double b_n = u_c.n - (s.tn * rc.t + s.nn * rc.n);
    const auto sol = laws::solve_coulomb_local(s.tt, s.tn, s.nn, b_t, b_n, problem_.mu[c], s.factors);
    return relax(sol.r, rc, w);
  }

  void sweep_rows() {
    for (const std::uint32_t c : visit_)
      r_[c] = visit(c, problem_.W.row_times(c, r_, problem_.q[c]), options_.relaxation);
  }

  void visit_incremental(std::uint32_t c, double w) {
    const laws::impulse2 next = visit(c, u_[c], w);
    const laws::impulse2 dr{next.t - r_[c].t, next.n - r_[c].n};
    r_[c] = next;
    if (dr.t == 0 && dr.n == 0) return;
    const auto columns = by_column_.columns();
    const auto blocks = by_column_.blocks();
    for (std::uint32_t k = by_column_.row_begin(c); k < by_column_.row_end(c); ++k) {
      const block2& w = blocks[k];
      laws::velocity2& ue = u_[columns[k]];
      ue.t += w.tt * dr.t + w.tn * dr.n;
      ue.n += w.nt * dr.t + w.nn * dr.n;
    }
  }

  void sweep_incremental() {
    for (const std::uint32_t c : visit_) visit_incremental(c, options_.relaxation);
  }

  // Sweeps between two choices of the focused passes' contacts, and passes between two measures.
  static constexpr int focus_every = 5;
  static constexpr int focus_group = 5;

  // The focused passes (delassus_nlgs_options::focus_sweeps), on the kept u.
  void focus() {
    const std::size_t n = r_.size();
    error_.resize(n);
    double largest = 0;
    for (std::size_t c = 0; c < n; ++c) {
      error_[c] = natural_map_squared(r_[c], u_[c], problem_.mu[c]);
      largest = std::max(largest, error_[c]);
    }
    if (!(largest > 0)) return;
    const double bound = options_.focus_threshold * largest;
    chosen_.assign(n, 0);
    hot_.clear();
    const auto add = [&](std::uint32_t c) {
      if (!chosen_[c]) chosen_[c] = 1, hot_.push_back(c);
    };
    for (std::uint32_t c = 0; c < n; ++c)
      if (error_[c] >= bound) add(c);
    const std::size_t seeds = hot_.size();
    for (std::size_t k = 0; k < seeds; ++k) {
      const std::uint32_t c = hot_[k];
      for (std::uint32_t b = problem_.W.row_begin(c); b < problem_.W.row_end(c); ++b)
        add(problem_.W.columns()[b]);
    }
    std::sort(hot_.begin(), hot_.end());
    int done = 0;
    while (done < options_.focus_sweeps) {
      const int group = std::min(focus_group, options_.focus_sweeps - done);
      for (int g = 0; g < group; ++g)
        for (const std::uint32_t c : hot_) visit_incremental(c, options_.focus_relaxation);
      done += group;
      double worst = 0;
      for (const std::uint32_t c : hot_)
        worst = std::max(worst, natural_map_squared(r_[c], u_[c], problem_.mu[c]));
      if (worst < bound) break;
    }
    focus_visits_ += static_cast<std::uint64_t>(done) * hot_.size();
  }

  const delassus_problem& problem_;
  delassus_nlgs_options options_;
  Order order_;
  std::vector<symmetric_block> local_;
  delassus_matrix by_column_;
  bool column_copy_made_ = false;
  std::vector<laws::impulse2> r_;
  std::vector<laws::velocity2> u_;
  std::vector<std::uint32_t> visit_;
  double q_norm_ = 0;
  int sweeps_ = 0;
  std::vector<std::uint8_t> chosen_;  // per contact: in hot_ (focused passes)
  std::vector<std::uint32_t> hot_;    // the contacts of the current focused passes
  std::vector<double> error_;         // per contact: |e_c|^2 when the passes' contacts were chosen
  std::uint64_t focus_visits_ = 0;
};

/// Solves problem p by NLGS from warm_start (or zero impulses).
template <sweep::SweepOrder Order = sweep::shuffled>
delassus_nlgs_result solve_delassus_nlgs(const delassus_problem& p, const delassus_nlgs_options& options = {},
                                         Order order = {}, std::span<const laws::impulse2> warm_start = {}) {
  delassus_nlgs<Order> solver(p, options, std::move(order));
  return solver.solve(warm_start);
}

}  // namespace cdbcm::solver

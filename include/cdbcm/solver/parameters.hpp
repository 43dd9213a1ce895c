#pragma once
// Runtime parameters of the nonlinear Gauss-Seidel solver and what one solve reports.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "cdbcm/error.hpp"

namespace cdbcm::solver {

/// How a checked sweep decides convergence (docs/theory.md, "Convergence").
enum class convergence_norm : std::uint8_t {
  /// On local velocities (LMGC90's QM/16 family, the default): with dU the change of a point's
  /// relative velocity caused by the other points since its previous visit and W R the change
  /// its own impulse makes, over the N_a active points
  ///   e_mean = sqrt(sum |dU|^2) / max(sqrt(sum |W R|^2), sqrt(N_a) u_floor) < tolerance,
  ///   e_max  = max |dU| / max(sqrt(sum |W R|^2 / N_a), u_floor) < max_factor * tolerance.
  /// It ignores self-stresses that leave every velocity unchanged: the impulses of a
  /// hyperstatic packing (two points per side, dense piles) are not unique, and Gauss-Seidel
  /// wanders among them while the motion has converged.
  velocity_change,
  /// On impulses: with dR the change of a point's impulse in the sweep,
  ///   e_mean = sum |dR| / (N_a R_bar) < tolerance, e_max = max |dR| / R_bar < max_factor * tolerance,
  /// R_bar = max(sum |R| / N_a, impulse_floor). Strict, but never met by the indeterminate
  /// impulses of hyperstatic packings.
  impulse_change,
};

/// How a step's contact problem is solved (docs/theory.md, "Subspace minimisation").
enum class solver_method : std::uint8_t {
  /// Nonlinear Gauss-Seidel alone (solver/nlgs.hpp): the reference.
  nlgs,
  /// Gauss-Seidel sweeps that find each point's branch, alternated with one sparse linear solve
  /// of the whole step on those branches (solver/subspace_solve.hpp): immune to mass ratios and
  /// to the one-contact-per-sweep propagation of Gauss-Seidel once the branches are right.
  subspace,
  /// Gauss-Seidel sweeps mixed by Anderson acceleration over the last anderson_depth sweeps
  /// (solver/anderson_acceleration.hpp): aimed at the smooth, bed-wide part of the error.
  anderson,
  /// Gauss-Seidel sweeps, and after every checked sweep focus_sweeps more passes over the points
  /// that carry the residual and their neighbours (solver/focused_passes.hpp).
  focused,
};

/// The order of the focused passes over their points (solver/focused_passes.hpp).
enum class focus_order : std::uint8_t {
  /// Storage order dealt into four streams, so that consecutive visits touch different bodies (the
  /// fastest visits); the same order in every pass. 1.5 times faster than `blocks` on the flowing
  /// bed, but over 12 seeds of the demo it grinds more than converged Gauss-Seidel (<d>/<d0> 2.0
  /// and the tension share of the failures 4.0 units of the seed scatter off: docs/validation.md,
  /// "Twelve seeds").
  interleaved,
  /// The same, reversed on every other pass (symmetric Gauss-Seidel): the two points of a side
  /// take turns at being visited first.
  alternating,
  /// Interleaved, forwards or backwards by a coin drawn per selection from the chosen points
  /// themselves (a hash of their indices and the sweep), the same in every pass of the selection.
  flipped,
  /// Arranged once per selection by the solve's sweep order (with the shuffled default, a random
  /// permutation), then the same in every pass of that selection.
  per_selection,
  /// Arranged before every pass by the solve's sweep order, as it arranges a sweep (with the
  /// shuffled default, a fresh random permutation per pass).
  sweep,
  /// Four orders arranged per selection by the solve's sweep order (with the shuffled default, four
  /// random permutations), taken in turn by the passes: a fresh order at every pass of a cycle of
  /// four, at a quarter of the arranging of `sweep` when a selection has many passes.
  cycled,
  /// Storage order cut into blocks of 16 consecutive points, the blocks arranged before every pass
  /// by the solve's sweep order: a drawn order at the scale of a chain, storage order within. The
  /// default: the one order whose demo statistics agree with converged Gauss-Seidel on all seven
  /// breakage statistics over 12 seeds (docs/validation.md, "Twelve seeds").
  blocks,
};

/// The names of focus_order's values, in the enum's order (numerics.focus_order in cdbcm-mill).
inline constexpr std::array<std::string_view, 7> focus_order_names{
    "interleaved", "alternating", "flipped", "per_selection", "sweep", "cycled", "blocks"};

/// The focus_order named `text`; throws input_error(field, ...) listing the names otherwise.
inline focus_order parse_focus_order(std::string_view text,
                                     std::string_view field = "solver.focus_pass_order") {
  return static_cast<focus_order>(require_one_of(field, focus_order_names, text));
}

/// Convergence of nonlinear Gauss-Seidel. The max test catches a newly created, under-resolved
/// contact that the mean would hide (the "newcomer" problem of quadratic norms).
struct solver_parameters {
  convergence_norm norm = convergence_norm::velocity_change;  ///< what e_mean and e_max measure
  double tolerance = 1e-4;     ///< relative impulse change (dimensionless), > 0
  double max_factor = 16.666;  ///< e_max bound as a multiple of tolerance (LMGC90's QM/16), >= 1
  int max_iterations = 1000;   ///< sweep cap per step, >= 1
  int min_iterations = 2;      ///< sweeps always done, >= 1
  int check_every = 5;         ///< sweeps between convergence checks, >= 1
  double relaxation = 1.0;     ///< R <- w R* + (1 - w) R_old, in (0, 1]
  solver_method method = solver_method::nlgs;  ///< Gauss-Seidel alone, or with subspace solves
  int subspace_interval = 10;                  ///< sweeps between two subspace solves (method subspace), >= 1
  int anderson_depth = 5;                      ///< sweeps mixed by method anderson, >= 1
  /// Method focused: a point joins the passes when its |dU|^2 in a checked sweep is at least this
  /// fraction of the largest (dimensionless, in (0, 1]). 0.02 (about a seventh of the largest in
  /// velocity), measured with the default blocks order: 9 % fewer sweep-equivalents than 0.01 on
  /// the flowing bed, 0.04 8 % more, and the demo's breakage statistics within 1.4 units of the
  /// seed scatter of converged Gauss-Seidel over 12 seeds (docs/validation.md, "Twelve seeds").
  double focus_threshold = 0.02;
  int focus_sweeps = 100;  ///< method focused: most passes over the chosen points after a checked sweep, >= 1
  /// Method focused: the passes' over-relaxation w, R <- w R* + (1 - w) R_old, in (0, 2). It
  /// shortens a chain under a heavy ball from about M/m passes to about sqrt(M/m) (successive
  /// over-relaxation); the full sweeps keep `relaxation`, so every solve still ends on a plain
  /// Gauss-Seidel sweep. 1.3, chosen by measurement (docs/performance.md, "Over-relaxed passes").
  double focus_relaxation = 1.3;
  /// Method focused: the order of the passes over the chosen points (focus_order).
  focus_order focus_pass_order = focus_order::blocks;
  /// Whether open points with no impulse that are not closing are held out of a serial sweep and
  /// checked at every checked sweep instead (solver/open_parking.hpp; exact: a parked point the law
  /// asks an impulse of rejoins the sweep). With a parallel sweep order the parts are cut from the
  /// points swept, and the checks and the released points run on one thread after each sweep.
  bool park_open = true;
  /// Bytes of contact rows above which the sweep loop prefetches the memory of the visits ahead
  /// (solver/nlgs.hpp, detail::prefetch_rows_ahead). Speed only: the loop does the same loads and
  /// arithmetic either way, so no result changes. 0 prefetches always; the default, 2 MiB, about
  /// what the private caches of one core hold, prefetches once the rows come from the shared cache
  /// or memory, where a visit in random order would wait for each load in turn.
  std::size_t prefetch_above_bytes = std::size_t{1} << 21;
  /// Method focused: the largest factor by which a chain's steady drift is carried ahead between
  /// two groups of passes (solver/chain_extrapolation.hpp), dimensionless, >= 0; 0 switches the
  /// extrapolation off. 20, measured on the flowing one-cell bed (500 steps): 410 sweep-equivalents
  /// per step against 601 without, 414-418 at 50, 460 at 100 (docs/performance.md, "Chain
  /// extrapolation"). Kept last in this record, so that the first bytes of an older build's
  /// settings are this one's (benchmarks/mill_steps.cpp reads saved states of that layout).
  double focus_extrapolation = 20;

  /// Throws input_error naming the field (solver.tolerance, ...) of a value out of range.
  void validate() const {
    require_positive("solver.tolerance", tolerance);
    require_in_range("solver.max_factor", max_factor, 1.0, 1e12);
    require_in_range("solver.max_iterations", max_iterations, 1, 1e9);
    require_in_range("solver.min_iterations", min_iterations, 1, 1e9);
    require_in_range("solver.check_every", check_every, 1, 1e9);
    require_in_range("solver.relaxation", relaxation, 1e-6, 1.0);
    require_in_range("solver.subspace_interval", subspace_interval, 1, 1e9);
    require_in_range("solver.anderson_depth", anderson_depth, 1, 64);
    require_in_range("solver.focus_threshold", focus_threshold, 1e-12, 1.0);
    require_in_range("solver.focus_sweeps", focus_sweeps, 1, 1e6);
    require_in_range("solver.focus_extrapolation", focus_extrapolation, 0.0, 1e6);
    require_finite("solver.focus_relaxation", focus_relaxation);
    if (!(focus_relaxation > 0 && focus_relaxation < 2))
      throw input_error("solver.focus_relaxation",
                        "must lie in (0, 2), got " + cdbcm::detail::format_value(focus_relaxation));
  }
};

/// What one contact solve did. A step never fails silently: converged says whether the
/// tolerance was met within max_iterations.
struct solve_report {
  int iterations = 0;                 ///< sweeps done
  bool converged = true;              ///< tolerance met (true when there was nothing to solve)
  double mean_change = 0;             ///< e_mean of the last checked sweep
  double max_change = 0;              ///< e_max of the last checked sweep
  std::uint32_t active_points = 0;    ///< points in the sweep
  int subspace_solves = 0;            ///< sparse linear solves done (method subspace)
  std::uint32_t parked_points = 0;    ///< open points held out of the sweep at its end (park_open)
  std::uint32_t released_points = 0;  ///< parked points the law asked an impulse of, swept since
  std::uint64_t focus_visits = 0;  ///< point visits of the focused passes (method focused), beyond the sweeps
  std::uint32_t focus_extrapolations = 0;  ///< chains extrapolated by the focused passes (method focused)
};

}  // namespace cdbcm::solver

#pragma once
// Anderson acceleration of nonlinear Gauss-Seidel (docs/theory.md, "Anderson acceleration").
//
// One Gauss-Seidel sweep is a fixed-point map R -> G(R) on the step's impulses. On a dense bed its
// error decays diffusively, by about 1 - c/L^2 per sweep on a bed L contacts deep, and the slow part
// is smooth across the bed. Anderson mixing (Anderson, J. ACM 12, 1965; Walker and Ni, SIAM J.
// Numer. Anal. 49, 2011) extrapolates from the last m sweeps: with f_k = G(R_k) - R_k,
//   gamma = argmin || D (f_k - dF gamma) ||_2,   dF = [f_k - f_{k-1}, ...]   (m columns)
//   R_{k+1} = G(R_k) - dG gamma,                 dG = [G(R_k) - G(R_{k-1}), ...]
// which, where the branches (stick, slide, open) have settled and G is affine, is GMRES on the
// linear problem preconditioned by Gauss-Seidel. D = diag(W_tt, W_nn) weighs every impulse by the
// velocity it makes (m/s), so that the balls' heavily loaded points do not decide gamma alone.
// After a mixing step the body velocities are rebuilt from the impulses, v = v_free + M^-1 H R,
// so that the exchange form stays consistent.
//
// Convergence is decided by nlgs_solve's own test, on a sweep: a point's velocity change between
// two of its visits counts the mixing's change as well as the other points', so the test is at
// least as strict as for plain Gauss-Seidel, and the state returned is a sweep's output (every
// impulse a local solve's, inside its law's envelope; no mixing follows the last sweep). The
// sweep order is arranged once per step: mixing extrapolates the iterates of one map, and an order
// reshuffled at every sweep changes the map (measured: mixing then cost sweeps instead of saving them).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/nlgs.hpp"
#include "cdbcm/solver/parameters.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver {

/// Work arrays of Anderson mixing, kept between steps so that a step allocates nothing once sized.
struct anderson_workspace {
  std::vector<double> x;                  ///< R_k, the impulses a sweep starts from (2 per point)
  std::vector<double> g;                  ///< G(R_k), the sweep's output
  std::vector<double> g_last;             ///< G(R_(k-1))
  std::vector<double> f_last;             ///< f_(k-1) = G(R_(k-1)) - R_(k-1)
  std::vector<double> dg;                 ///< the history columns of dG, column-major
  std::vector<double> df;                 ///< the history columns of dF, column-major
  std::vector<double> weight;             ///< D^2, per component ((m/s per N s/m)^2)
  std::vector<double> history_gram;       ///< dF^T D^2 dF over the history slots (depth x depth)
  std::vector<double> gram;               ///< the normal equations' matrix of one mixing (m x m)
  std::vector<double> rhs;                ///< their right-hand side dF^T D^2 f_k
  std::vector<double> gamma;              ///< their solution
  std::vector<body::body_velocity> free;  ///< v_free = v - M^-1 H R at the start of the solve
};

namespace detail {

/// Solves the small symmetric system A gamma = b (n x n, row-major, regularised by the caller)
/// by Gaussian elimination with partial pivoting; false if it is singular.
inline bool solve_small(std::vector<double>& a, std::vector<double>& b, std::vector<double>& x, int n) {
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int r = k + 1; r < n; ++r)
      if (std::abs(a[r * n + k]) > std::abs(a[p * n + k])) p = r;
    if (a[p * n + k] == 0) return false;
    if (p != k) {
      for (int c = 0; c < n; ++c) std::swap(a[k * n + c], a[p * n + c]);
      std::swap(b[k], b[p]);
    }
    for (int r = k + 1; r < n; ++r) {
      const double l = a[r * n + k] / a[k * n + k];
      for (int c = k; c < n; ++c) a[r * n + c] -= l * a[k * n + c];
      b[r] -= l * b[k];
    }
  }
  x.assign(n, 0.0);
  for (int k = n - 1; k >= 0; --k) {
    double s = b[k];
    for (int c = k + 1; c < n; ++c) s -= a[k * n + c] * x[c];
    x[k] = s / a[k * n + k];
  }
  return true;
}

}  // namespace detail

namespace detail {

/// nlgs_solve's hooks for Anderson mixing (solver/nlgs.hpp, plain_sweeps): before each sweep the
/// impulses it starts from are kept; after each sweep that did not converge, but the last, the new
/// history column is added and the mixed impulses and velocities replace the sweep's.
class anderson_mixing {
 public:
  /// One order for the whole step (the file comment).
  static constexpr bool arrange_every_sweep = false;

  /// The mixing of one solve over the points `active` of `rows`; `bodies` hold the warm-started
  /// velocities, from which v_free is taken.
  anderson_mixing(std::span<contact_row> rows, std::span<const std::uint32_t> active,
                  std::span<body::body_velocity> bodies, const solver_parameters& params,
                  anderson_workspace& aa)
      : rows_(rows), active_(active), bodies_(bodies), params_(params), aa_(aa) {
    // v_free from the warm-started velocities, and the weights.
    const std::size_t n = active.size(), dim = 2 * n;
    aa.free.assign(bodies.begin(), bodies.end());
    aa.weight.resize(dim);
    for (std::size_t k = 0; k < n; ++k) {
      const contact_row& c = rows[active[k]];
      apply_impulse(c, aa.free[c.i], aa.free[c.j], -c.r_t, -c.r_n);
      aa.weight[2 * k] = c.w_tt * c.w_tt;
      aa.weight[2 * k + 1] = c.w_nn * c.w_nn;
    }
    aa.x.resize(dim);
    aa.g.resize(dim);
    aa.g_last.resize(dim);
    aa.f_last.resize(dim);
    aa.dg.resize(dim * static_cast<std::size_t>(params.anderson_depth));
    aa.df.resize(dim * static_cast<std::size_t>(params.anderson_depth));
    aa.history_gram.assign(static_cast<std::size_t>(params.anderson_depth * params.anderson_depth), 0.0);
  }

  /// R_k, the impulses the sweep starts from.
  void before_sweep(int /*sweep*/) {
    for (std::size_t k = 0; k < active_.size(); ++k) {
      aa_.x[2 * k] = rows_[active_[k]].r_t;
      aa_.x[2 * k + 1] = rows_[active_[k]].r_n;
    }
  }

  /// f_k = G(R_k) - R_k, the new history column, and (but after the last sweep) the mixing.
  void after_sweep(int sweep) {
    anderson_workspace& aa = aa_;
    const std::size_t n = active_.size(), dim = 2 * n;
    const int depth = params_.anderson_depth;
    for (std::size_t k = 0; k < n; ++k) {
      aa.g[2 * k] = rows_[active_[k]].r_t;
      aa.g[2 * k + 1] = rows_[active_[k]].r_n;
    }
    if (have_last_) {
      double* dgc = aa.dg.data() + static_cast<std::size_t>(next_) * dim;
      double* dfc = aa.df.data() + static_cast<std::size_t>(next_) * dim;
      for (std::size_t q = 0; q < dim; ++q) {
        const double f = aa.g[q] - aa.x[q];
        dgc[q] = aa.g[q] - aa.g_last[q];
        dfc[q] = f - aa.f_last[q];
      }
      columns_ = std::min(columns_ + 1, depth);
      // The new column's row of dF^T D^2 dF (the others are unchanged).
      for (int b = 0; b < columns_; ++b) {
        const double* fb = aa.df.data() + static_cast<std::size_t>(b) * dim;
        double s = 0;
        for (std::size_t q = 0; q < dim; ++q) s += aa.weight[q] * dfc[q] * fb[q];
        aa.history_gram[static_cast<std::size_t>(next_ * depth + b)] = s;
        aa.history_gram[static_cast<std::size_t>(b * depth + next_)] = s;
      }
      next_ = (next_ + 1) % depth;
    }
    for (std::size_t q = 0; q < dim; ++q) aa.f_last[q] = aa.g[q] - aa.x[q];
    std::swap(aa.g, aa.g_last);  // g_last = G(R_k)
    have_last_ = true;
    if (sweep + 1 >= params_.max_iterations || columns_ == 0) return;

    // gamma from the weighted normal equations (dF^T D^2 dF + eps I) gamma = dF^T D^2 f.
    const int m = columns_;
    aa.gram.resize(static_cast<std::size_t>(m * m));
    aa.rhs.resize(static_cast<std::size_t>(m));
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b)
        aa.gram[static_cast<std::size_t>(a * m + b)] =
            aa.history_gram[static_cast<std::size_t>(a * depth + b)];
      const double* fa = aa.df.data() + static_cast<std::size_t>(a) * dim;
      double s = 0;
      for (std::size_t q = 0; q < dim; ++q) s += aa.weight[q] * fa[q] * aa.f_last[q];
      aa.rhs[static_cast<std::size_t>(a)] = s;
    }
    double trace = 0;
    for (int a = 0; a < m; ++a) trace += aa.gram[a * m + a];
    if (!(trace > 0)) return;
    for (int a = 0; a < m; ++a) aa.gram[a * m + a] += 1e-12 * trace;
    if (!solve_small(aa.gram, aa.rhs, aa.gamma, m)) return;
    // R_{k+1} = G(R_k) - dG gamma, into the rows; v = v_free + M^-1 H R_{k+1}.
    std::copy(aa.free.begin(), aa.free.end(), bodies_.begin());
    for (std::size_t k = 0; k < n; ++k) {
      double rt = aa.g_last[2 * k], rn = aa.g_last[2 * k + 1];
      for (int a = 0; a < m; ++a) {
        const double* dgc = aa.dg.data() + static_cast<std::size_t>(a) * dim;
        rt -= aa.gamma[a] * dgc[2 * k];
        rn -= aa.gamma[a] * dgc[2 * k + 1];
      }
      contact_row& c = rows_[active_[k]];
      c.r_t = rt;
      c.r_n = rn;
      apply_impulse(c, bodies_[c.i], bodies_[c.j], rt, rn);
    }
  }

 private:
  std::span<contact_row> rows_;
  std::span<const std::uint32_t> active_;
  std::span<body::body_velocity> bodies_;
  const solver_parameters& params_;
  anderson_workspace& aa_;
  int columns_ = 0, next_ = 0;  // history columns held, and the slot the next one goes to
  bool have_last_ = false;
};

}  // namespace detail

/// nlgs_solve with Anderson mixing of depth params.anderson_depth after every sweep but the last
/// (the file comment). Serial sweep orders only: require_method_available refuses a parallel one
/// before any step. Nothing is kept between steps, so a restarted run repeats the same bits.
template <laws::ContactLaw Law, sweep::SweepOrder Sweep>
solve_report anderson_solve(std::span<contact_row> rows, std::span<const typename Law::point_state> states,
                            std::span<laws::contact_status> status, std::span<const std::uint32_t> active,
                            std::span<body::body_velocity> bodies, const Law& law, Sweep& order,
                            double theta_h, double time_step, const solver_parameters& params,
                            double impulse_floor, double velocity_floor, nlgs_workspace& work,
                            anderson_workspace& aa) {
  if (active.empty())
    return nlgs_solve<Law, Sweep>(rows, states, status, active, bodies, law, order, theta_h, time_step,
                                  params, impulse_floor, velocity_floor, work);
  return nlgs_solve<Law, Sweep>(rows, states, status, active, bodies, law, order, theta_h, time_step, params,
                                impulse_floor, velocity_floor, work,
                                detail::anderson_mixing(rows, active, bodies, params, aa));
}

}  // namespace cdbcm::solver

#pragma once
// Body-level nonlinear Gauss-Seidel ("exchange local-global" form): the contact points are
// visited one at a time in the order the sweep policy gives; each solves its 2x2 local problem
// exactly with every other impulse frozen and pushes the impulse change straight into the two
// body velocities, so the global Delassus matrix is never built (Jean, Moreau; Box2D's
// sequential impulses are the same loop).
//
//   u   = H^T v (+ wall term)     current relative velocity of the point
//   b   = u - W R                 velocity without the point's own impulse
//   R*  = law.solve_local(W, b)   exact local solution
//   R  <- w R* + (1 - w) R        relaxation (w = 1 by default)
//   v_i += M_i^-1 H_i dR, v_j -= M_j^-1 H_j dR

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/parameters.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"

namespace cdbcm::solver {

/// Work arrays of the solver, kept between steps so that a step allocates nothing once sized.
struct nlgs_workspace {
  std::vector<std::uint32_t> order;
  std::vector<laws::velocity2> settled;  ///< each point's relative velocity right after its last solve
};

/// Sweeps the points listed in `active` (indices into rows) until convergence or the cap.
/// Impulses in rows are the starting point (warm start) and must already be applied to the
/// body velocities. `impulse_floor` (N s/m) is the smallest meaningful mean impulse (the weight
/// impulse of the lightest body over one step) and `velocity_floor` (m/s) the smallest
/// meaningful velocity change (gravity over one step).
template <laws::ContactLaw Law, sweep::SweepOrder Sweep>
solve_report nlgs_solve(std::span<contact_row> rows, std::span<const typename Law::point_state> states,
                        std::span<laws::contact_status> status, std::span<const std::uint32_t> active,
                        std::span<body::body_velocity> bodies, const Law& law, Sweep& order, double theta_h,
                        double time_step, const solver_parameters& params, double impulse_floor,
                        double velocity_floor, nlgs_workspace& work) {
  solve_report report;
  report.active_points = static_cast<std::uint32_t>(active.size());
  if (active.empty()) return report;

  work.order.assign(active.begin(), active.end());
  const bool by_velocity = params.norm == convergence_norm::velocity_change;
  if (by_velocity) work.settled.resize(rows.size());
  const std::span<std::uint32_t> sequence(work.order);
  const double relax = params.relaxation;
  const double n_active = static_cast<double>(active.size());

  report.converged = false;
  for (int sweep = 0; sweep < params.max_iterations; ++sweep) {
    order.arrange(sequence, sweep);
    const bool check = (sweep + 1) >= params.min_iterations &&
                       ((sweep + 1) % params.check_every == 0 || sweep + 1 == params.max_iterations);
    // The velocity norm compares a point's velocity at this visit with the one it settled at in
    // the previous sweep, so that sweep must record it.
    const bool record = by_velocity && (sweep + 2) >= params.min_iterations &&
                        ((sweep + 2) % params.check_every == 0 || sweep + 2 == params.max_iterations);
    const bool measure = check && (!by_velocity || sweep > 0);
    double sum_change = 0, sum_impulse = 0, max_change = 0;
    for (const std::uint32_t a : sequence) {
      contact_row& c = rows[a];
      body::body_velocity& bi = bodies[c.i];
      body::body_velocity& bj = bodies[c.j];
      const laws::velocity2 u = relative_velocity(c, bi, bj);
      laws::local_problem p;
      p.w_tt = c.w_tt;
      p.w_tn = c.w_tn;
      p.w_nn = c.w_nn;
      p.b_t = u.t - (c.w_tt * c.r_t + c.w_tn * c.r_n);
      p.b_n = u.n - (c.w_tn * c.r_t + c.w_nn * c.r_n);
      p.restitution_shift = c.shift;
      p.gap = c.gap;
      p.theta_h = theta_h;
      p.time_step = time_step;
      const laws::local_solution s = law.solve_local(p, states[a]);
      if (measure && by_velocity) {
        const laws::velocity2 last = work.settled[a];
        const double du2 = (u.t - last.t) * (u.t - last.t) + (u.n - last.n) * (u.n - last.n);
        sum_change += du2;
        max_change = std::max(max_change, du2);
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
      status[a] = s.status;
      apply_impulse(c, bi, bj, d_t, d_n);
      if (record) {
        // The velocity this point is left with: W R + b with the new impulse.
        work.settled[a] = {p.b_t + c.w_tt * new_t + c.w_tn * new_n, p.b_n + c.w_tn * new_t + c.w_nn * new_n};
      }
      if (measure && !by_velocity) {
        const double change = std::hypot(d_t, d_n);
        sum_change += change;
        max_change = std::max(max_change, change);
        sum_impulse += std::hypot(new_t, new_n);
      }
    }
    report.iterations = sweep + 1;
    if (measure) {
      // The floors keep the ratios finite and meaningful when nearly every point is unloaded.
      if (by_velocity) {
        const double scale =
            std::max({std::sqrt(sum_impulse / n_active), velocity_floor, std::numeric_limits<double>::min()});
        report.mean_change = std::sqrt(sum_change / n_active) / scale;
        report.max_change = std::sqrt(max_change) / scale;
      } else {
        const double mean_impulse =
            std::max({sum_impulse / n_active, impulse_floor, std::numeric_limits<double>::min()});
        report.mean_change = sum_change / (n_active * mean_impulse);
        report.max_change = max_change / mean_impulse;
      }
      if (report.mean_change < params.tolerance && report.max_change < params.max_factor * params.tolerance) {
        report.converged = true;
        break;
      }
    }
  }
  return report;
}

}  // namespace cdbcm::solver

#pragma once
// Subspace minimisation: one sparse linear solve that finishes a step once Gauss-Seidel has found
// every point's branch (Silcowitz, Niebe and Erleben, "Interactive rigid body dynamics using a
// projected Gauss-Seidel subspace minimization method", GRAPP 2010; docs/theory.md, "Subspace
// minimisation").
//
// Gauss-Seidel moves an impulse by one contact per sweep, and a block 1000 times heavier than the
// ones it rests on needs its weight carried down the chain: thousands of sweeps. Where the
// branches (open, stick, slide, and which way) are found in tens, as in such a stack, a linear
// solve finishes the step; where they are not, as in the mill's dense bed, it does not help
// (docs/performance.md, "The dense bed"). On fixed branches the law is linear
// (laws/local_branch.hpp), and so is the whole step: with y the impulse changes along each
// point's free directions B (stick: both components; slide: d = (s mu, 1)) and E the conditions
// (stick: w_t, w_n; slide: w_n),
//   E (u + c) + E W B y = 0,        W = H^T M^-1 H (the Delassus operator),
// a square, sparse system, nonsymmetric where points slide. K = E W B is assembled body by body:
// a body k adds G_a M_k^-1 G_b^T to every pair of points a, b it touches, G the point's rows of
// H^T on k (t: (-n_y, n_x, r x t), n: (n_x, n_y, r x n), negated on the antagonist). Immovable
// bodies (the walls' ground slot, kinematic drums) add nothing.
//
// Hyperstatic clusters make K singular (two points per side, dense piles: the impulses are not
// unique), and their velocity targets disagree slightly: the linear solver policy solves in the
// least-squares sense (solver/sparse_least_squares.hpp), and a second solve with the same factors
// on the remaining residual refines the first.
// A wrong branch guess can give a step far outside the law (a tensile impulse, a point outside
// its cone): the step is kept only if it lowers the Jacobi residual sum |W_aa (R*_a - R_a)|^2,
// R*_a the law's local solution at the new velocities; otherwise everything is put back.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/local_branch.hpp"
#include "cdbcm/solver/contact_row.hpp"
#include "cdbcm/solver/linear_solver.hpp"

namespace cdbcm::solver {

namespace detail {
/// One point seen from one of its movable bodies: the point's equation and unknown directions in
/// the body's velocity space (vx, vy, omega), already signed for the side.
struct subspace_incidence {
  std::uint32_t first = 0;  ///< index of the point's first unknown (and equation)
  std::uint8_t count = 0;   ///< unknowns (= equations) of the point: 2 stick, 1 slide
  double e[2][3] = {};      ///< equation directions
  double f[2][3] = {};      ///< unknown directions
};
}  // namespace detail

/// Work arrays of the subspace step, kept between steps.
struct subspace_workspace {
  std::vector<laws::local_branch> branch;             ///< per active position
  std::vector<std::uint32_t> first;                   ///< first unknown of each active position (or none)
  std::vector<std::uint32_t> body_start;              ///< CSR offsets of the incidences by body
  std::vector<std::uint32_t> cursor;                  ///< filling position per body
  std::vector<detail::subspace_incidence> incidence;  ///< the points seen from each movable body
  std::vector<sparse_entry> entries;                  ///< the reduced matrix K, by triplets
  std::vector<double> rhs;                            ///< its right-hand side, then the solution
  std::vector<laws::impulse2> saved_impulse;          ///< per active position, to put a rejected step back
  std::vector<body::body_velocity> saved_bodies;      ///< the velocities, likewise
};

/// What one subspace step did.
struct subspace_outcome {
  bool factored = false;       ///< the reduced system was factored
  bool accepted = false;       ///< the step lowered the residual and was kept
  std::uint32_t unknowns = 0;  ///< size of the reduced system
  double residual_before = 0;  ///< Jacobi residual sum |W_aa (R* - R)|^2 before ((m/s)^2)
  double residual_after = 0;   ///< and after the step (before it is put back, if it is)
};

namespace detail {

/// The local problem of row c at the current body velocities, as nlgs_pass builds it.
inline laws::local_problem local_problem_at(const contact_row& c, const body::body_velocity& bi,
                                            const body::body_velocity& bj, double theta_h, double time_step) {
  return local_problem_of(c, relative_velocity(c, bi, bj), theta_h, time_step);
}

/// Jacobi residual of the points: sum over a of |W_aa (R*_a - R_a)|^2 ((m/s)^2), R*_a the local
/// solution with every other impulse as it is.
template <class Law>
double jacobi_residual(std::span<const contact_row> rows, std::span<const typename Law::point_state> states,
                       std::span<const std::uint32_t> active, std::span<const body::body_velocity> bodies,
                       const Law& law, double theta_h, double time_step) {
  double sum = 0;
  for (const std::uint32_t a : active) {
    const contact_row& c = rows[a];
    const laws::local_problem p = local_problem_at(c, bodies[c.i], bodies[c.j], theta_h, time_step);
    const laws::local_solution s = law.solve_local(p, states[a]);
    const double d_t = s.r.t - c.r_t, d_n = s.r.n - c.r_n;
    const double v_t = c.w_tt * d_t + c.w_tn * d_n, v_n = c.w_tn * d_t + c.w_nn * d_n;
    sum += v_t * v_t + v_n * v_n;
  }
  return sum;
}

}  // namespace detail

/// One subspace step on the points listed in `active`, with the branches of their current
/// statuses (file comment). Impulses in rows and the body velocities are updated together, and
/// left as they were if the step is rejected.
template <laws::ContactLaw Law, SparseLinearSolver Linear>
requires laws::HasLinearBranch<Law> subspace_outcome
subspace_step(std::span<contact_row> rows, std::span<const typename Law::point_state> states,
              std::span<const laws::contact_status> status, std::span<const std::uint32_t> active,
              std::span<body::body_velocity> bodies, const Law& law, double theta_h, double time_step,
              Linear& linear, subspace_workspace& work) {
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  subspace_outcome out;
  const std::size_t n_active = active.size();
  const auto movable = [](const body::body_velocity& b) { return body::is_movable(b); };

  out.residual_before =
      detail::jacobi_residual(std::span<const contact_row>(rows), states, active,
                              std::span<const body::body_velocity>(bodies), law, theta_h, time_step);
  work.saved_impulse.resize(n_active);
  for (std::size_t k = 0; k < n_active; ++k)
    work.saved_impulse[k] = {rows[active[k]].r_t, rows[active[k]].r_n};
  work.saved_bodies.assign(bodies.begin(), bodies.end());
  const auto put_back = [&] {
    for (std::size_t k = 0; k < n_active; ++k) {
      rows[active[k]].r_t = work.saved_impulse[k].t;
      rows[active[k]].r_n = work.saved_impulse[k].n;
    }
    std::copy(work.saved_bodies.begin(), work.saved_bodies.end(), bodies.begin());
  };

  // 1. Branches, and the impulses moved onto them: zero on free points, R_t = d_t R_n on sliding
  //    ones, so that y = 0 is the current state on the branch.
  work.branch.resize(n_active);
  work.first.assign(n_active, none);
  std::uint32_t unknowns = 0;
  for (std::size_t k = 0; k < n_active; ++k) {
    contact_row& c = rows[active[k]];
    const laws::local_problem p = detail::local_problem_at(c, bodies[c.i], bodies[c.j], theta_h, time_step);
    laws::local_branch br = law.branch(p, states[active[k]], status[active[k]]);
    if (!movable(bodies[c.i]) && !movable(bodies[c.j])) br.kind = laws::branch_kind::hold;
    work.branch[k] = br;
    double new_t = c.r_t, new_n = c.r_n;
    if (br.kind == laws::branch_kind::free) {
      new_t = new_n = 0;
    } else if (br.kind == laws::branch_kind::slide) {
      new_n = std::max(c.r_n, 0.0);
      new_t = br.direction.t * new_n;
    }
    if (new_t != c.r_t || new_n != c.r_n) {
      apply_impulse(c, bodies[c.i], bodies[c.j], new_t - c.r_t, new_n - c.r_n);
      c.r_t = new_t;
      c.r_n = new_n;
    }
    if (br.kind == laws::branch_kind::stick || br.kind == laws::branch_kind::slide) {
      work.first[k] = unknowns;
      unknowns += br.kind == laws::branch_kind::stick ? 2 : 1;
    }
  }
  out.unknowns = unknowns;
  if (unknowns == 0) {
    out.residual_after =
        detail::jacobi_residual(std::span<const contact_row>(rows), states, active,
                                std::span<const body::body_velocity>(bodies), law, theta_h, time_step);
    out.accepted = out.residual_after <= out.residual_before;
    if (!out.accepted) put_back();
    return out;
  }

  // 2. Incidences by movable body (counting pass, then filling), each with its signed directions.
  const std::size_t n_bodies = bodies.size();
  work.body_start.assign(n_bodies + 1, 0);
  for (std::size_t k = 0; k < n_active; ++k) {
    if (work.first[k] == none) continue;
    const contact_row& c = rows[active[k]];
    if (movable(bodies[c.i])) ++work.body_start[c.i + 1];
    if (movable(bodies[c.j]) && c.j != c.i) ++work.body_start[c.j + 1];
  }
  for (std::size_t b = 0; b < n_bodies; ++b) work.body_start[b + 1] += work.body_start[b];
  work.incidence.resize(work.body_start[n_bodies]);
  work.cursor.assign(work.body_start.begin(), work.body_start.end() - 1);
  for (std::size_t k = 0; k < n_active; ++k) {
    if (work.first[k] == none) continue;
    const contact_row& c = rows[active[k]];
    const laws::local_branch& br = work.branch[k];
    const auto add = [&](body::body_index b, double sign, double rt, double rn) {
      detail::subspace_incidence& in = work.incidence[work.cursor[b]++];
      in.first = work.first[k];
      const double t[3] = {-sign * c.ny, sign * c.nx, sign * rt};
      const double n[3] = {sign * c.nx, sign * c.ny, sign * rn};
      if (br.kind == laws::branch_kind::stick) {
        in.count = 2;
        for (int x = 0; x < 3; ++x) {
          in.e[0][x] = in.f[0][x] = t[x];
          in.e[1][x] = in.f[1][x] = n[x];
        }
      } else {
        in.count = 1;
        for (int x = 0; x < 3; ++x) {
          in.e[0][x] = n[x];
          in.f[0][x] = br.direction.t * t[x] + n[x];
        }
      }
    };
    if (movable(bodies[c.i])) add(c.i, 1.0, c.rti, c.rni);
    if (movable(bodies[c.j]) && c.j != c.i) add(c.j, -1.0, c.rtj, c.rnj);
  }

  // 3. K = E W B body by body; the right-hand side -E (u + c).
  work.entries.clear();
  for (std::size_t b = 0; b < n_bodies; ++b) {
    const double im = bodies[b].inv_mass, ii = bodies[b].inv_inertia;
    for (std::uint32_t p = work.body_start[b]; p < work.body_start[b + 1]; ++p) {
      const detail::subspace_incidence& ep = work.incidence[p];
      for (std::uint32_t q = work.body_start[b]; q < work.body_start[b + 1]; ++q) {
        const detail::subspace_incidence& fq = work.incidence[q];
        for (int r = 0; r < ep.count; ++r)
          for (int s = 0; s < fq.count; ++s) {
            const double v =
                im * (ep.e[r][0] * fq.f[s][0] + ep.e[r][1] * fq.f[s][1]) + ii * ep.e[r][2] * fq.f[s][2];
            work.entries.push_back({ep.first + r, fq.first + s, v});
          }
      }
    }
  }
  work.rhs.assign(unknowns, 0.0);
  // The right-hand side -E (u + c) at the current velocities.
  const auto fill_rhs = [&] {
    for (std::size_t k = 0; k < n_active; ++k) {
      if (work.first[k] == none) continue;
      const contact_row& c = rows[active[k]];
      const laws::local_branch& br = work.branch[k];
      const laws::velocity2 u = relative_velocity(c, bodies[c.i], bodies[c.j]);
      const std::uint32_t f = work.first[k];
      if (br.kind == laws::branch_kind::stick) {
        work.rhs[f] = -(u.t + br.offset.t);
        work.rhs[f + 1] = -(u.n + br.offset.n);
      } else {
        work.rhs[f] = -(u.n + br.offset.n);
      }
    }
  };
  fill_rhs();
  if (!linear.factor(std::span<const sparse_entry>(work.entries), unknowns)) {
    put_back();
    return out;
  }
  out.factored = true;

  // 4. Solve, apply, and once more on the remaining residual (the same factors).
  const auto apply = [&] {
    for (std::size_t k = 0; k < n_active; ++k) {
      if (work.first[k] == none) continue;
      contact_row& c = rows[active[k]];
      const laws::local_branch& br = work.branch[k];
      const std::uint32_t f = work.first[k];
      double d_t = 0, d_n = 0;
      if (br.kind == laws::branch_kind::stick) {
        d_t = work.rhs[f];
        d_n = work.rhs[f + 1];
      } else {
        d_t = br.direction.t * work.rhs[f];
        d_n = work.rhs[f];
      }
      apply_impulse(c, bodies[c.i], bodies[c.j], d_t, d_n);
      c.r_t += d_t;
      c.r_n += d_n;
    }
  };
  linear.solve(std::span<double>(work.rhs));
  apply();
  fill_rhs();
  linear.solve(std::span<double>(work.rhs));
  apply();

  out.residual_after =
      detail::jacobi_residual(std::span<const contact_row>(rows), states, active,
                              std::span<const body::body_velocity>(bodies), law, theta_h, time_step);
  out.accepted = out.residual_after < out.residual_before;
  if (!out.accepted) put_back();
  return out;
}

}  // namespace cdbcm::solver

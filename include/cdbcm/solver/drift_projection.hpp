#pragma once
// The drift of intact bonds corrected on positions after the step (BondingLaw (B5)), not in the
// velocity solve.
//
// Why. The velocity-level constraint of a sticking bonded point (u+ = 0) solved to a finite
// tolerance lets the two cells creep apart or into each other; over a run the geometric
// displacement departs from the plastic one by many epsilon. Correcting that drift inside the
// velocity solve (a target u+ = -k drift / (theta h)) makes the correction a load: a cell pulled
// back by one point pushes on its other points, bonds yield and break with nothing outside asking
// for it (docs/validation.md, "The whole demo"). Here the velocity solve sees only the loads, and
// after it the cells are moved, velocities untouched (the split of Catto's "split impulses" and of
// post-stabilisation, Cline and Pai 2003).
//
// The projection. For the intact sticking points k with their Delassus blocks W_k (the step's, at
// the intermediate configuration), find position impulses P (kg m, per unit depth) whose
// displacements dq = M^-1 H P give each point the relative displacement d_k the law asks for:
//   H_k^T M^-1 H P = d_k   (m),
// solved by Gauss-Seidel over the points, P_k += W_k^-1 (d_k - H_k^T dq), for a fixed number of
// sweeps. The correction is a fraction of the drift per step and repeats every step, so an
// approximate projection converges over steps; an inconsistent set of targets (drifts no motion of
// the cells can undo at once) is met in the least-squares sense Gauss-Seidel tends to. Cells that
// may not move (kinematic bodies, the cells of locked rigid fragments) get zero inverse mass.
// Every cell's mass-weighted position is kept: P acts in equal and opposite pairs.

#include <cstdint>
#include <span>
#include <vector>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/laws/local_problem.hpp"
#include "cdbcm/solver/contact_row.hpp"

namespace cdbcm::solver {

/// One point of the projection: its row and the relative displacement it asks for.
struct drift_target {
  std::uint32_t row = 0;    ///< index into the step's rows
  laws::velocity2 d{0, 0};  ///< relative displacement (t, n) to give the point (m)
};

/// The projection's buffers, kept between steps so that a step allocates nothing once they have
/// grown.
struct drift_workspace {
  std::vector<laws::impulse2> position_impulse;  ///< per target: its position impulse P (kg m)
  std::vector<contact_row> blocks;               ///< per target: its row with the movable bodies' W
  std::vector<body::body_velocity> moves;        ///< per body: vx, vy (m) and omega (rad) of its move
};

/// Solves the projection of the file comment over `targets` and leaves each body's displacement in
/// `w.moves` (vx, vy: m; omega: rad), sized like `mobility` (each body's inverse mass and inertia
/// in its inv_mass, inv_inertia fields), and each target's position impulse in
/// `w.position_impulse`. The wall terms of the rows are ignored (bonds join two bodies). The
/// Delassus block of the movable bodies is built once per target, not once per sweep.
inline void project_drift(std::span<const contact_row> rows, std::span<const drift_target> targets,
                          std::span<const body::body_velocity> mobility, int sweeps, drift_workspace& w) {
  w.moves.resize(mobility.size());
  for (std::size_t b = 0; b < mobility.size(); ++b)
    w.moves[b] = {0, 0, 0, mobility[b].inv_mass, mobility[b].inv_inertia};
  w.position_impulse.assign(targets.size(), {0, 0});
  w.blocks.resize(targets.size());
  for (std::size_t k = 0; k < targets.size(); ++k) {
    contact_row& c = w.blocks[k];
    c = rows[targets[k].row];
    c.wall_t = c.wall_n = 0;
    // The Delassus block of the movable bodies only (a locked or kinematic cell does not move).
    set_delassus_block(c, w.moves[c.i], w.moves[c.j]);
  }
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const drift_target& g = targets[k];
      const contact_row& c = w.blocks[k];
      body::body_velocity& bi = w.moves[c.i];
      body::body_velocity& bj = w.moves[c.j];
      const laws::velocity2 u = relative_velocity(c, bi, bj);
      const double rt = g.d.t - u.t, rn = g.d.n - u.n;
      const double det = c.w_tt * c.w_nn - c.w_tn * c.w_tn;
      if (!(det > 0)) continue;
      const double pt = (c.w_nn * rt - c.w_tn * rn) / det, pn = (c.w_tt * rn - c.w_tn * rt) / det;
      w.position_impulse[k].t += pt;
      w.position_impulse[k].n += pn;
      apply_impulse(c, bi, bj, pt, pn);
    }
  }
}

}  // namespace cdbcm::solver

#pragma once
// The per-point record the body-level solver sweeps over: everything the local problem of
// contact point alpha needs, precomputed once per step at the intermediate configuration.
//
// With lever arms r_i = x_c - x_i, r_j = x_c - x_j, frame (t, n), the relative velocity is
//   u_t = t.(v_i - v_j) + w_i (r_i x t) - w_j (r_j x t) - t.v_wall
//   u_n = n.(v_i - v_j) + w_i (r_i x n) - w_j (r_j x n) - n.v_wall
// and the diagonal Delassus block W = H^T M^-1 H:
//   W_tt = 1/m_i + 1/m_j + (r_i x t)^2/I_i + (r_j x t)^2/I_j, likewise W_nn, and
//   W_tn = (r_i x t)(r_i x n)/I_i + (r_j x t)(r_j x n)/I_j.
// Walls use the ground body slot (zero velocity and inverse mass) and carry their material
// velocity in wall_t, wall_n.

#include <algorithm>
#include <cstdint>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/laws/local_problem.hpp"

namespace cdbcm::solver {

/// One contact point as the body-level solver reads it (see the file comment for the formulas).
struct contact_row {
  body::body_index i = 0;  ///< candidate body
  body::body_index j = 0;  ///< antagonist body (the ground slot for walls)
  double nx = 0;           ///< unit normal from j to i, x; t = (-ny, nx)
  double ny = 1;           ///< unit normal, y
  double rti = 0;          ///< r_i x t (m)
  double rni = 0;          ///< r_i x n (m)
  double rtj = 0;          ///< r_j x t (m)
  double rnj = 0;          ///< r_j x n (m)
  double w_tt = 0;         ///< Delassus block W_tt (m/s per N s/m)
  double w_tn = 0;         ///< W_tn = W_nt
  double w_nn = 0;         ///< W_nn
  double wall_t = 0;       ///< tangential wall material velocity at x_c, end of step (m/s)
  double wall_n = 0;       ///< normal wall material velocity at x_c, end of step (m/s)
  double r_t = 0;          ///< tangential impulse over the step (N s/m)
  double r_n = 0;          ///< normal impulse over the step (N s/m)
  laws::velocity2 shift;   ///< restitution shift E u- (m/s)
  double gap = 0;          ///< gap at the intermediate configuration (m)
};

/// Relative velocity of a point from the current body velocities.
inline laws::velocity2 relative_velocity(const contact_row& c, const body::body_velocity& bi,
                                         const body::body_velocity& bj) {
  const double dvx = bi.vx - bj.vx, dvy = bi.vy - bj.vy;
  return {-c.ny * dvx + c.nx * dvy + bi.omega * c.rti - bj.omega * c.rtj - c.wall_t,
          c.nx * dvx + c.ny * dvy + bi.omega * c.rni - bj.omega * c.rnj - c.wall_n};
}

/// The local problem of point c whose current relative velocity is u: b = u - W R, the point's
/// own impulse taken out (laws/local_problem.hpp).
inline laws::local_problem local_problem_of(const contact_row& c, const laws::velocity2& u, double theta_h,
                                            double time_step) {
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
  return p;
}

/// Sets the diagonal Delassus block W of the point from its lever arms and the two bodies' inverse
/// masses and inertias (file comment). W_tt is kept at least 1e-6 W_nn, which keeps the block
/// invertible for a point on the axis.
inline void set_delassus_block(contact_row& c, const body::body_velocity& bi, const body::body_velocity& bj) {
  c.w_tt = bi.inv_mass + bj.inv_mass + c.rti * c.rti * bi.inv_inertia + c.rtj * c.rtj * bj.inv_inertia;
  c.w_nn = bi.inv_mass + bj.inv_mass + c.rni * c.rni * bi.inv_inertia + c.rnj * c.rnj * bj.inv_inertia;
  c.w_tn = c.rti * c.rni * bi.inv_inertia + c.rtj * c.rnj * bj.inv_inertia;
  c.w_tt = std::max(c.w_tt, 1e-6 * c.w_nn);
}

/// Adds the impulse increment (d_t, d_n) to body i and its opposite to body j.
inline void apply_impulse(const contact_row& c, body::body_velocity& bi, body::body_velocity& bj, double d_t,
                          double d_n) {
  const double px = -c.ny * d_t + c.nx * d_n, py = c.nx * d_t + c.ny * d_n;
  bi.vx += bi.inv_mass * px;
  bi.vy += bi.inv_mass * py;
  bi.omega += bi.inv_inertia * (d_t * c.rti + d_n * c.rni);
  bj.vx -= bj.inv_mass * px;
  bj.vy -= bj.inv_mass * py;
  bj.omega -= bj.inv_inertia * (d_t * c.rtj + d_n * c.rnj);
}

}  // namespace cdbcm::solver

#pragma once
// The narrow view a contact law sees: the 2x2 local problem of one contact point with every
// other impulse frozen (docs/theory.md, "Nonlinear Gauss-Seidel").
//
// Components are ordered (t, n): t = z x n is the tangent, n the normal pointing from the
// antagonist j to the candidate i. With R the impulse of this point over the step (N s/m,
// per unit thickness) and W its diagonal Delassus block,
//     u+ = W R + b
// is the relative velocity at the end of the step. The law turns u+ into the velocity its
// complementarity conditions act on (for example w = u+ + E u- with restitution) and solves
// for R exactly.

#include <cstdint>

namespace cdbcm::laws {

/// An impulse in the contact frame (N s/m).
struct impulse2 {
  double t = 0;  ///< tangential component
  double n = 0;  ///< normal component, > 0 in compression
};

/// A relative velocity in the contact frame (m/s).
struct velocity2 {
  double t = 0;  ///< tangential component
  double n = 0;  ///< > 0 when separating
};

/// The local problem of one contact point.
struct local_problem {
  double w_tt = 0;  ///< Delassus block W, tt entry (m/s per N s/m); W is symmetric positive definite
  double w_tn = 0;  ///< W, tn = nt entry
  double w_nn = 0;  ///< W, nn entry
  double b_t = 0;   ///< end-of-step tangential relative velocity without this point's impulse (m/s)
  double b_n = 0;   ///< the same, normal
  /// E u- from the restitution rule (a law adds it if it uses restitution); for an intact bonded point,
  /// the drift velocity of BondingLaw (B4) instead.
  velocity2 restitution_shift;
  double gap = 0;        ///< gap at the intermediate configuration q_m (m), < 0 in overlap
  double theta_h = 0;    ///< theta times the time step (s)
  double time_step = 0;  ///< h (s)
};

/// Which kind of pair a contact point belongs to, for laws whose parameters depend on it.
enum class pair_kind : std::uint8_t {
  between_bodies,  ///< two bodies (particles, balls, cells)
  against_wall,    ///< a body against a drum or plane wall
};

/// What the local solve found for one point.
enum class contact_status : std::uint8_t {
  inactive,        ///< not in the sweep this step (predicted gap open)
  open,            ///< in the sweep, no impulse
  stick,           ///< inside the cone (or an intact rigid bond)
  slide_positive,  ///< on the cone, impulse along +t
  slide_negative,  ///< on the cone, impulse along -t
  yielding,        ///< a cohesive point at its threshold (plastic flow)
};

/// The impulse a law assigns to a point and the branch of the law it lies on.
struct local_solution {
  impulse2 r;                                    ///< impulse over the step (N s/m)
  contact_status status = contact_status::open;  ///< which branch of the law
};

}  // namespace cdbcm::laws

#pragma once
// Frictional contact: Signorini + Coulomb on the restitution-weighted velocity, with the
// velocity-gap activity rule of Contact Dynamics (LMGC90's RST_CLB).
//
//   active  iff  g_m <= 0 (gap at the intermediate configuration; an open contact carries no force)
//   w = u+ + E u-        (E u- from the restitution rule; zero for the default e = 0)
//   0 <= R_n _|_ w_n >= 0,  |R_t| <= mu R_n,  sliding opposes w_t.
// If the point closes and sticks, u+ = -E u-: the classical restitution coefficients.

#include <string_view>

#include "cdbcm/error.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/coulomb_local_solver.hpp"

namespace cdbcm::laws {

struct signorini_coulomb {
  static constexpr std::string_view name = "signorini_coulomb";
  struct point_state {};

  double mu = 0.4;  ///< Coulomb friction coefficient (dimensionless, >= 0); 0.4 in the paper

  bool is_active(const local_problem& p, const point_state&) const { return p.gap <= 0; }

  local_solution solve_local(const local_problem& p, const point_state&) const {
    return solve_coulomb_local(p.w_tt, p.w_tn, p.w_nn, p.b_t + p.restitution_shift.t,
                               p.b_n + p.restitution_shift.n, mu);
  }

  void validate() const { require_non_negative("contact_law.mu", mu); }
};

/// Frictionless unilateral contact (Signorini only): signorini_coulomb with mu = 0, kept as a
/// type of its own so that an experiment can name it in a config struct.
struct frictionless {
  static constexpr std::string_view name = "frictionless";
  struct point_state {};

  bool is_active(const local_problem& p, const point_state&) const { return p.gap <= 0; }

  local_solution solve_local(const local_problem& p, const point_state&) const {
    return solve_coulomb_local(p.w_tt, p.w_tn, p.w_nn, p.b_t + p.restitution_shift.t,
                               p.b_n + p.restitution_shift.n, 0.0);
  }

  void validate() const {}
};

static_assert(ContactLaw<signorini_coulomb>);
static_assert(ContactLaw<frictionless>);

}  // namespace cdbcm::laws

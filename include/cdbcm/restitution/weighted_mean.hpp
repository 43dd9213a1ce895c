#pragma once
// The paper's restitution rule (Orozco et al., Eq. 1): Signorini and Coulomb act on the
// weighted means  u_n = (u_n+ + e_n u_n-)/(1 + e_n),  u_t = (u_t+ + e_t u_t-)/(1 + e_t).
// A positive factor leaves a complementarity condition unchanged, so the law works on
// w = u+ + E u- with E = diag(e_t, e_n) (as LMGC90's RST_CLB does).
// The shift applies whatever the sign of u_n-. For a point that is active while already
// separating (u_n- > 0, still overlapping at the intermediate configuration), dropping it would let
// the theta scheme credit the point the work R_n u_n- / 2 > 0 when the others push it back into
// compression; with the shift that work is R_n u_n- (1 - e_n) / 2, zero for e_n = 1, and a dense
// elastic pile no longer gains energy (docs/decisions.md).

#include <string_view>

#include "cdbcm/error.hpp"
#include "cdbcm/restitution/concepts.hpp"

namespace cdbcm::restitution {

/// The paper's rule (its Eq. 1): the contact law acts on the weighted mean velocities
/// \f[ u_n = \frac{u_n^+ + e_n u_n^-}{1 + e_n}, \qquad u_t = \frac{u_t^+ + e_t u_t^-}{1 + e_t}, \f]
/// passed to it as the shift \f$ E u^- = (e_t u_t^-, e_n u_n^-) \f$. Models RestitutionRule.
struct weighted_mean {
  /// Requirement (2) of RestitutionRule.
  static constexpr std::string_view name = "weighted_mean";

  double e_n = 0.0;  ///< normal restitution coefficient in [0, 1] (dimensionless)
  double e_t = 0.0;  ///< tangential restitution coefficient in [0, 1] (dimensionless)

  /// Requirement (3): (e_t u_t-, e_n u_n-) (m/s).
  laws::velocity2 shift(const laws::velocity2& u_minus) const { return {e_t * u_minus.t, e_n * u_minus.n}; }

  /// Requirement (4): e_n and e_t in [0, 1].
  void validate() const {
    require_in_range("restitution.e_n", e_n, 0.0, 1.0);
    require_in_range("restitution.e_t", e_t, 0.0, 1.0);
  }
};

/// Perfectly inelastic contact (e_n = e_t = 0): the end-of-step velocity alone enters the law.
struct none {
  /// Requirement (2) of RestitutionRule.
  static constexpr std::string_view name = "none";
  /// Requirement (3): always zero.
  laws::velocity2 shift(const laws::velocity2&) const { return {0, 0}; }
  /// Requirement (4): nothing to check.
  void validate() const {}
};

static_assert(RestitutionRule<weighted_mean>);
static_assert(RestitutionRule<none>);

}  // namespace cdbcm::restitution

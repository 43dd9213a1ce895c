#pragma once
// Compile-time composition of the simulator: a config struct names one type per policy family.
// A user runs an experiment by deriving from default_config and replacing one type:
//
//   struct my_config : cdbcm::default_config { using sweep_order = cdbcm::solver::sweep::alternating; };
//   cdbcm::simulation<my_config> sim;
//
// The defaults reproduce the paper: Signorini-Coulomb friction, the weighted-mean restitution
// rule of its Eq. (1), and a freshly shuffled sweep order in every Gauss-Seidel sweep.

#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/signorini_coulomb.hpp"
#include "cdbcm/restitution/concepts.hpp"
#include "cdbcm/restitution/weighted_mean.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"

namespace cdbcm {

/// Requirements on a simulator config C:
///  (1) C::contact_law models laws::ContactLaw;
///  (2) C::restitution models restitution::RestitutionRule;
///  (3) C::sweep_order models solver::sweep::SweepOrder.
template <class C>
concept SimulatorConfig = requires {
  typename C::contact_law;
  typename C::restitution;
  typename C::sweep_order;
}
&&laws::ContactLaw<typename C::contact_law>&& restitution::RestitutionRule<typename C::restitution>&&
    solver::sweep::SweepOrder<typename C::sweep_order>;

/// The paper's policies; derive from it and replace one type to run an experiment.
struct default_config {
  using contact_law = laws::signorini_coulomb;     ///< Signorini + Coulomb, mu = 0.4
  using restitution = restitution::weighted_mean;  ///< the weighted-mean rule (e = 0 by default)
  using sweep_order = solver::sweep::shuffled;     ///< a fresh random order in every sweep
};

static_assert(SimulatorConfig<default_config>);

}  // namespace cdbcm

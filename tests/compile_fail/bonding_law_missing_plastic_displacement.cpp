// A cohesive law with requirements (B1)-(B3) of BondingLaw but not (B4): adding a bond with it
// must be rejected, the diagnostic naming BondingLaw and the missing expression.
#include "cdbcm/simulation.hpp"

struct law_without_plastic_displacement {
  static constexpr std::string_view name = "law_without_plastic_displacement";
  struct point_state {
    bool bonded = false;
  };
  bool is_active(const cdbcm::laws::local_problem&, const point_state&) const { return true; }
  cdbcm::laws::local_solution solve_local(const cdbcm::laws::local_problem&, const point_state&) const {
    return {};
  }
  void validate() const {}
  point_state make_bond_point(double) const { return {true}; }
  static bool is_bonded(const point_state& s) { return s.bonded; }
  bool advance(point_state&, const cdbcm::laws::velocity2&, const cdbcm::laws::velocity2&,
               cdbcm::laws::contact_status, double, double) const {
    return false;
  }
};

struct cohesive_config : cdbcm::default_config {
  using contact_law = law_without_plastic_displacement;
};

void glue(cdbcm::simulation<cohesive_config>& sim) {
  sim.add_bond(0, 1, {0, 0}, {1, 0});
}

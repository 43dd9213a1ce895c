// A contact law without the static name of requirement (2).
#include "cdbcm/simulation.hpp"

struct bad_law {
  struct point_state {};
  bool is_active(const cdbcm::laws::local_problem&, const point_state&) const { return true; }
  cdbcm::laws::local_solution solve_local(const cdbcm::laws::local_problem&, const point_state&) const {
    return {};
  }
  void validate() const {}
};

struct bad_config : cdbcm::default_config {
  using contact_law = bad_law;
};

cdbcm::simulation<bad_config> sim;

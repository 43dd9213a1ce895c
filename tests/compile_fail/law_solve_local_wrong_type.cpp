// A contact law whose solve_local returns the impulse alone (no contact status) breaks
// requirement (5) of ContactLaw.
#include <string_view>

#include "cdbcm/simulation.hpp"

struct bad_law {
  static constexpr std::string_view name = "bad_law";
  struct point_state {};
  bool is_active(const cdbcm::laws::local_problem&, const point_state&) const { return true; }
  cdbcm::laws::impulse2 solve_local(const cdbcm::laws::local_problem&, const point_state&) const {
    return {};
  }
  void validate() const {}
};

struct bad_config : cdbcm::default_config {
  using contact_law = bad_law;
};

cdbcm::simulation<bad_config> sim;

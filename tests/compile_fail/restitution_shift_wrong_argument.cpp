// A restitution rule whose shift takes the normal velocity alone instead of the relative velocity
// vector breaks requirement (3) of RestitutionRule.
#include <string_view>

#include "cdbcm/simulation.hpp"

struct bad_rule {
  static constexpr std::string_view name = "bad_rule";
  cdbcm::laws::velocity2 shift(double) const { return {0, 0}; }
  void validate() const {}
};

struct bad_config : cdbcm::default_config {
  using restitution = bad_rule;
};

cdbcm::simulation<bad_config> sim;

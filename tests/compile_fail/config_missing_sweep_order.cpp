// A config that forgets one policy type must be rejected where simulation<> is named, and the
// diagnostic must name SimulatorConfig and the missing member.
#include "cdbcm/simulation.hpp"

struct bad_config {
  using contact_law = cdbcm::laws::signorini_coulomb;
  using restitution = cdbcm::restitution::weighted_mean;
};

cdbcm::simulation<bad_config> sim;

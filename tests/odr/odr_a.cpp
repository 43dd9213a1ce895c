// First of two translation units that both include the umbrella header and are linked into one
// program: a non-inline definition in a header (a function, a variable, an explicit
// specialisation) would be a duplicate symbol at link time.
#include "cdbcm/cdbcm.hpp"
#include "odr_functions.hpp"

namespace cdbcm_odr {

double drop_square_in_a() {
  // Instantiates the default simulation, the geometry helpers and the solver in this TU.
  cdbcm::simulation<> sim;
  sim.add_body(cdbcm::geometry::regular_polygon(4, 0.01), 2500.0);
  sim.step();
  return sim.bodies().size() == 1 ? sim.kinetic_energy() : -1.0;
}

}  // namespace cdbcm_odr

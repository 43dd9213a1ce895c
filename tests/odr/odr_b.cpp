// Second translation unit of the ODR test; instantiates the same templates as odr_a.cpp with a
// different config too, so that both TUs emit the shared inline definitions.
#include "cdbcm/cdbcm.hpp"
#include "odr_functions.hpp"

namespace cdbcm_odr {

namespace {
struct forward_config : cdbcm::default_config {
  using sweep_order = cdbcm::solver::sweep::forward;
};
}  // namespace

double drop_square_in_b() {
  cdbcm::simulation<> sim;
  sim.add_body(cdbcm::geometry::regular_polygon(4, 0.01), 2500.0);
  sim.step();
  cdbcm::simulation<forward_config> other;
  other.add_body(cdbcm::geometry::regular_polygon(4, 0.01), 2500.0);
  other.step();
  return sim.bodies().size() == 1 && other.bodies().size() == 1 ? sim.kinetic_energy() : -1.0;
}

}  // namespace cdbcm_odr

// Control for the compile_fail tests: the same kind of file with every requirement met must compile
// with the same command line, so the failures above are the requirements' and not the setup's.
#include <cstdint>
#include <string_view>
#include <vector>

#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/tessellation/concepts.hpp"

struct my_config : cdbcm::default_config {
  using sweep_order = cdbcm::solver::sweep::alternating;
};

cdbcm::simulation<my_config> sim;
cdbcm::simulation<> default_sim;

struct good_generator {
  static constexpr std::string_view name = "good_generator";
  std::vector<cdbcm::geometry::convex_polygon> tessellate(const cdbcm::geometry::convex_polygon& parent,
                                                          std::uint64_t) const {
    return {parent};
  }
  void validate() const {}
};

static_assert(cdbcm::tessellation::TessellationGenerator<good_generator>,
              "good_generator must model TessellationGenerator");

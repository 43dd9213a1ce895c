// A sweep order without arrange breaks requirement (4) of SweepOrder.
#include <cstdint>
#include <string_view>

#include "cdbcm/simulation.hpp"

struct bad_sweep {
  static constexpr std::string_view name = "bad_sweep";
  void begin_step(std::uint64_t) {}
};

struct bad_config : cdbcm::default_config {
  using sweep_order = bad_sweep;
};

cdbcm::simulation<bad_config> sim;

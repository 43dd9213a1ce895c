// libFuzzer harness over the FC2D reader (io/fc2d_reader.hpp): any input must give a problem
// or cdbcm::input_error. Any other exception, a crash or a sanitizer report is a bug. A
// problem that parses is also handed to the natural-map error and to a few NLGS sweeps,
// the code that trusts the reader's checks. Built and run by scripts/fuzz-fc2d.sh.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/io/fc2d_reader.hpp"
#include "cdbcm/solver/delassus_nlgs.hpp"
#include "cdbcm/solver/natural_map_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto file = cdbcm::io::parse_fc2d(text, "fuzz.dat");
    file.problem.validate();
    const std::vector<cdbcm::laws::impulse2> zero(file.problem.contacts());
    (void)cdbcm::solver::natural_map_error(file.problem, zero);
    cdbcm::solver::delassus_nlgs_options options;
    options.max_iterations = 4;
    options.check_every = 2;
    (void)cdbcm::solver::solve_delassus_nlgs(file.problem, options);  // throws input_error if W_cc is not SPD
  } catch (const cdbcm::input_error&) {
  }
  return 0;
}

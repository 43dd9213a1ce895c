// No simulation takes a tessellation generator as a policy, so the concept is checked the way a user's
// own code would: a static_assert with a message.
#include <cstdint>
#include <string_view>
#include <vector>

#include "cdbcm/tessellation/concepts.hpp"

struct bad_generator {
  static constexpr std::string_view name = "bad_generator";
  std::vector<cdbcm::geometry::convex_polygon> tessellate(const cdbcm::geometry::convex_polygon& parent,
                                                          std::uint64_t) const {
    return {parent};
  }
};

static_assert(cdbcm::tessellation::TessellationGenerator<bad_generator>,
              "bad_generator must model TessellationGenerator");

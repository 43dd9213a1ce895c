#pragma once
// The TessellationGenerator policy concept: how a breakable particle is cut into cells.

#include <concepts>
#include <cstdint>
#include <string_view>
#include <vector>

#include "cdbcm/geometry/convex_polygon.hpp"

namespace cdbcm::tessellation {

/// A tessellation generator: how a breakable particle is cut into cells. Requirements:
///  (1) T is copyable and default constructible; parameters are public members, checked by validate().
///  (2) T::name is a static constexpr std::string_view.
///  (3) gen.tessellate(parent, seed) -> std::vector<geometry::convex_polygon>: convex cells that
///      tile `parent` exactly (no gap, no overlap, neighbouring cells sharing whole sides with
///      identical end points), reproducible for a given seed.
///  (4) gen.validate() throws cdbcm::input_error naming the field if a parameter is out of range.
template <class T>
concept TessellationGenerator = std::copyable<T> && std::default_initializable<T> && requires {
  { T::name } -> std::convertible_to<std::string_view>;
} && requires(const T& gen, const geometry::convex_polygon& parent, std::uint64_t seed) {
  { gen.tessellate(parent, seed) } -> std::same_as<std::vector<geometry::convex_polygon>>;
  gen.validate();
};

}  // namespace cdbcm::tessellation

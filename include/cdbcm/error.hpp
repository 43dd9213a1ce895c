#pragma once
// The one exception type cdbcm throws for bad input, and the checks that build its messages.
// Every message names the field and the offending value so that a user can fix the input
// without reading the source.

#include <cmath>
#include <cstddef>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cdbcm {

/// Thrown for invalid input: a parameter out of range, a degenerate polygon, a malformed file.
/// field() names what was wrong (for example "material.density" or "vertex 3").
class input_error : public std::invalid_argument {
 public:
  /// what() reads "field: message".
  input_error(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  /// The name of the offending field or item.
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

namespace detail {
inline std::string format_value(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
}  // namespace detail

/// Throws unless value is a finite number.
inline void require_finite(std::string_view field, double value) {
  if (!std::isfinite(value))
    throw input_error(std::string(field), "must be a finite number, got " + detail::format_value(value));
}

/// Throws unless value is finite and > 0.
inline void require_positive(std::string_view field, double value) {
  require_finite(field, value);
  if (!(value > 0)) throw input_error(std::string(field), "must be > 0, got " + detail::format_value(value));
}

/// Throws unless value is finite and >= 0.
inline void require_non_negative(std::string_view field, double value) {
  require_finite(field, value);
  if (!(value >= 0))
    throw input_error(std::string(field), "must be >= 0, got " + detail::format_value(value));
}

/// The index of `text` in `names`; throws input_error(field, ...) listing the names otherwise
/// (the choices of a string-valued setting: a sweep order, a pass order).
inline std::size_t require_one_of(std::string_view field, std::span<const std::string_view> names,
                                  std::string_view text) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == text) return k;
  std::string known;
  for (const std::string_view n : names) known += (known.empty() ? "\"" : ", \"") + std::string(n) + "\"";
  throw input_error(std::string(field), "must be one of " + known + ", got \"" + std::string(text) + "\"");
}

/// Throws unless lo <= value <= hi (and finite).
inline void require_in_range(std::string_view field, double value, double lo, double hi) {
  require_finite(field, value);
  if (!(value >= lo && value <= hi))
    throw input_error(std::string(field), "must lie in [" + detail::format_value(lo) + ", " +
                                              detail::format_value(hi) + "], got " +
                                              detail::format_value(value));
}

}  // namespace cdbcm

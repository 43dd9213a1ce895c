#pragma once
// The RestitutionRule policy concept.
//
// A restitution rule maps the relative velocity at the start of the step, u-, to the shift
// E u- that the contact law adds to the end-of-step velocity u+ before applying its
// complementarity conditions (so that a sticking impact ends with u+ = -E u-).

#include <concepts>
#include <string_view>

#include "cdbcm/laws/local_problem.hpp"

namespace cdbcm::restitution {

/// A restitution rule: the shift E u- (m/s) added to u+ before the contact law applies its
/// complementarity conditions. Requirements:
///  (1) R is copyable and default constructible; parameters are public members, checked by validate().
///  (2) R::name is a static constexpr std::string_view.
///  (3) rule.shift(u_minus) -> laws::velocity2, the velocity shift (m/s) for a contact whose
///      relative velocity at the start of the step is u_minus.
///  (4) rule.validate() throws cdbcm::input_error naming the field if a parameter is out of range.
template <class R>
concept RestitutionRule = std::copyable<R> && std::default_initializable<R> && requires {
  { R::name } -> std::convertible_to<std::string_view>;
} && requires(const R& rule, const laws::velocity2& u_minus) {
  { rule.shift(u_minus) } -> std::same_as<laws::velocity2>;
  rule.validate();
};

}  // namespace cdbcm::restitution

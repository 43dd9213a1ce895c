#include "cdbcm/restitution/weighted_mean.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace cdbcm;

TEST_SUITE("restitution/weighted_mean") {
  TEST_CASE("the shift is E u-, so that a sticking impact ends with u+ = -E u-") {
    const restitution::weighted_mean rule{0.5, 0.25};
    const auto impact = rule.shift({2.0, -4.0});
    CHECK(impact.t == doctest::Approx(0.5));
    CHECK(impact.n == doctest::Approx(-2.0));
    // Applied also to a point separating at the start of the step (energy consistency).
    const auto separating = rule.shift({-1.0, 3.0});
    CHECK(separating.t == doctest::Approx(-0.25));
    CHECK(separating.n == doctest::Approx(1.5));
    const restitution::none none;
    CHECK(none.shift({2.0, -4.0}).n == 0);
    CHECK(none.shift({2.0, -4.0}).t == 0);
  }

  TEST_CASE("coefficients outside [0, 1] or NaN are rejected, naming the field") {
    auto field = [](restitution::weighted_mean rule) {
      try {
        rule.validate();
      } catch (const input_error& e) {
        return e.field();
      }
      return std::string("(none)");
    };
    CHECK(field({1.2, 0}) == "restitution.e_n");
    CHECK(field({-0.1, 0}) == "restitution.e_n");
    CHECK(field({0.5, std::nan("")}) == "restitution.e_t");
    CHECK(field({1.0, 1.0}) == "(none)");
  }
}

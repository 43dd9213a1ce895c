#include "cdbcm/solver/natural_map_error.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "cdbcm/random.hpp"
#include "delassus_test_problems.hpp"

using cdbcm::laws::impulse2;
using cdbcm::laws::velocity2;
using cdbcm::solver::block2;
using cdbcm::solver::delassus_matrix;
using cdbcm::solver::delassus_problem;
using cdbcm::solver::natural_map_error;
using cdbcm::test::construct;

namespace {

delassus_problem one_contact(block2 w, velocity2 q, double mu) {
  delassus_problem p;
  p.W = delassus_matrix::from_entries(1, {{0, 0, w}});
  p.q = {q};
  p.mu = {mu};
  return p;
}

}  // namespace

TEST_SUITE("solver/natural_map_error") {
  TEST_CASE("a sticking normal impact: exact solution has zero error, a wrong one the hand-computed error") {
    const auto p = one_contact({1, 0, 0, 1}, {0, -1}, 0.5);
    const std::vector<impulse2> exact = {{0, 1}};
    CHECK(natural_map_error(p, exact) == 0);
    // r = (0, 0.5): u = (0, -0.5), u~ = u, x = r - u~ = (0, 1) inside K, e = (0, -0.5), |q| = 1.
    const std::vector<impulse2> wrong = {{0, 0.5}};
    CHECK(natural_map_error(p, wrong) == doctest::Approx(0.5).epsilon(1e-15));
  }

  TEST_CASE("a sliding contact on the cone edge has zero error") {
    // W = I, q = (2, -1), mu = 0.5: r = (-0.5, 1), u = (1.5, 0) slides against r_t.
    const auto p = one_contact({1, 0, 0, 1}, {2, -1}, 0.5);
    const std::vector<impulse2> exact = {{-0.5, 1}};
    CHECK(natural_map_error(p, exact) == 0);
    const std::vector<impulse2> sticking = {{-2, 1}};  // outside the cone
    CHECK(natural_map_error(p, sticking) > 0.1);
    const std::vector<impulse2> wrong_direction = {{0.5, 1}};  // r_t along the slip
    CHECK(natural_map_error(p, wrong_direction) > 0.1);
  }

  TEST_CASE("an open contact carries nothing, also without friction") {
    for (const double mu : {0.0, 0.4}) {
      CAPTURE(mu);
      const auto p = one_contact({2, 0.1, 0.1, 1}, {0.3, 2}, mu);
      const std::vector<impulse2> none = {{0, 0}};
      // x = -u~ lies in the polar cone (for mu = 0 the half-plane x_n <= 0 with x_t = 0 too).
      const auto frictionless_open = one_contact({2, 0, 0, 1}, {0, 2}, mu);
      CHECK(natural_map_error(p, none) == 0);
      CHECK(natural_map_error(frictionless_open, none) == 0);
      const std::vector<impulse2> pushing = {{0, 0.1}};
      CHECK(natural_map_error(p, pushing) > 0.01);
    }
  }

  TEST_CASE("below |q| = 2.2e-16 the error is absolute") {
    const auto tiny = one_contact({1, 0, 0, 1}, {0, -1e-20}, 0.5);
    const std::vector<impulse2> none = {{0, 0}};
    // e = (0, -1e-20): relative would be 1, absolute is 1e-20.
    CHECK(natural_map_error(tiny, none) == doctest::Approx(1e-20).epsilon(1e-12));
    const auto small = one_contact({1, 0, 0, 1}, {0, -1e-15}, 0.5);
    CHECK(natural_map_error(small, none) == doctest::Approx(1.0).epsilon(1e-12));
  }

  TEST_CASE("constructed coupled problems: the chosen solution has zero error to round-off") {
    cdbcm::rng g(11);
    for (int trial = 0; trial < 200; ++trial) {
      const auto c = construct(g, 1 + g.below(8), 1.0);
      // Values are O(1) and each u sums 2 nc terms: round-off stays within 1e-14 of |q|.
      CHECK(natural_map_error(c.p, c.r) <= 1e-14);
      auto perturbed = c.r;
      perturbed[g.below(static_cast<std::uint32_t>(perturbed.size()))].n += 0.05;
      CHECK(natural_map_error(c.p, perturbed) > 1e-4);
    }
  }

  TEST_CASE("the error scales with the residual: twice the perturbation, about twice the error") {
    const auto p = one_contact({1, 0, 0, 1}, {0, -1}, 0.5);
    const std::vector<impulse2> a = {{0, 1 + 1e-3}}, b = {{0, 1 + 2e-3}};
    CHECK(natural_map_error(p, b) / natural_map_error(p, a) == doctest::Approx(2).epsilon(1e-9));
  }

  TEST_CASE("impulses of the wrong size are an input error") {
    const auto p = one_contact({1, 0, 0, 1}, {0, -1}, 0.5);
    const std::vector<impulse2> two(2);
    CHECK_THROWS_AS(natural_map_error(p, two), cdbcm::input_error);
  }
}

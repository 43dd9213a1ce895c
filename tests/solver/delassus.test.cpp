#include "cdbcm/solver/delassus.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "cdbcm/random.hpp"

using cdbcm::input_error;
using cdbcm::laws::impulse2;
using cdbcm::laws::velocity2;
using cdbcm::solver::block2;
using cdbcm::solver::block_entry;
using cdbcm::solver::delassus_matrix;
using cdbcm::solver::delassus_problem;

TEST_SUITE("solver/delassus") {
  TEST_CASE("entries are summed, sorted by column and the diagonal is found") {
    std::vector<block_entry> e = {
        {1, 2, {1, 2, 3, 4}}, {1, 0, {0.5, 0, 0, 0.5}}, {1, 2, {10, 20, 30, 40}},
        {0, 0, {2, 0, 0, 3}}, {2, 2, {5, 1, 1, 6}},
    };
    const auto W = delassus_matrix::from_entries(3, e);
    CHECK(W.contacts() == 3);
    CHECK(W.block_count() == 4);
    CHECK(W.block(1, 2) == block2{11, 22, 33, 44});
    CHECK(W.block(1, 0) == block2{0.5, 0, 0, 0.5});
    CHECK(W.block(0, 1) == block2{});
    CHECK(W.row_end(1) - W.row_begin(1) == 2);
    CHECK(W.columns()[W.row_begin(1)] == 0);  // increasing columns within a row
    CHECK(W.columns()[W.row_begin(1) + 1] == 2);
    CHECK(W.has_diagonal(0));
    CHECK_FALSE(W.has_diagonal(1));
    CHECK(W.diagonal(1) == block2{});
    CHECK(W.diagonal(2) == block2{5, 1, 1, 6});
  }

  TEST_CASE("an entry outside the matrix is an input error") {
    CHECK_THROWS_AS(delassus_matrix::from_entries(2, {{0, 2, {}}}), input_error);
    CHECK_THROWS_AS(delassus_matrix::from_entries(2, {{5, 0, {}}}), input_error);
  }

  TEST_CASE("multiply_add matches a dense product written out by hand") {
    // Dense 4x4 in (t0, n0, t1, n1) order:
    //   [[1, 2, 0, 5], [3, 4, 6, 0], [0, 0, 7, 8], [0, 9, 10, 11]]
    const auto W = delassus_matrix::from_entries(
        2, {{0, 0, {1, 2, 3, 4}}, {0, 1, {0, 5, 6, 0}}, {1, 0, {0, 0, 0, 9}}, {1, 1, {7, 8, 10, 11}}});
    const std::vector<impulse2> r = {{1, -1}, {2, 0.5}};
    const std::vector<velocity2> q = {{0.25, -0.5}, {1, 2}};
    std::vector<velocity2> u(2);
    W.multiply_add(r, q, u);
    CHECK(u[0].t == 1 * 1 + 2 * -1 + 0 * 2 + 5 * 0.5 + 0.25);
    CHECK(u[0].n == 3 * 1 + 4 * -1 + 6 * 2 + 0 * 0.5 - 0.5);
    CHECK(u[1].t == 0 + 0 + 7 * 2 + 8 * 0.5 + 1);
    CHECK(u[1].n == 0 + 9 * -1 + 10 * 2 + 11 * 0.5 + 2);
  }

  TEST_CASE("the column-major copy holds the same blocks, grouped by column") {
    cdbcm::rng g(7);
    std::vector<block_entry> e;
    for (int k = 0; k < 200; ++k)
      e.push_back({g.below(20),
                   g.below(20),
                   {g.uniform(-1, 1), g.uniform(-1, 1), g.uniform(-1, 1), g.uniform(-1, 1)}});
    const auto W = delassus_matrix::from_entries(20, e);
    const auto C = W.column_major();
    CHECK(C.block_count() == W.block_count());
    for (std::size_t c = 0; c < 20; ++c)
      for (std::size_t d = 0; d < 20; ++d) CHECK(C.block(d, c) == W.block(c, d));
    // block() relies on sorted rows, and the local solves on the diagonal positions.
    for (std::size_t d = 0; d < 20; ++d) {
      CAPTURE(d);
      for (std::uint32_t k = C.row_begin(d); k + 1 < C.row_end(d); ++k)
        CHECK(C.columns()[k] < C.columns()[k + 1]);
      CHECK(C.has_diagonal(d) == W.has_diagonal(d));
      CHECK(C.diagonal(d) == W.diagonal(d));
    }
  }

  TEST_CASE("problem validation names the offending field") {
    delassus_problem p;
    p.W = delassus_matrix::from_entries(1, {{0, 0, {1, 0, 0, 1}}});
    p.q = {{0, -1}};
    p.mu = {0.3};
    CHECK_NOTHROW(p.validate());
    p.mu = {-0.1};
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("delassus_problem.mu[0]"), input_error);
    p.mu = {0.3, 0.3};
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("delassus_problem.mu"), input_error);
    p.mu = {0.3};
    p.mu = {std::nan("")};
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("delassus_problem.mu[0]"), input_error);
    p.mu = {0.3};
    p.q = {{0, std::nan("")}};
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("delassus_problem.q[0].n"), input_error);
    p.q = {{-std::numeric_limits<double>::infinity(), 0}};
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("delassus_problem.q[0].t"), input_error);
    p.q = {{0, -1}};
    p.W = delassus_matrix::from_entries(1, {{0, 0, {1, 0, std::nan(""), 1}}});
    CHECK_THROWS_WITH_AS(p.validate(), doctest::Contains("delassus_problem.W block (0, 0)"), input_error);
  }
}

#pragma once
// The sparse linear solver the subspace method factors its reduced system with
// (solver/subspace_solve.hpp), as a policy: the default configuration carries none, so that the
// units that never select solver_method::subspace do not compile a sparse factorisation
// (Eigen's SparseLU costs about 6 s of CPU per translation unit at -O3). A configuration that
// wants the method names one:
//
//   struct my_config : cdbcm::default_config {
//     using linear_solver = cdbcm::solver::sparse_least_squares;  // cdbcm/solver/sparse_least_squares.hpp
//   };

#include <concepts>
#include <cstdint>
#include <span>

namespace cdbcm::solver {

/// One nonzero of a sparse matrix in triplet form; duplicates are summed.
struct sparse_entry {
  std::uint32_t row = 0;  ///< row index, < n
  std::uint32_t col = 0;  ///< column index, < n
  double value = 0;       ///< the entry
};

/// A direct solver of square, possibly nonsymmetric sparse systems K x = b. Requirements:
///  (1) S is default constructible and keeps its storage between factorisations;
///  (2) s.factor(entries, n) -> bool factors the n x n matrix given by its triplets (duplicates
///      summed), false if it is numerically singular;
///  (3) s.solve(x) overwrites the right-hand side x (size n) with the solution, after a
///      successful factor.
template <class S>
concept SparseLinearSolver = std::default_initializable<S> &&
    requires(S& s, std::span<const sparse_entry> entries, std::uint32_t n, std::span<double> x) {
  { s.factor(entries, n) } -> std::same_as<bool>;
  s.solve(x);
};

/// The default of a configuration: no sparse solver, so solver_method::subspace is not available
/// (the simulation says so, naming solver.method, when it is asked for).
struct no_linear_solver {};

namespace detail {
template <class C>
struct linear_solver_of {
  using type = no_linear_solver;
};
template <class C>
requires requires {
  typename C::linear_solver;
}
struct linear_solver_of<C> {
  using type = typename C::linear_solver;
};
}  // namespace detail

/// C::linear_solver if the configuration names one, no_linear_solver otherwise.
template <class C>
using linear_solver_of_t = typename detail::linear_solver_of<C>::type;

}  // namespace cdbcm::solver

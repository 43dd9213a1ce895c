#pragma once
// A regularised least-squares solve of a square sparse system K y = b as a SparseLinearSolver
// (solver/linear_solver.hpp), by the normal equations and Eigen's sparse LDL^T:
//   (K^T K + delta diag(K^T K)) y = K^T b.
// Why not an LU of K: the reduced system of the subspace method is singular in hyperstatic
// clusters, and its right-hand side is not exactly in K's range there (the velocity targets of a
// closed loop of sticking points disagree by the gaps' and the drum's small offsets). An exact
// or proximally regularised solve then answers with impulses of order (mismatch / regularisation),
// measured at 1e5 times the ball's weight impulse on the ball_number_25 bed (docs/performance.md,
// "Subspace minimisation"). The least-squares solution leaves the mismatch as a residual instead,
// and the Marquardt term delta diag(K^T K) makes the nearly singular directions carry almost
// nothing. On the determinate part it is the exact solve up to delta times the squared condition
// number; delta = 1e-12 keeps that below 1e-4 for condition numbers up to 1e4 (mass ratios of
// balls to pentagons of 260 and their lever arms).

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cdbcm/solver/linear_solver.hpp"

namespace cdbcm::solver {

/// Regularised normal equations with Eigen::SimplicialLDLT (file comment).
/// The factorisation is scratch between a factor() and its solve()s, not state: a copy (a
/// simulation copied or moved) starts with an empty one, since Eigen's factorisations cannot be
/// copied.
struct sparse_least_squares {
  double delta = 1e-12;  ///< Marquardt weight relative to diag(K^T K) (dimensionless), >= 0

  sparse_least_squares() = default;
  /// Copies delta; the copy's factorisation starts empty.
  sparse_least_squares(const sparse_least_squares& o) : delta(o.delta) {}
  /// Moves everything.
  sparse_least_squares(sparse_least_squares&&) noexcept = default;
  /// Copies delta; this one's factorisation is dropped.
  sparse_least_squares& operator=(const sparse_least_squares& o) {
    delta = o.delta;
    ldlt_.reset();
    return *this;
  }
  /// Moves everything.
  sparse_least_squares& operator=(sparse_least_squares&&) noexcept = default;
  ~sparse_least_squares() = default;

  /// Requirement (2).
  bool factor(std::span<const sparse_entry> entries, std::uint32_t n) {
    triplets_.clear();
    triplets_.reserve(entries.size());
    for (const sparse_entry& e : entries)
      triplets_.emplace_back(static_cast<int>(e.row), static_cast<int>(e.col), e.value);
    matrix_.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    matrix_.setFromTriplets(triplets_.begin(), triplets_.end());
    matrix_.makeCompressed();
    normal_ = matrix_.transpose() * matrix_;
    // An all-zero column (an unknown no equation sees) gets a unit diagonal: its solution is 0.
    for (Eigen::Index j = 0; j < normal_.outerSize(); ++j) {
      double& d = normal_.coeffRef(j, j);
      d = d > 0 ? d * (1 + delta) : 1.0;
    }
    if (!ldlt_) ldlt_ = std::make_unique<factorisation>();
    ldlt_->compute(normal_);
    return ldlt_->info() == Eigen::Success;
  }

  /// Requirement (3): x <- argmin |K y - x|^2 + delta |diag(K^T K)^(1/2) y|^2.
  void solve(std::span<double> x) {
    Eigen::Map<Eigen::VectorXd> b(x.data(), static_cast<Eigen::Index>(x.size()));
    rhs_ = matrix_.transpose() * b;
    b = ldlt_->solve(rhs_);
  }

 private:
  using factorisation = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::SparseMatrix<double> matrix_;
  Eigen::SparseMatrix<double> normal_;
  std::unique_ptr<factorisation> ldlt_;
  Eigen::VectorXd rhs_;
};

static_assert(SparseLinearSolver<sparse_least_squares>);

}  // namespace cdbcm::solver

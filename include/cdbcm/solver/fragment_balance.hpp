#pragma once
// The momentum balance of the cells of a locked fragment, and its minimum-norm internal impulses
// (docs/theory.md, "Rigid fragments").
//
// A locked fragment moves as one rigid body. Its cell c (mass m_c, inertia I_c about its
// centroid) then needs from the fragment's internal bonded points the impulse
//   B_c = M_c (v_c+ - v_c,free) - sum_ext H_c R_ext        (F_x, F_y in N s/m; torque in N s)
// with the external impulses R_ext fixed by the global solve. An internal point p between the
// cells a (candidate) and b (antagonist), frame (t, n), impulse R_p = (R_t, R_n), adds
//   +[t  n; r_a x t  r_a x n] R_p  to cell a   and   -[t  n; r_b x t  r_b x n] R_p  to cell b,
// r_a, r_b the lever arms of the point. Stacked, A R = B: 3 rows per cell, 2 columns per point.
// A has rank 3 (cells - 1) for a connected fragment: its left null space is the fragment's rigid
// resultant and moment, which the reduced solve balances exactly, so A R = B has solutions, and
// many (2 points per side make a fragment hyperstatic). In the fragment's own frame A does not
// change while it stays locked, so its pseudo-inverse A^+ is built once per lock (Eigen's complete
// orthogonal decomposition) and the minimum-norm solution R_0 = A^+ B costs one product per step.
// The torque rows are divided by a length of the fragment so that every entry is an impulse and
// the rank decision is not skewed by units.

#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <vector>

#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::solver {

/// One internal bonded point of a fragment, in the fragment's frame.
struct fragment_point {
  std::uint32_t cell_a = 0;       ///< local index (in the fragment) of the candidate cell
  std::uint32_t cell_b = 0;       ///< local index of the antagonist cell
  geometry::vec2 position{0, 0};  ///< the point, fragment frame (m)
  geometry::vec2 normal{0, 1};    ///< unit normal from b to a, fragment frame
};

/// A^+ of one fragment's balance matrix (see the file comment) and the product R_0 = A^+ B.
class fragment_balance {
 public:
  /// Builds A from the cells' centroids (fragment frame, m) and the internal points, and
  /// factorises it. `length` (m, > 0) scales the torque rows.
  void build(std::span<const geometry::vec2> centroids, std::span<const fragment_point> points,
             double length) {
    const auto rows = static_cast<Eigen::Index>(3 * centroids.size());
    const auto cols = static_cast<Eigen::Index>(2 * points.size());
    inv_length_ = 1.0 / length;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows, cols);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const fragment_point& p = points[k];
      const geometry::vec2 n = p.normal, t = geometry::perp(n);
      const geometry::vec2 ra = p.position - centroids[p.cell_a], rb = p.position - centroids[p.cell_b];
      const auto ct = static_cast<Eigen::Index>(2 * k), cn = ct + 1;
      const auto ia = static_cast<Eigen::Index>(3 * p.cell_a), ib = static_cast<Eigen::Index>(3 * p.cell_b);
      a(ia, ct) += t.x();
      a(ia + 1, ct) += t.y();
      a(ia + 2, ct) += geometry::cross(ra, t) * inv_length_;
      a(ia, cn) += n.x();
      a(ia + 1, cn) += n.y();
      a(ia + 2, cn) += geometry::cross(ra, n) * inv_length_;
      a(ib, ct) -= t.x();
      a(ib + 1, ct) -= t.y();
      a(ib + 2, ct) -= geometry::cross(rb, t) * inv_length_;
      a(ib, cn) -= n.x();
      a(ib + 1, cn) -= n.y();
      a(ib + 2, cn) -= geometry::cross(rb, n) * inv_length_;
    }
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(a);
    // Singular values below 1e-10 of the largest are the rigid modes (exactly 3 of them) or
    // rounding; the balance's coefficients are unit vectors and lengths of one scale.
    cod.setThreshold(1e-10);
    pinv_ = cod.pseudoInverse();
    rank_ = static_cast<std::uint32_t>(cod.rank());
    matrix_ = std::move(a);
  }

  /// R_0 = A^+ B for B given per cell as (F_x, F_y, torque) in the fragment frame (N s/m, N s);
  /// `impulses` receives (R_t, R_n) per point (N s/m).
  void solve(std::span<const double> rhs, std::span<double> impulses) const {
    scaled_.resize(static_cast<Eigen::Index>(rhs.size()));
    for (std::size_t k = 0; k < rhs.size(); ++k)
      scaled_[static_cast<Eigen::Index>(k)] = (k % 3 == 2) ? rhs[k] * inv_length_ : rhs[k];
    Eigen::Map<Eigen::VectorXd>(impulses.data(), static_cast<Eigen::Index>(impulses.size())).noalias() =
        pinv_ * scaled_;
  }

  /// |A R - B| / |B| of impulses R for right-hand side B (both as in solve()): how well R balances.
  double relative_residual(std::span<const double> rhs, std::span<const double> impulses) const {
    Eigen::VectorXd b(static_cast<Eigen::Index>(rhs.size()));
    for (std::size_t k = 0; k < rhs.size(); ++k)
      b[static_cast<Eigen::Index>(k)] = (k % 3 == 2) ? rhs[k] * inv_length_ : rhs[k];
    const Eigen::Map<const Eigen::VectorXd> r(impulses.data(), static_cast<Eigen::Index>(impulses.size()));
    const double scale = b.norm();
    return scale > 0 ? (matrix_ * r - b).norm() / scale : (matrix_ * r).norm();
  }

  /// Numerical rank of A: 3 (cells - 1) for a connected fragment.
  std::uint32_t rank() const { return rank_; }

 private:
  Eigen::MatrixXd matrix_;
  Eigen::MatrixXd pinv_;
  mutable Eigen::VectorXd scaled_;
  double inv_length_ = 1;
  std::uint32_t rank_ = 0;
};

}  // namespace cdbcm::solver

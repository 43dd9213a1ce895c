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
// change while it stays locked, so its pseudo-inverse A^+ = A^T (A A^T)^+ is built once per lock
// (Eigen's complete orthogonal decomposition of the Gram matrix) and the minimum-norm solution
// R_0 = A^+ B costs two products per step.
// The torque rows are divided by a length of the fragment so that every entry is an impulse and
// the rank decision is not skewed by units.

#include <Eigen/Dense>
#include <array>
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

/// A^+ of one fragment's balance matrix (see the file comment) and the product R_0 = A^+ B, as
/// A^T (A A^T)^+ B: the Gram matrix of a fragment of n cells is 3n x 3n while A is 3n x 2p with
/// p about 4.5 n points, and A itself is stored by columns of 3 + 3 entries, so a step reads about
/// a third of what a dense A^+ would take (memory, not arithmetic, bounds this at full scale).
///
/// `Matrix` is the dense matrix type of A and of the Gram pseudo-inverse (Eigen, double by
/// default). Being a template, the class compiles its decomposition only where a fragment is
/// built: as a plain class it cost every translation unit that includes simulation.hpp about 9 s
/// of compile time at -O3 (Eigen's complete orthogonal decomposition), used or not.
template <class Matrix = Eigen::MatrixXd>
class basic_fragment_balance {
  using vector = Eigen::Matrix<typename Matrix::Scalar, Eigen::Dynamic, 1>;

 public:
  /// Builds A from the cells' centroids (fragment frame, m) and the internal points, and
  /// factorises its Gram matrix. `length` (m, > 0) scales the torque rows.
  void build(std::span<const geometry::vec2> centroids, std::span<const fragment_point> points,
             double length) {
    const auto rows = static_cast<Eigen::Index>(3 * centroids.size());
    inv_length_ = 1.0 / length;
    columns_.resize(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      const fragment_point& p = points[k];
      const geometry::vec2 n = p.normal, t = geometry::perp(n);
      const geometry::vec2 ra = p.position - centroids[p.cell_a], rb = p.position - centroids[p.cell_b];
      columns_[k] = {
          p.cell_a,
          p.cell_b,
          {t.x(), t.y(), geometry::cross(ra, t) * inv_length_, geometry::cross(rb, t) * inv_length_},
          {n.x(), n.y(), geometry::cross(ra, n) * inv_length_, geometry::cross(rb, n) * inv_length_}};
    }
    Matrix a = Matrix::Zero(rows, static_cast<Eigen::Index>(2 * points.size()));
    for (std::size_t k = 0; k < points.size(); ++k)
      for (int e = 0; e < 2; ++e) {
        const auto col = static_cast<Eigen::Index>(2 * k + e);
        const auto& c = e == 0 ? columns_[k].t : columns_[k].n;
        const auto ia = static_cast<Eigen::Index>(3 * columns_[k].a),
                   ib = static_cast<Eigen::Index>(3 * columns_[k].b);
        a(ia, col) += c[0];
        a(ia + 1, col) += c[1];
        a(ia + 2, col) += c[2];
        a(ib, col) -= c[0];
        a(ib + 1, col) -= c[1];
        a(ib + 2, col) -= c[3];
      }
    const Matrix gram = a * a.transpose();
    Eigen::CompleteOrthogonalDecomposition<Matrix> cod(gram);
    // Eigenvalues below 1e-12 of the largest are the 3 rigid modes or rounding (A's singular
    // values squared: the coefficients are unit vectors and lengths of one scale).
    cod.setThreshold(1e-12);
    gram_pinv_ = cod.pseudoInverse();
    rank_ = static_cast<std::uint32_t>(cod.rank());
  }

  /// R_0 = A^T (A A^T)^+ B for B given per cell as (F_x, F_y, torque) in the fragment frame
  /// (N s/m, N s); `impulses` receives (R_t, R_n) per point (N s/m).
  void solve(std::span<const double> rhs, std::span<double> impulses) const {
    scaled_.resize(static_cast<Eigen::Index>(rhs.size()));
    for (std::size_t k = 0; k < rhs.size(); ++k)
      scaled_[static_cast<Eigen::Index>(k)] = (k % 3 == 2) ? rhs[k] * inv_length_ : rhs[k];
    y_.noalias() = gram_pinv_ * scaled_;
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      const column& c = columns_[k];
      const double* ya = y_.data() + 3 * c.a;
      const double* yb = y_.data() + 3 * c.b;
      const double dx = ya[0] - yb[0], dy = ya[1] - yb[1];
      impulses[2 * k] = c.t[0] * dx + c.t[1] * dy + c.t[2] * ya[2] - c.t[3] * yb[2];
      impulses[2 * k + 1] = c.n[0] * dx + c.n[1] * dy + c.n[2] * ya[2] - c.n[3] * yb[2];
    }
  }

  /// |A R - B| / |B| of impulses R for right-hand side B (both as in solve()): how well R balances.
  double relative_residual(std::span<const double> rhs, std::span<const double> impulses) const {
    vector r(static_cast<Eigen::Index>(rhs.size()));
    for (std::size_t k = 0; k < rhs.size(); ++k)
      r[static_cast<Eigen::Index>(k)] = -((k % 3 == 2) ? rhs[k] * inv_length_ : rhs[k]);
    const double scale = r.norm();
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      const column& c = columns_[k];
      const double rt = impulses[2 * k], rn = impulses[2 * k + 1];
      const auto ia = static_cast<Eigen::Index>(3 * c.a), ib = static_cast<Eigen::Index>(3 * c.b);
      r[ia] += c.t[0] * rt + c.n[0] * rn;
      r[ia + 1] += c.t[1] * rt + c.n[1] * rn;
      r[ia + 2] += c.t[2] * rt + c.n[2] * rn;
      r[ib] -= c.t[0] * rt + c.n[0] * rn;
      r[ib + 1] -= c.t[1] * rt + c.n[1] * rn;
      r[ib + 2] -= c.t[3] * rt + c.n[3] * rn;
    }
    return scale > 0 ? r.norm() / scale : r.norm();
  }

  /// Numerical rank of A: 3 (cells - 1) for a connected fragment.
  std::uint32_t rank() const { return rank_; }

 private:
  // Column pair of one point: (t_x, t_y, r_a x t / L, r_b x t / L), the same with n.
  struct column {
    std::uint32_t a = 0, b = 0;
    std::array<double, 4> t{}, n{};
  };
  std::vector<column> columns_;
  Matrix gram_pinv_;
  mutable vector scaled_, y_;
  double inv_length_ = 1;
  std::uint32_t rank_ = 0;
};

/// The balance of the library's fragments: Eigen's dynamic double matrices.
using fragment_balance = basic_fragment_balance<>;

}  // namespace cdbcm::solver

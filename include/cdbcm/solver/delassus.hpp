#pragma once
// The assembled Delassus problem of a whole time step: find impulses r and velocities
//     u = W r + q
// with, for every contact c, (r_c, u_c) satisfying Signorini + Coulomb (physics.md 4.1).
// W is stored as compressed rows of 2x2 blocks: for block row c, the block columns d with
// W_cd != 0 and the blocks themselves, in increasing d, contiguous (the NLGS sweep walks
// one block row per contact).
//
// Component order is (t, n) everywhere here, the order of laws::local_problem and of
// laws::solve_coulomb_local, so that a diagonal block feeds the local solver unchanged.
// Readers of files ordered (n, t) (io/fc2d_reader.hpp) swap on input and output.
//
// W is not assumed symmetric: recorded problems carry round-off asymmetry (1e-6 relative in
// the FC2D slider-crank files), so each block keeps both off-diagonal terms.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/laws/local_problem.hpp"

namespace cdbcm::solver {

/// A 2x2 block of W in the (t, n) order: u_t += tt r_t + tn r_n, u_n += nt r_t + nn r_n
/// (m/s per N s/m; the FC2D files are dimensionless).
struct block2 {
  double tt = 0;  ///< tangential velocity per tangential impulse
  double tn = 0;  ///< tangential velocity per normal impulse
  double nt = 0;  ///< normal velocity per tangential impulse
  double nn = 0;  ///< normal velocity per normal impulse

  /// The velocity this block gives to impulse r.
  laws::velocity2 apply(const laws::impulse2& r) const { return {tt * r.t + tn * r.n, nt * r.t + nn * r.n}; }
  /// Entrywise sum.
  block2& operator+=(const block2& o) {
    tt += o.tt, tn += o.tn, nt += o.nt, nn += o.nn;
    return *this;
  }
  /// Entrywise equality.
  friend bool operator==(const block2&, const block2&) = default;
};

/// One contribution W_cd (+)= value while assembling; duplicates are summed.
struct block_entry {
  std::uint32_t row = 0;     ///< block row c (contact whose velocity it changes)
  std::uint32_t column = 0;  ///< block column d (contact whose impulse it multiplies)
  block2 value;              ///< the block added
};

/// W as compressed block rows. Immutable once built; build with from_entries().
class delassus_matrix {
 public:
  /// diagonal_index() of a contact without a diagonal block.
  static constexpr std::uint32_t no_block = 0xFFFFFFFFu;

  delassus_matrix() = default;

  /// Sums the entries into a compressed-row block matrix of contacts x contacts blocks.
  /// Throws input_error if an entry lies outside the matrix.
  static delassus_matrix from_entries(std::size_t contacts, std::vector<block_entry> entries) {
    if (contacts >= no_block)
      throw input_error("delassus_matrix.contacts", "too many contacts: " + std::to_string(contacts));
    for (const auto& e : entries)
      if (e.row >= contacts || e.column >= contacts)
        throw input_error(
            "delassus_matrix block (" + std::to_string(e.row) + ", " + std::to_string(e.column) + ")",
            "outside a matrix of " + std::to_string(contacts) + " x " + std::to_string(contacts) + " blocks");
    std::stable_sort(entries.begin(), entries.end(), [](const block_entry& a, const block_entry& b) {
      return a.row != b.row ? a.row < b.row : a.column < b.column;
    });
    delassus_matrix m;
    m.row_start_.assign(contacts + 1, 0);
    m.diagonal_.assign(contacts, no_block);
    for (std::size_t k = 0; k < entries.size();) {
      const auto row = entries[k].row, column = entries[k].column;
      block2 sum = entries[k].value;
      for (++k; k < entries.size() && entries[k].row == row && entries[k].column == column; ++k)
        sum += entries[k].value;
      if (column == row) m.diagonal_[row] = static_cast<std::uint32_t>(m.column_.size());
      m.column_.push_back(column);
      m.block_.push_back(sum);
      ++m.row_start_[row + 1];
    }
    for (std::size_t c = 0; c < contacts; ++c) m.row_start_[c + 1] += m.row_start_[c];
    return m;
  }

  /// Number of block rows (contacts).
  std::size_t contacts() const { return diagonal_.size(); }
  /// Number of stored blocks.
  std::size_t block_count() const { return block_.size(); }

  /// Range [row_begin(c), row_end(c)) of block row c in columns() and blocks().
  std::uint32_t row_begin(std::size_t c) const { return row_start_[c]; }
  /// End of block row c (see row_begin).
  std::uint32_t row_end(std::size_t c) const { return row_start_[c + 1]; }
  /// Block column of every stored block, row after row.
  std::span<const std::uint32_t> columns() const { return column_; }
  /// Every stored block, row after row.
  std::span<const block2> blocks() const { return block_; }

  /// Position of W_cc in blocks(), or no_block if W_cc is absent (structurally zero).
  std::uint32_t diagonal_index(std::size_t c) const { return diagonal_[c]; }
  /// True if W_cc is stored.
  bool has_diagonal(std::size_t c) const { return diagonal_[c] != no_block; }
  /// W_cc, zero if absent.
  block2 diagonal(std::size_t c) const { return has_diagonal(c) ? block_[diagonal_[c]] : block2{}; }

  /// W_cd, zero if not stored.
  block2 block(std::size_t c, std::size_t d) const {
    const auto first = column_.begin() + row_start_[c], last = column_.begin() + row_start_[c + 1];
    const auto it = std::lower_bound(first, last, static_cast<std::uint32_t>(d));
    return it != last && *it == d ? block_[static_cast<std::size_t>(it - column_.begin())] : block2{};
  }

  /// u_c = (W r)_c + q_c for one block row.
  laws::velocity2 row_times(std::size_t c, std::span<const laws::impulse2> r, laws::velocity2 q_c) const {
    double ut = q_c.t, un = q_c.n;
    for (std::uint32_t k = row_start_[c]; k < row_start_[c + 1]; ++k) {
      const block2& w = block_[k];
      const laws::impulse2& rd = r[column_[k]];
      ut += w.tt * rd.t + w.tn * rd.n;
      un += w.nt * rd.t + w.nn * rd.n;
    }
    return {ut, un};
  }

  /// u = W r + q over all contacts; the spans must have contacts() entries.
  void multiply_add(std::span<const laws::impulse2> r, std::span<const laws::velocity2> q,
                    std::span<laws::velocity2> u) const {
    for (std::size_t c = 0; c < contacts(); ++c) u[c] = row_times(c, r, q[c]);
  }

  /// The same matrix stored by block columns (the blocks of column d contiguous): the
  /// layout an impulse-increment update u += W_{.d} dr_d walks. Rows of the result index
  /// the columns of *this and hold the *untransposed* blocks W_cd.
  delassus_matrix column_major() const {
    // A counting sort by column: the rows are walked in order, so each column's blocks come
    // out sorted by row with no comparison sort (through from_entries' stable_sort this copy
    // took 37 us instead of 5 on the 667-contact FC2D file, whose solve is 0 sweeps).
    delassus_matrix m;
    const std::size_t n = contacts();
    m.row_start_.assign(n + 1, 0);
    m.diagonal_.assign(n, no_block);
    m.column_.resize(block_.size());
    m.block_.resize(block_.size());
    for (const std::uint32_t d : column_) ++m.row_start_[d + 1];
    for (std::size_t d = 0; d < n; ++d) m.row_start_[d + 1] += m.row_start_[d];
    std::vector<std::uint32_t> next(m.row_start_.begin(), m.row_start_.end() - 1);
    for (std::uint32_t c = 0; c < n; ++c)
      for (std::uint32_t k = row_start_[c]; k < row_start_[c + 1]; ++k) {
        const std::uint32_t d = column_[k], slot = next[d]++;
        m.column_[slot] = c;
        m.block_[slot] = block_[k];
        if (c == d) m.diagonal_[d] = slot;
      }
    return m;
  }

 private:
  std::vector<std::uint32_t> row_start_{0};
  std::vector<std::uint32_t> column_;
  std::vector<block2> block_;
  std::vector<std::uint32_t> diagonal_;
};

/// A complete frictional contact problem in the (t, n) order: u = W r + q, and one Coulomb
/// coefficient per contact.
struct delassus_problem {
  delassus_matrix W;               ///< the Delassus operator, in 2x2 blocks
  std::vector<laws::velocity2> q;  ///< free relative velocity per contact (m/s)
  std::vector<double> mu;          ///< Coulomb friction coefficient per contact (dimensionless, >= 0)

  /// Number of contacts.
  std::size_t contacts() const { return mu.size(); }

  /// Throws input_error naming the field unless sizes agree, values are finite and mu >= 0.
  void validate() const {
    if (q.size() != W.contacts())
      throw input_error("delassus_problem.q", "has " + std::to_string(q.size()) + " contacts, W has " +
                                                  std::to_string(W.contacts()));
    if (mu.size() != W.contacts())
      throw input_error("delassus_problem.mu", "has " + std::to_string(mu.size()) + " contacts, W has " +
                                                   std::to_string(W.contacts()));
    // The field names are built only for a value that fails: three strings per contact cost
    // 32 us on the 667-contact FC2D file, ten times the rest of this validation.
    for (std::size_t c = 0; c < q.size(); ++c) {
      if (!std::isfinite(q[c].t)) require_finite("delassus_problem.q[" + std::to_string(c) + "].t", q[c].t);
      if (!std::isfinite(q[c].n)) require_finite("delassus_problem.q[" + std::to_string(c) + "].n", q[c].n);
      if (!(std::isfinite(mu[c]) && mu[c] >= 0))
        require_non_negative("delassus_problem.mu[" + std::to_string(c) + "]", mu[c]);
    }
    for (std::size_t c = 0; c < W.contacts(); ++c)
      for (std::uint32_t k = W.row_begin(c); k < W.row_end(c); ++k) {
        const block2& b = W.blocks()[k];
        for (const double v : {b.tt, b.tn, b.nt, b.nn})
          if (!std::isfinite(v))
            require_finite("delassus_problem.W block (" + std::to_string(c) + ", " +
                               std::to_string(W.columns()[k]) + ")",
                           v);
      }
  }
};

}  // namespace cdbcm::solver

#pragma once
// Writer of FC2D frictional contact problems in the 2x2-block storage (storage code 1) that
// io/fc2d_reader.hpp reads and Siconos 4.4's fc2d_driver takes as it is:
//
//   2   nc   1   2nc   2nc
//   nbblocks   nc   nc   (cumulated row sizes 2 4 ... 2nc)   (the same for columns)
//   filled1 = nc + 1   filled2 = nbblocks   (block row pointers)   (block column indices)
//   per block: its number, then its four values column-major in file order (n, t):
//              W_nn, W_tn, W_nt, W_tt
//   q (normal then tangent per contact)   mu (per contact)
//
// Values are written with 17 significant digits, so a file read back gives the same doubles.
// The warm start, which the format has no field for, goes to a file of its own (write_impulses:
// normal then tangent per contact), the layout of cdbcm-fc2d --solution-out and --start.

#include <cstdio>
#include <filesystem>
#include <span>
#include <string>

#include "cdbcm/io/atomic_file.hpp"
#include "cdbcm/solver/delassus.hpp"

namespace cdbcm::io {

namespace detail {
inline void append_number(std::string& out, double v) {
  char buf[40];
  const int len = std::snprintf(buf, sizeof buf, "%.17g", v);
  out.append(buf, static_cast<std::size_t>(len));
}
inline void append_integer(std::string& out, std::size_t v) {
  out += std::to_string(v);
}
}  // namespace detail

/// The text of problem p in FC2D 2x2-block storage (file comment). Throws input_error naming the
/// field if p does not validate (delassus_problem::validate), before anything is written.
inline std::string fc2d_text(const solver::delassus_problem& p) {
  p.validate();
  const std::size_t nc = p.contacts();
  const solver::delassus_matrix& W = p.W;
  std::string out;
  out.reserve(64 * W.block_count() + 64 * nc);
  const auto line = [&out] { out += '\n'; };
  out += "2\n";
  detail::append_integer(out, nc);
  out += "\n1\n";
  detail::append_integer(out, 2 * nc);
  line();
  detail::append_integer(out, 2 * nc);
  line();
  detail::append_integer(out, W.block_count());
  line();
  if (W.block_count() > 0) {
    detail::append_integer(out, nc);
    line();
    detail::append_integer(out, nc);
    line();
    for (int side = 0; side < 2; ++side) {
      for (std::size_t c = 0; c < nc; ++c) {
        detail::append_integer(out, 2 * (c + 1));
        out += '\t';
      }
      line();
    }
    detail::append_integer(out, nc + 1);
    line();
    detail::append_integer(out, W.block_count());
    line();
    for (std::size_t c = 0; c <= nc; ++c) {
      detail::append_integer(out, c < nc ? W.row_begin(c) : W.block_count());
      out += '\t';
    }
    line();
    for (const std::uint32_t d : W.columns()) {
      detail::append_integer(out, d);
      out += '\t';
    }
    line();
    for (std::size_t k = 0; k < W.block_count(); ++k) {
      const solver::block2& b = W.blocks()[k];
      detail::append_integer(out, k);
      line();
      for (const double v : {b.nn, b.tn, b.nt, b.tt}) {
        detail::append_number(out, v);
        line();
      }
    }
  }
  for (std::size_t c = 0; c < nc; ++c) {
    detail::append_number(out, p.q[c].n);
    line();
    detail::append_number(out, p.q[c].t);
    line();
  }
  for (std::size_t c = 0; c < nc; ++c) {
    detail::append_number(out, p.mu[c]);
    line();
  }
  return out;
}

/// Writes problem p to `path` atomically (io/atomic_file.hpp): a failed write leaves no partial file.
inline void write_fc2d(const std::filesystem::path& path, const solver::delassus_problem& p) {
  write_file_atomically(path, fc2d_text(p));
}

/// Writes impulses r, normal then tangent per contact, one value per line (the layout of
/// cdbcm-fc2d --solution-out and --start), atomically.
inline void write_impulses(const std::filesystem::path& path, std::span<const laws::impulse2> r) {
  std::string out;
  for (const laws::impulse2& x : r) {
    detail::append_number(out, x.n);
    out += '\n';
    detail::append_number(out, x.t);
    out += '\n';
  }
  write_file_atomically(path, out);
}

}  // namespace cdbcm::io

#pragma once
// Reader of FC2D frictional contact problems, the text format Siconos writes for its 2D test
// suite (frictionContact_printInFile: dimension, nc, the NumericsMatrix W, q, mu).
//
//   dimension (2)   nc   storage   size0   size1   W   q (2 nc values)   mu (nc values)
//
// W comes in one of three storages:
//   0 dense:   "size0 size1", then the values column by column (Siconos matrices are
//              column-major; each printed line is one column).
//   1 blocks:  nbblocks, block row and column counts, cumulated block sizes of rows and of
//              columns, filled1, filled2, the block row pointer (filled1 values) and block
//              column indices (filled2 values), then every block as its number followed by
//              its values column-major. nbblocks = 0 ends the matrix (W = 0).
//   2 sparse:  the origin (0 triplet, 2 compressed column), then CSparse's cs_print text:
//              a "CSparse Version ..." line, "m-by-n, nzmax: a nnz: b, 1-norm: x" and per
//              column "col j : locations a to b" with "row : value" lines (or, for a
//              triplet, "triplet: m-by-n, nzmax: a nnz: b" and "row column : value" lines).
// Repeated entries are summed, as the format's own readers do. Some dumps append an integer
// flag after mu; trailing integers are ignored, anything else is an error.
//
// File order is (normal, tangent) per contact: entry 2c is normal, 2c + 1 tangential. The
// problem returned is in the (t, n) order of solver/delassus.hpp.
//
// Every malformed, truncated or out-of-range input raises cdbcm::input_error whose message
// reads "<source> line <L>: expected <what>, got <what was found>".

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/solver/delassus.hpp"

namespace cdbcm::io {

/// The storage code of W in an FC2D file.
enum class fc2d_storage : int { dense = 0, sparse_block = 1, csparse = 2 };

/// One recorded FC2D problem as read from its file.
struct fc2d_file {
  std::string name;  ///< the file name without directory and ".dat", or the source name given
  fc2d_storage storage = fc2d_storage::dense;  ///< how W was stored in the file
  solver::delassus_problem problem;            ///< W, q and the friction coefficients
};

namespace detail {

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/// Whitespace tokenizer that knows the line of every token, for messages a user can act on.
class fc2d_tokens {
 public:
  fc2d_tokens(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  struct token {
    std::string_view text;
    std::size_t line = 0;
  };

  std::optional<token> next() {
    skip_space();
    if (pos_ >= text_.size()) return std::nullopt;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    last_line_ = line_;
    return token{text_.substr(start, pos_ - start), line_};
  }

  /// The next token, or an error naming what was expected. `what` is a string or a callable
  /// returning one, so that hot loops build their message only on failure.
  template <class What>
  token expect(const What& what) {
    auto t = next();
    if (!t) fail(last_line_, describe(what), "end of file");
    return *t;
  }

  /// Drops the rest of the current line (free text such as CSparse's version banner).
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  [[noreturn]] void fail(std::size_t line, std::string_view what, std::string_view got) const {
    throw input_error(std::string(source_) + " line " + std::to_string(line),
                      "expected " + std::string(what) + ", got " + std::string(got));
  }
  template <class What>
  [[noreturn]] void fail_token(const token& t, const What& what) const {
    fail(t.line, describe(what), quote(t.text));
  }

  /// An integer in [lo, hi] followed by suffix; the message names what and the range.
  template <class What>
  long long integer(const What& what, long long lo, long long hi, std::string_view suffix = {}) {
    const token t = expect(what);
    long long v = 0;
    if (!parse_integer(t.text, suffix, v) || v < lo || v > hi) fail_token(t, what);
    return v;
  }

  /// A finite real number.
  template <class What>
  double number(const What& what) {
    const token t = expect(what);
    double v = 0;
    if (!parse_number(t.text, v) || !std::isfinite(v)) fail_token(t, what);
    return v;
  }

  template <class What>
  void literal(std::string_view word, const What& what) {
    const token t = expect(what);
    if (t.text != word) fail_token(t, what);
  }

  template <class What>
  static std::string describe(const What& what) {
    if constexpr (std::is_invocable_v<const What&>)
      return std::string(what());
    else
      return std::string(what);
  }

  std::size_t last_line() const { return last_line_; }
  std::size_t size() const { return text_.size(); }

  static bool parse_integer(std::string_view s, std::string_view suffix, long long& v) {
    if (s.size() < suffix.size() || s.substr(s.size() - suffix.size()) != suffix) return false;
    s.remove_suffix(suffix.size());
    if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty();
  }

  static bool parse_number(std::string_view s, double& v) {
    if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty();
  }

  static std::string quote(std::string_view s) {
    std::string out = "'";
    const std::size_t shown = std::min<std::size_t>(s.size(), 40);
    for (std::size_t k = 0; k < shown; ++k) {
      const auto c = static_cast<unsigned char>(s[k]);
      if (c >= 0x20 && c < 0x7f) {
        out += static_cast<char>(c);
      } else {
        static constexpr char hex[] = "0123456789abcdef";
        out += "\\x";
        out += hex[c >> 4];
        out += hex[c & 15];
      }
    }
    if (shown < s.size()) out += "...";
    return out + "'";
  }

 private:
  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t last_line_ = 1;
};

inline std::string str(std::size_t v) {
  return std::to_string(v);
}

/// Adds the scalar W(i, j) (file order: index 2c normal, 2c + 1 tangent) to the block list.
inline void add_scalar(std::vector<solver::block_entry>& entries, std::size_t i, std::size_t j, double v) {
  if (v == 0) return;
  solver::block_entry e;
  e.row = static_cast<std::uint32_t>(i / 2);
  e.column = static_cast<std::uint32_t>(j / 2);
  const bool row_tangent = i % 2 == 1, column_tangent = j % 2 == 1;
  (row_tangent ? (column_tangent ? e.value.tt : e.value.tn) : (column_tangent ? e.value.nt : e.value.nn)) = v;
  entries.push_back(e);
}

inline void read_dense(fc2d_tokens& in, std::size_t n, std::vector<solver::block_entry>& entries) {
  const auto ln = static_cast<long long>(n);
  in.integer("the dense row count " + str(n), ln, ln);
  in.integer("the dense column count " + str(n), ln, ln);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i)
      add_scalar(entries, i, j,
                 in.number([&] { return "W value (row " + str(i) + ", column " + str(j) + ")"; }));
}

inline void read_sparse_block(fc2d_tokens& in, std::size_t nc, std::vector<solver::block_entry>& entries) {
  const long long max_blocks = static_cast<long long>(in.size() / 2);
  const auto nbblocks = static_cast<std::size_t>(in.integer(
      "the number of blocks nbblocks in [0, " + std::to_string(max_blocks) + "] (bounded by the file size)",
      0, max_blocks));
  if (nbblocks == 0) return;  // the format writes nothing else for an empty matrix
  const auto lnc = static_cast<long long>(nc);
  in.integer("the block row count nc = " + str(nc), lnc, lnc);
  in.integer("the block column count nc = " + str(nc), lnc, lnc);
  for (const char* side : {"row", "column"})
    for (std::size_t k = 0; k < nc; ++k) {
      const auto cumulated = static_cast<long long>(2 * (k + 1));
      in.integer("cumulated block " + std::string(side) + " size " + str(2 * (k + 1)) + " (2x2 blocks)",
                 cumulated, cumulated);
    }
  const auto filled1 =
      static_cast<std::size_t>(in.integer("filled1 in [1, nc + 1 = " + str(nc + 1) + "]", 1, lnc + 1));
  const auto filled2 = static_cast<std::size_t>(in.integer("filled2 = nbblocks = " + str(nbblocks),
                                                           static_cast<long long>(nbblocks),
                                                           static_cast<long long>(nbblocks)));
  std::vector<std::size_t> row_pointer(filled1);
  for (std::size_t k = 0; k < filled1; ++k) {
    const long long lo = k == 0 ? 0 : static_cast<long long>(row_pointer[k - 1]);
    const long long hi = k == 0 ? 0 : static_cast<long long>(filled2);
    const std::string what = k == 0 ? std::string("block row pointer 0 = 0")
                                    : "block row pointer " + str(k) + " in [" + str(row_pointer[k - 1]) +
                                          ", " + str(filled2) + "]";
    row_pointer[k] = static_cast<std::size_t>(in.integer(what, lo, hi));
  }
  if (row_pointer.back() != filled2)
    in.fail(in.last_line(), "the last block row pointer = filled2 = " + str(filled2),
            str(row_pointer.back()));
  std::vector<std::uint32_t> block_column(filled2);
  for (std::size_t k = 0; k < filled2; ++k)
    block_column[k] = static_cast<std::uint32_t>(
        in.integer("block column index " + str(k) + " in [0, " + str(nc - 1) + "]", 0, lnc - 1));
  for (std::size_t row = 0; row + 1 < filled1; ++row)
    for (std::size_t b = row_pointer[row]; b < row_pointer[row + 1]; ++b) {
      const auto lb = static_cast<long long>(b);
      in.integer([&] { return "block number " + str(b); }, lb, lb);
      double v[4];
      for (int k = 0; k < 4; ++k)
        v[k] = in.number([&] { return "value " + std::to_string(k + 1) + " of the 4 of block " + str(b); });
      // Column-major 2x2 in file order (n, t): v = (W_nn, W_tn, W_nt, W_tt).
      entries.push_back({static_cast<std::uint32_t>(row), block_column[b], {v[3], v[1], v[2], v[0]}});
    }
}

/// "m-by-n," (with the trailing comma) must give the NumericsMatrix sizes.
inline void read_csparse_sizes(fc2d_tokens& in, std::size_t n) {
  const std::string what = str(n) + "-by-" + str(n) + ",";
  const auto t = in.expect(what);
  if (t.text != what) in.fail_token(t, what);
}

inline void read_csparse(fc2d_tokens& in, std::size_t n, std::vector<solver::block_entry>& entries) {
  const long long origin = in.integer("the sparse origin 0 (triplet) or 2 (compressed column)", 0, 2);
  if (origin == 1) in.fail(in.last_line(), "the sparse origin 0 (triplet) or 2 (compressed column)", "'1'");
  in.literal("CSparse", "a 'CSparse Version' line");
  in.skip_line();
  const auto ln = static_cast<long long>(n);
  const long long max_entries = static_cast<long long>(in.size() / 4);
  if (origin == 0) {
    in.literal("triplet:", "'triplet:' (origin 0)");
    read_csparse_sizes(in, n);
    in.literal("nzmax:", "'nzmax:'");
    const long long nzmax = in.integer("nzmax >= 0", 0, std::numeric_limits<long long>::max());
    in.literal("nnz:", "'nnz:'");
    const long long nnz = in.integer("nnz in [0, " + std::to_string(std::min(nzmax, max_entries)) +
                                         "] (at most nzmax and bounded by the file size)",
                                     0, std::min(nzmax, max_entries));
    for (long long p = 0; p < nnz; ++p) {
      const auto which = [&](const char* part) {
        return std::string(part) + " of triplet entry " + std::to_string(p) + " in [0, " + str(n - 1) + "]";
      };
      const auto i = static_cast<std::size_t>(in.integer([&] { return which("the row"); }, 0, ln - 1));
      const auto j = static_cast<std::size_t>(in.integer([&] { return which("the column"); }, 0, ln - 1));
      in.literal(":", [&] { return "':' in triplet entry " + std::to_string(p); });
      add_scalar(entries, i, j, in.number([&] { return "the value of triplet entry " + std::to_string(p); }));
    }
    return;
  }
  read_csparse_sizes(in, n);
  in.literal("nzmax:", "'nzmax:'");
  const long long nzmax = in.integer("nzmax >= 0", 0, std::numeric_limits<long long>::max());
  in.literal("nnz:", "'nnz:'");
  const long long nnz =
      in.integer("'<nnz>,' with nnz in [0, " + std::to_string(std::min(nzmax, max_entries)) +
                     "] (at most nzmax and bounded by the file size)",
                 0, std::min(nzmax, max_entries), ",");
  in.literal("1-norm:", "'1-norm:'");
  {
    const auto t = in.expect("the 1-norm");
    double v = 0;
    if (!fc2d_tokens::parse_number(t.text, v)) in.fail_token(t, "the 1-norm (a number)");
  }
  long long p = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const auto header = [&](const char* part) {
      return std::string(part) + " in the header of column " + str(j);
    };
    in.literal("col", [&] { return header("'col'"); });
    in.integer([&] { return header(("the column number " + str(j)).c_str()); }, static_cast<long long>(j),
               static_cast<long long>(j));
    in.literal(":", [&] { return header("':'"); });
    in.literal("locations", [&] { return header("'locations'"); });
    in.integer([&] { return header(("the first location " + std::to_string(p)).c_str()); }, p, p);
    in.literal("to", [&] { return header("'to'"); });
    const long long last = in.integer(
        [&] {
          return header(
              ("the last location in [" + std::to_string(p - 1) + ", " + std::to_string(nnz - 1) + "]")
                  .c_str());
        },
        p - 1, nnz - 1);
    for (; p <= last; ++p) {
      const auto which = [&](const char* part) {
        return std::string(part) + " of entry " + std::to_string(p) + " (column " + str(j) + ")";
      };
      const auto i = static_cast<std::size_t>(
          in.integer([&] { return which("the row") + " in [0, " + str(n - 1) + "]"; }, 0, ln - 1));
      in.literal(":", [&] { return which("':'"); });
      add_scalar(entries, i, j, in.number([&] { return which("the value"); }));
    }
  }
  if (p != nnz)
    in.fail(in.last_line(), "nnz = " + std::to_string(nnz) + " entries over the columns", std::to_string(p));
}

}  // namespace detail

/// Parses the text of an FC2D file; source names it in error messages.
inline fc2d_file parse_fc2d(std::string_view text, std::string source) {
  detail::fc2d_tokens in(text, source);
  fc2d_file out;
  out.name = source;
  in.integer("the dimension 2 (an FC2D problem)", 2, 2);
  // q alone needs 2 nc tokens, hence at least 4 nc bytes: a larger nc is corrupt, and
  // refusing it here keeps allocations bounded by the file size.
  const long long max_nc = std::max<long long>(1, static_cast<long long>(text.size() / 4));
  const auto nc = static_cast<std::size_t>(in.integer(
      "the number of contacts nc in [1, " + std::to_string(max_nc) + "] (bounded by the file size)", 1,
      std::min<long long>(max_nc, 0x3FFFFFFF)));
  const std::size_t n = 2 * nc;
  out.storage =
      static_cast<fc2d_storage>(in.integer("the storage code 0 (dense), 1 (2x2 blocks) or 2 (sparse)", 0, 2));
  const auto ln = static_cast<long long>(n);
  in.integer("size0 = 2 nc = " + std::to_string(n), ln, ln);
  in.integer("size1 = 2 nc = " + std::to_string(n) + " (a square W)", ln, ln);

  std::vector<solver::block_entry> entries;
  switch (out.storage) {
    case fc2d_storage::dense:
      detail::read_dense(in, n, entries);
      break;
    case fc2d_storage::sparse_block:
      detail::read_sparse_block(in, nc, entries);
      break;
    case fc2d_storage::csparse:
      detail::read_csparse(in, n, entries);
      break;
  }
  out.problem.W = solver::delassus_matrix::from_entries(nc, std::move(entries));

  out.problem.q.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const auto which = [&](std::size_t k, const char* part) {
      return "q value " + std::to_string(k) + " (" + part + ", contact " + std::to_string(c) + ")";
    };
    out.problem.q[c].n = in.number([&] { return which(2 * c, "normal"); });
    out.problem.q[c].t = in.number([&] { return which(2 * c + 1, "tangent"); });
  }
  out.problem.mu.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const auto what = [&] { return "a friction coefficient mu >= 0 for contact " + std::to_string(c); };
    const auto t = in.expect(what);
    double v = 0;
    if (!detail::fc2d_tokens::parse_number(t.text, v) || !(v >= 0) || !std::isfinite(v))
      in.fail_token(t, what);
    out.problem.mu[c] = v;
  }
  while (const auto t = in.next()) {
    long long flag = 0;
    if (!detail::fc2d_tokens::parse_integer(t->text, {}, flag))
      in.fail_token(*t, "end of file or an integer flag");
  }
  return out;
}

/// Reads an FC2D file. Messages name the file as given; fc2d_file::name is its stem.
inline fc2d_file read_fc2d(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw input_error(path.string(), "is a directory, not an FC2D file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw input_error(path.string(), "cannot open the file");
  std::ostringstream text;
  text << f.rdbuf();
  if (f.bad()) throw input_error(path.string(), "read error");
  fc2d_file out = parse_fc2d(text.str(), path.string());
  out.name = path.stem().string();
  return out;
}

}  // namespace cdbcm::io

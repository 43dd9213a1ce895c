#include "cdbcm/io/fc2d_reader.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cdbcm/random.hpp"

using cdbcm::input_error;
using cdbcm::io::fc2d_storage;
using cdbcm::io::parse_fc2d;
using cdbcm::io::read_fc2d;

namespace {

const std::filesystem::path data_dir = std::filesystem::path(CDBCM_SOURCE_DIR) / "tests" / "data" / "fc2d";

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines, std::size_t count) {
  std::string out;
  for (std::size_t k = 0; k < count; ++k) out += lines[k] + "\n";
  return out;
}

// One nonsymmetric 2-contact problem written in every storage by hand, in the file order
// (index 2c normal, 2c + 1 tangent). Rows i, columns j:
//   W = [[4, 1, .5, 0], [1.5, 3, 0, .25], [.5, 0, 5, 2], [0, .75, 2.5, 6]]
//   q = (-1, .5, 2, -.25), mu = (.3, .6)
const std::string dense_text =
    "2\n2\n0\n4\n4\n4\t4\n"
    "4 1.5 0.5 0\n"  // column 0
    "1 3 0 0.75\n"   // column 1
    "0.5 0 5 2.5\n"  // column 2
    "0 0.25 2 6\n"   // column 3
    "-1 0.5 2 -0.25\n"
    "0.3 0.6\n";

const std::string block_text =
    "2\n2\n1\n4\n4\n"
    "4\n2\n2\n2\t4\t\n2\t4\t\n3\n4\n0\t2\t4\t\n0\t1\t0\t1\t\n"
    "0\n4\n1.5\n1\n3\n"
    "1\n0.5\n0\n0\n0.25\n"
    "2\n0.5\n0\n0\n0.75\n"
    "3\n5\n2.5\n2\n6\n"
    "-1 0.5 2 -0.25\n"
    "0.3 0.6\n";

const std::string csc_text =
    "2\n2\n2\n4\n4\n2\n"
    "CSparse Version 3.1.9, May 4, 2016.  Copyright (c) Timothy A. Davis, 2006-2016\n"
    "4-by-4, nzmax: 12 nnz: 12, 1-norm: 10.5\n"
    "    col 0 : locations 0 to 2\n      0 : 4\n      1 : 1.5\n      2 : 0.5\n"
    "    col 1 : locations 3 to 5\n      0 : 1\n      1 : 3\n      3 : 0.75\n"
    "    col 2 : locations 6 to 8\n      0 : 0.5\n      2 : 5\n      3 : 2.5\n"
    "    col 3 : locations 9 to 11\n      1 : 0.25\n      2 : 2\n      3 : 6\n"
    "-1 0.5 2 -0.25\n"
    "0.3 0.6\n";

// Triplet form, with W(3, 3) = 6 split into two entries that must be summed.
const std::string triplet_text =
    "2\n2\n2\n4\n4\n0\n"
    "CSparse Version 3.1.9, May 4, 2016.  Copyright (c) Timothy A. Davis, 2006-2016\n"
    "triplet: 4-by-4, nzmax: 16 nnz: 13\n"
    "    0 0 : 4\n    1 0 : 1.5\n    2 0 : 0.5\n    0 1 : 1\n    1 1 : 3\n    3 1 : 0.75\n"
    "    0 2 : 0.5\n    2 2 : 5\n    3 2 : 2.5\n    1 3 : 0.25\n    2 3 : 2\n    3 3 : 4\n    3 3 : 2\n"
    "-1 0.5 2 -0.25\n"
    "0.3 0.6\n";

void check_reference_problem(const cdbcm::solver::delassus_problem& p) {
  using cdbcm::solver::block2;
  REQUIRE(p.contacts() == 2);
  REQUIRE(p.W.contacts() == 2);
  // (t, n) order: tt = W(2c+1, 2d+1), tn = W(2c+1, 2d), nt = W(2c, 2d+1), nn = W(2c, 2d).
  CHECK(p.W.block(0, 0) == block2{3, 1.5, 1, 4});
  CHECK(p.W.block(0, 1) == block2{0.25, 0, 0, 0.5});
  CHECK(p.W.block(1, 0) == block2{0.75, 0, 0, 0.5});
  CHECK(p.W.block(1, 1) == block2{6, 2.5, 2, 5});
  CHECK(p.q[0].n == -1);
  CHECK(p.q[0].t == 0.5);
  CHECK(p.q[1].n == 2);
  CHECK(p.q[1].t == -0.25);
  CHECK(p.mu[0] == 0.3);
  CHECK(p.mu[1] == 0.6);
}

// Parses text; true on success, false on input_error; any other exception fails the test.
bool parses(const std::string& text) {
  try {
    const auto f = parse_fc2d(text, "mutated.dat");
    f.problem.validate();  // a successful parse is always a consistent problem
    CHECK(f.problem.W.contacts() == f.problem.contacts());
    return true;
  } catch (const input_error&) {
    return false;
  }
}

struct token_span {
  std::size_t begin, end, line;
};

std::vector<token_span> token_spans(const std::string& text) {
  std::vector<token_span> out;
  std::size_t line = 1;
  for (std::size_t k = 0; k < text.size();) {
    if (cdbcm::io::detail::is_space(text[k])) {
      if (text[k] == '\n') ++line;
      ++k;
      continue;
    }
    const std::size_t b = k;
    while (k < text.size() && !cdbcm::io::detail::is_space(text[k])) ++k;
    out.push_back({b, k, line});
  }
  return out;
}

// Lines of free text the format lets the reader skip (after the "CSparse" word).
bool on_banner_line(const std::string& text, const token_span& t) {
  const std::size_t line_start =
      text.rfind('\n', t.begin) == std::string::npos ? 0 : text.rfind('\n', t.begin) + 1;
  return text.compare(line_start, 7, "CSparse") == 0 && t.begin > line_start;
}

}  // namespace

TEST_SUITE("io/fc2d_reader") {
  TEST_CASE("every FC2D file of the suite loads with the contact count and storage of its README") {
    struct expected {
      const char* name;
      std::size_t nc;
      fc2d_storage storage;
    };
    const expected table[] = {
        {"FC2D_SliderCrankLagrangian00000", 2, fc2d_storage::dense},
        {"FC2D_SliderCrankLagrangian00001", 2, fc2d_storage::dense},
        {"FrictionContactProblem00031", 11, fc2d_storage::sparse_block},
        {"FrictionContactProblem00071", 89, fc2d_storage::sparse_block},
        {"FrictionContactProblem00374", 28, fc2d_storage::dense},
        {"FrictionContactProblem00394", 6, fc2d_storage::dense},
        {"fc2d_granularflowonwall_00667_00000", 667, fc2d_storage::csparse},
        {"fc2d_granularflowonwall_02020_00213", 2020, fc2d_storage::csparse},
    };
    for (const auto& e : table) {
      CAPTURE(e.name);
      const auto f = read_fc2d(data_dir / (std::string(e.name) + ".dat"));
      CHECK(f.name == e.name);
      CHECK(f.storage == e.storage);
      CHECK(f.problem.contacts() == e.nc);
      CHECK(f.problem.q.size() == e.nc);
      CHECK(f.problem.W.contacts() == e.nc);
      CHECK_NOTHROW(f.problem.validate());
      for (std::size_t c = 0; c < e.nc; ++c) CHECK(f.problem.W.has_diagonal(c));
    }
  }

  TEST_CASE("dense storage is column-major: each printed line is a column of W") {
    // Values copied from the file's text: line 7 is column 0, line 8 column 1.
    const auto f = read_fc2d(data_dir / "FC2D_SliderCrankLagrangian00000.dat");
    const auto w = f.problem.W.block(0, 0);
    CHECK(w.nn == 9.365610022253570150496671e+02);
    CHECK(w.tn == -4.642665883420582986218506e+02);  // W(1, 0): line 7, second value
    CHECK(w.nt == -4.642662921766745967033785e+02);  // W(0, 1): line 8, first value
    CHECK(w.tt == 2.365081445699369169233250e+02);
    CHECK(f.problem.W.block(1, 0).nn == -9.152908496264951736520743e+02);  // W(2, 0)
    CHECK(f.problem.q[0].n == -1.179087309965789476251530e+00);
    CHECK(f.problem.q[0].t == -8.407368208001527065675873e+00);
    CHECK(f.problem.mu[1] == 1.000000000000000020816682e-02);
  }

  TEST_CASE("2x2-block storage: blocks are column-major in (n, t) and placed by the block pattern") {
    const auto f = read_fc2d(data_dir / "FrictionContactProblem00031.dat");
    // Block 0 (row 0, column 0): 4.435920e-01 1.084202e-18 -1.084202e-18 1.330776e+00.
    const auto w = f.problem.W.block(0, 0);
    CHECK(w.nn == 4.435920e-01);
    CHECK(w.tn == 1.084202e-18);
    CHECK(w.nt == -1.084202e-18);
    CHECK(w.tt == 1.330776e+00);
    // Row pointer 0 1 2 3 4 5 6 8 ...: block row 6 holds blocks 6 and 7, columns 6 and 10.
    CHECK(f.problem.W.row_end(6) - f.problem.W.row_begin(6) == 2);
    CHECK(f.problem.W.columns()[f.problem.W.row_begin(6) + 1] == 10);
    CHECK(f.problem.W.block_count() == 15);
    CHECK(f.problem.mu[0] == 0.9);
  }

  TEST_CASE("CSparse storage: scalar entries land in the right block component") {
    const auto f = read_fc2d(data_dir / "fc2d_granularflowonwall_00667_00000.dat");
    // col 0: "0 : 856.713", "649 : -454.43"; col 1: "1 : 2559.98", "648 : 454.43", "649 : 903.676".
    CHECK(f.problem.W.block(0, 0).nn == 856.713);
    CHECK(f.problem.W.block(0, 0).tt == 2559.98);
    CHECK(f.problem.W.block(324, 0).tn ==
          -454.43);  // row 649 = tangent of contact 324, column 0 = normal of 0
    CHECK(f.problem.W.block(324, 0).nt == 454.43);  // row 648 = normal of 324, column 1 = tangent of 0
    CHECK(f.problem.W.block(324, 0).tt == 903.676);
    std::size_t stored_scalars = 0;
    for (const auto& b : f.problem.W.blocks())
      stored_scalars += (b.tt != 0) + (b.tn != 0) + (b.nt != 0) + (b.nn != 0);
    CHECK(stored_scalars == 3822);  // "nnz: 3822", no entry is zero or repeated
  }

  TEST_CASE("the same problem in the four encodings reads identically") {
    check_reference_problem(parse_fc2d(dense_text, "dense.dat").problem);
    check_reference_problem(parse_fc2d(block_text, "block.dat").problem);
    check_reference_problem(parse_fc2d(csc_text, "csc.dat").problem);
    check_reference_problem(parse_fc2d(triplet_text, "triplet.dat").problem);
  }

  TEST_CASE("a truncated file names the file, the line and what was expected") {
    const auto lines = split_lines(slurp(data_dir / "FrictionContactProblem00031.dat"));
    // Lines 15-19 are block 0 (its number, then 4 values): stop after its second value.
    try {
      parse_fc2d(join_lines(lines, 17), "FrictionContactProblem00031.dat");
      FAIL("no error");
    } catch (const input_error& e) {
      CHECK(std::string(e.what()) ==
            "FrictionContactProblem00031.dat line 17: expected value 3 of the 4 of block 0, got end of file");
    }
    try {
      parse_fc2d("", "empty.dat");
      FAIL("no error");
    } catch (const input_error& e) {
      CHECK(std::string(e.what()) ==
            "empty.dat line 1: expected the dimension 2 (an FC2D problem), got end of file");
    }
  }

  TEST_CASE("truncation at every line fails until the friction coefficients are complete") {
    struct sample {
      std::string name, text;
    };
    const std::vector<sample> samples = {
        {"dense", dense_text},
        {"block", block_text},
        {"csc", csc_text},
        {"triplet", triplet_text},
        {"FC2D_SliderCrankLagrangian00000", slurp(data_dir / "FC2D_SliderCrankLagrangian00000.dat")},
        {"FrictionContactProblem00031", slurp(data_dir / "FrictionContactProblem00031.dat")},
        {"FrictionContactProblem00394", slurp(data_dir / "FrictionContactProblem00394.dat")},
    };
    for (const auto& s : samples) {
      CAPTURE(s.name);
      const auto lines = split_lines(s.text);
      // The mu line is the last line, or the one before Siconos' trailing flag "1".
      const std::size_t mu_line = lines.back() == "1" ? lines.size() - 1 : lines.size();
      for (std::size_t k = 0; k < lines.size(); ++k) {
        CAPTURE(k);
        CHECK(parses(join_lines(lines, k)) == (k >= mu_line));
      }
      CHECK(parses(s.text));
    }
  }

  TEST_CASE("every token replaced by garbage is an input error") {
    const std::vector<std::string> samples = {dense_text, block_text, csc_text, triplet_text,
                                              slurp(data_dir / "FrictionContactProblem00031.dat")};
    for (const auto& text : samples) {
      const auto tokens = token_spans(text);
      for (const auto& t : tokens) {
        if (on_banner_line(text, t)) continue;  // free text by definition
        for (const std::string junk : {"garbage", "nan", "1e999", "0x10", "--1", "1.5.2", "1,"}) {
          std::string mutated = text;
          mutated.replace(t.begin, t.end - t.begin, junk);
          const std::string original = text.substr(t.begin, t.end - t.begin);
          // "nan" is a number, which is all the informational 1-norm has to be.
          if (junk == "nan" && t.begin >= 8 && text.compare(t.begin - 8, 7, "1-norm:") == 0) continue;
          CAPTURE(t.line);
          CAPTURE(original);
          CAPTURE(junk);
          CHECK_FALSE(parses(mutated));
        }
      }
    }
  }

  TEST_CASE("out-of-range values are rejected with the field in the message") {
    const auto expect_error = [](const std::string& text, const std::string& fragment) {
      try {
        parse_fc2d(text, "bad.dat");
        FAIL("no error for " << fragment);
      } catch (const input_error& e) {
        CHECK_MESSAGE(std::string(e.what()).find(fragment) != std::string::npos, std::string(e.what()));
      }
    };
    const auto replace_line = [](const std::string& text, std::size_t line, const std::string& with) {
      auto lines = split_lines(text);
      lines[line - 1] = with;
      return join_lines(lines, lines.size());
    };
    expect_error(replace_line(dense_text, 1, "3"), "line 1: expected the dimension 2");
    expect_error(replace_line(dense_text, 2, "0"), "line 2: expected the number of contacts nc in [1,");
    expect_error(replace_line(dense_text, 2, "-4"), "line 2: expected the number of contacts");
    expect_error(replace_line(dense_text, 2, "1000000000"), "(bounded by the file size), got '1000000000'");
    expect_error(replace_line(dense_text, 3, "3"), "line 3: expected the storage code");
    expect_error(replace_line(dense_text, 5, "6"), "line 5: expected size1 = 2 nc = 4 (a square W), got '6'");
    expect_error(replace_line(dense_text, 4, "2"), "line 4: expected size0 = 2 nc = 4");
    expect_error(replace_line(dense_text, 7, "4 nan 0.5 0"),
                 "line 7: expected W value (row 1, column 0), got 'nan'");
    expect_error(replace_line(dense_text, 7, "4 inf 0.5 0"), "got 'inf'");
    expect_error(replace_line(dense_text, 12, "0.3 -0.6"),
                 "line 12: expected a friction coefficient mu >= 0 for contact 1, got '-0.6'");
    expect_error(replace_line(dense_text, 12, "0.3 nan"),
                 "friction coefficient mu >= 0 for contact 1, got 'nan'");
    expect_error(replace_line(dense_text, 11, "-1 0.5 2 nan"), "q value 3 (tangent, contact 1), got 'nan'");
    expect_error(dense_text + "extra\n", "line 13: expected end of file or an integer flag, got 'extra'");
    // Blocks: column index out of range, inconsistent row pointer, wrong block number.
    expect_error(replace_line(block_text, 14, "0 1 0 2"), "block column index 3 in [0, 1], got '2'");
    expect_error(replace_line(block_text, 13, "0 5 4"),
                 "line 13: expected block row pointer 1 in [0, 4], got '5'");
    expect_error(replace_line(block_text, 13, "0 3 2"),
                 "line 13: expected block row pointer 2 in [3, 4], got '2'");
    expect_error(replace_line(block_text, 13, "0 2 3"), "the last block row pointer = filled2 = 4, got 3");
    expect_error(replace_line(block_text, 15, "1"), "line 15: expected block number 0, got '1'");
    expect_error(replace_line(block_text, 9, "2 5"), "cumulated block row size 4 (2x2 blocks), got '5'");
    expect_error(replace_line(block_text, 7, "3"), "the block row count nc = 2, got '3'");
    // CSparse: row out of range, wrong location counts, wrong sizes, wrong origin.
    expect_error(replace_line(csc_text, 10, "      4 : 4"),
                 "the row of entry 0 (column 0) in [0, 3], got '4'");
    expect_error(replace_line(csc_text, 9, "    col 0 : locations 0 to 12"), "the last location in [-1, 11]");
    expect_error(replace_line(csc_text, 8, "4-by-5, nzmax: 12 nnz: 12, 1-norm: 10.5"), "expected 4-by-4,");
    expect_error(replace_line(csc_text, 6, "3"), "line 6: expected the sparse origin 0 (triplet) or 2");
    expect_error(replace_line(csc_text, 6, "1"), "line 6: expected the sparse origin 0 (triplet) or 2");
    expect_error(replace_line(csc_text, 8, "4-by-4, nzmax: 13 nnz: 13, 1-norm: 10.5"),
                 "expected nnz = 13 entries over the columns, got 12");
    expect_error(replace_line(triplet_text, 9, "    1 7 : 4"),
                 "the column of triplet entry 0 in [0, 3], got '7'");
  }

  TEST_CASE("an empty 2x2-block matrix (nbblocks = 0) ends the matrix") {
    const auto f = parse_fc2d("2\n1\n1\n2\n2\n0\n-1 0\n0.5\n", "empty_w.dat");
    CHECK(f.problem.W.block_count() == 0);
    CHECK(f.problem.q[0].n == -1);
  }

  TEST_CASE("a missing file is an input error naming it") {
    CHECK_THROWS_WITH_AS(read_fc2d(data_dir / "no_such_file.dat"), doctest::Contains("no_such_file.dat"),
                         input_error);
    CHECK_THROWS_WITH_AS(read_fc2d(data_dir), doctest::Contains("is a directory"), input_error);
  }

  TEST_CASE("random byte mutations give a problem or an input error, never anything else") {
    cdbcm::rng g(2024);
    const std::vector<std::string> samples = {dense_text, block_text, csc_text, triplet_text};
    const char alphabet[] = "0123456789 \n\t-+.eE:,abxnNaIi";
    int accepted = 0, rejected = 0;
    for (int k = 0; k < 20000; ++k) {
      std::string text = samples[g.below(4)];
      const int edits = 1 + static_cast<int>(g.below(3));
      for (int e = 0; e < edits && !text.empty(); ++e) {
        const std::size_t at = g.below(static_cast<std::uint32_t>(text.size()));
        switch (g.below(3)) {
          case 0:
            text[at] = alphabet[g.below(sizeof alphabet - 1)];
            break;
          case 1:
            text.erase(at, 1 + g.below(4));
            break;
          default:
            text.insert(at, 1, alphabet[g.below(sizeof alphabet - 1)]);
            break;
        }
      }
      (parses(text) ? accepted : rejected) += 1;
    }
    // Both outcomes occur (a digit changed inside a value is still a valid file).
    CHECK(accepted > 0);
    CHECK(rejected > 0);
  }

  TEST_CASE("fuzzer regression inputs give a problem or an input error") {
    const auto dir = std::filesystem::path(CDBCM_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
    REQUIRE(std::filesystem::is_directory(dir));
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
      const std::string name = entry.path().filename().string();
      CAPTURE(name);
      const bool ok = parses(slurp(entry.path()));  // any other exception than input_error fails
      // Hand-made probes say what they expect in their name; fuzzer finds may go either way.
      if (name.rfind("valid_", 0) == 0) CHECK(ok);
      if (name.rfind("invalid_", 0) == 0) CHECK_FALSE(ok);
      ++files;
    }
    CHECK(files > 0);
  }
}

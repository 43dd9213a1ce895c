// cdbcm-fc2d: solves FC2D frictional contact problems (Siconos' 2D test-suite format) with
// the Delassus-level NLGS and reports iterations, natural-map error and solver time per file.
// With --solution-out it writes the impulses in the files' own order (normal then tangent per
// contact), so that an independent checker can verify them.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cdbcm/error.hpp"
#include "cdbcm/io/fc2d_reader.hpp"
#include "cdbcm/solver/delassus_nlgs.hpp"
#include "cdbcm/solver/natural_map_error.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"

namespace {

constexpr std::string_view usage =
    "usage: cdbcm-fc2d [--tolerance TOL] [--max-iterations N] [--check-every K] [--refresh-every M]\n"
    "                  [--relaxation OMEGA] [--sweep shuffled|forward|alternating]\n"
    "                  [--update rows|incremental] [--solution-out DIR] FILE...\n"
    "\n"
    "Solves each FC2D problem (u = W r + q with Signorini + Coulomb per contact) by nonlinear\n"
    "Gauss-Seidel and prints one row per file: name, contacts, iterations (sweeps), natural-map\n"
    "error and seconds spent in the solver alone (building the solver for the problem read, its\n"
    "sweeps and error checks; reading the file and starting the process are not counted).\n"
    "\n"
    "  --tolerance TOL       natural-map error to reach, relative to |q| (default 1e-5)\n"
    "  --max-iterations N    sweep cap (default 10000)\n"
    "  --check-every K       sweeps between two error evaluations (default 1)\n"
    "  --refresh-every M     incremental update: most sweeps between two recomputations of\n"
    "                        u = W r + q (default 50)\n"
    "  --relaxation OMEGA    over/under-relaxation in (0, 2) (default 1)\n"
    "  --sweep ORDER         contact order in each sweep (default shuffled, fixed seed)\n"
    "  --update MODE         rows: b_c from block row c; incremental: keep u = W r + q (default "
    "incremental)\n"
    "  --solution-out DIR    write DIR/<name>.r.txt: 2 nc impulses, normal then tangent per contact\n"
    "  --help                print this text\n"
    "\n"
    "Exit status: 0 if every file was read and solved to the tolerance, 1 otherwise, 2 on bad usage.\n";

struct arguments {
  cdbcm::solver::delassus_nlgs_options options;
  std::string sweep = "shuffled";
  std::filesystem::path solution_out;
  std::vector<std::filesystem::path> files;
};

[[noreturn]] void bad_usage(const std::string& message) {
  std::cerr << "cdbcm-fc2d: " << message << "\n\n" << usage;
  std::exit(2);
}

double parse_double(std::string_view flag, const std::string& text) {
  double v = 0;
  if (!cdbcm::io::detail::fc2d_tokens::parse_number(text, v))
    bad_usage(std::string(flag) + " expects a number, got '" + text + "'");
  return v;
}

int parse_int(std::string_view flag, const std::string& text) {
  long long v = 0;
  if (!cdbcm::io::detail::fc2d_tokens::parse_integer(text, {}, v) || v < 0 || v > 1'000'000'000)
    bad_usage(std::string(flag) + " expects a non-negative integer, got '" + text + "'");
  return static_cast<int>(v);
}

arguments parse_arguments(int argc, char** argv) {
  arguments a;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    const auto value = [&]() -> std::string {
      if (k + 1 >= argc) bad_usage(arg + " needs a value");
      return argv[++k];
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << usage;
      std::exit(0);
    } else if (arg == "--tolerance") {
      a.options.tolerance = parse_double(arg, value());
    } else if (arg == "--max-iterations") {
      a.options.max_iterations = parse_int(arg, value());
    } else if (arg == "--check-every") {
      a.options.check_every = parse_int(arg, value());
    } else if (arg == "--refresh-every") {
      a.options.refresh_every = parse_int(arg, value());
    } else if (arg == "--relaxation") {
      a.options.relaxation = parse_double(arg, value());
    } else if (arg == "--sweep") {
      a.sweep = value();
      if (a.sweep != "shuffled" && a.sweep != "forward" && a.sweep != "alternating")
        bad_usage("--sweep expects shuffled, forward or alternating, got '" + a.sweep + "'");
    } else if (arg == "--update") {
      const std::string mode = value();
      if (mode == "rows")
        a.options.update = cdbcm::solver::velocity_update::row_recompute;
      else if (mode == "incremental")
        a.options.update = cdbcm::solver::velocity_update::incremental;
      else
        bad_usage("--update expects rows or incremental, got '" + mode + "'");
    } else if (arg == "--solution-out") {
      a.solution_out = value();
    } else if (arg.size() > 1 && arg[0] == '-') {
      bad_usage("unknown option '" + arg + "'");
    } else {
      a.files.emplace_back(arg);
    }
  }
  if (a.files.empty()) bad_usage("no input file");
  try {
    a.options.validate();
  } catch (const cdbcm::input_error& e) {
    bad_usage(e.what());
  }
  return a;
}

cdbcm::solver::delassus_nlgs_result solve(const cdbcm::solver::delassus_problem& p, const arguments& a) {
  using namespace cdbcm::solver;
  if (a.sweep == "forward") return solve_delassus_nlgs(p, a.options, sweep::forward{});
  if (a.sweep == "alternating") return solve_delassus_nlgs(p, a.options, sweep::alternating{});
  return solve_delassus_nlgs(p, a.options, sweep::shuffled{});
}

void write_solution(const std::filesystem::path& path, const std::vector<cdbcm::laws::impulse2>& r) {
  std::FILE* f = std::fopen(path.string().c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path.string());
  bool ok = true;
  for (const auto& rc : r) ok = ok && std::fprintf(f, "%.17g\n%.17g\n", rc.n, rc.t) > 0;  // file order (n, t)
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) throw std::runtime_error("error while writing " + path.string());
}

}  // namespace

int main(int argc, char** argv) {
#ifdef __GLIBC__
  // Keep freed heap memory in the process and serve large blocks from the heap too, so that
  // the solver's buffers reuse the pages the reader has touched: by default glibc returns
  // them (trim, and mmap for blocks over 128 KiB), and each page touched afresh is a page
  // fault, about 15 us on the 2-core VM of docs/performance.md, 3 times the solve of the
  // 667-contact file.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
  const arguments a = parse_arguments(argc, argv);
  if (!a.solution_out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.solution_out, ec);
    if (ec) {
      std::cerr << "cdbcm-fc2d: cannot create " << a.solution_out.string() << ": " << ec.message() << "\n";
      return 1;
    }
  }
  std::printf("%-42s %8s %10s %12s %12s\n", "file", "contacts", "iterations", "error", "seconds");
  int failures = 0;
  for (const auto& file : a.files) {
    try {
      const auto problem = cdbcm::io::read_fc2d(file);
      // Timed around the solver's construction too (its buffers and the column-major copy of
      // W), not only solve(): that is what a caller pays to go from a read problem to impulses.
      const auto start = std::chrono::steady_clock::now();
      const auto result = solve(problem.problem, a);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("%-42s %8zu %10d %12.3e %12.9f%s\n", problem.name.c_str(), problem.problem.contacts(),
                  result.iterations, result.error, seconds, result.converged ? "" : "  NOT CONVERGED");
      std::fflush(stdout);
      if (!result.converged) {
        ++failures;
        std::cerr << "cdbcm-fc2d: " << file.string() << ": not converged after " << result.iterations
                  << " sweeps (natural-map error " << result.error << " > " << a.options.tolerance << ")\n";
      }
      if (!a.solution_out.empty()) write_solution(a.solution_out / (problem.name + ".r.txt"), result.r);
    } catch (const std::exception& e) {
      ++failures;
      std::fflush(stdout);
      std::cerr << "cdbcm-fc2d: " << e.what() << "\n";
    }
  }
  return failures == 0 ? 0 : 1;
}

// cdbcm-fc2d: solves FC2D frictional contact problems (Siconos' 2D test-suite format) with
// the Delassus-level NLGS and reports iterations, natural-map error and solver time per file.
// With --solution-out it writes the impulses in the files' own order (normal then tangent per
// contact), so that an independent checker can verify them.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cdbcm/error.hpp"
#include "cdbcm/io/fc2d_reader.hpp"
#include "cdbcm/solver/delassus_nlgs.hpp"
#include "cdbcm/solver/natural_map_error.hpp"
#include "cdbcm/solver/sweep/selectable.hpp"
#include "common/cli.hpp"

namespace {

struct arguments {
  // The focused passes by default, as in cdbcm-mill (numerics.solver = "focused"): on the
  // 2020-contact file they reach the tolerance in 74 sweeps and 145 sweep-equivalents against
  // 806 sweeps without them (docs/performance.md, "cdbcm-fc2d's defaults"). The library's
  // delassus_nlgs_options keeps 0, plain Gauss-Seidel, the reference.
  static cdbcm::solver::delassus_nlgs_options focused_by_default() {
    cdbcm::solver::delassus_nlgs_options o;
    o.focus_sweeps = 100;
    return o;
  }
  cdbcm::solver::delassus_nlgs_options options = focused_by_default();
  // Storage order by default, as Siconos' NSGS: on one recorded problem there is no drift of
  // directional bias over time steps to break, and the shuffled order costs sweeps (1068 against 806
  // on the 2020-contact file) and time (docs/performance.md, "Sweep orders").
  std::string sweep = "forward";
  std::uint32_t sweep_block = cdbcm::solver::sweep::block_shuffled::default_block;
  std::filesystem::path solution_out;
  std::filesystem::path start_dir;
  std::vector<std::filesystem::path> files;
};

// Fills `a` from the command line; returns the exit status when the program must stop (--help,
// --version, a mistake: status 2).
std::optional<int> parse_arguments(int argc, char** argv, arguments& a) {
  namespace cli = cdbcm::cli;
  CLI::App app{
      "Solves each FC2D problem (u = W r + q with Signorini + Coulomb per contact) by nonlinear\n"
      "Gauss-Seidel and prints one row per file: name, contacts, iterations (sweeps), natural-map\n"
      "error and seconds spent in the solver alone (building the solver for the problem read, its\n"
      "sweeps and error checks; reading the file and starting the process are not counted).",
      "cdbcm-fc2d"};
  cli::setup(app);
  app.footer(
      "Exit status: 0 if every file was read and solved to the tolerance, 1 otherwise, 2 on bad usage.\n");
  app.add_option("--tolerance", a.options.tolerance, "natural-map error to reach, relative to |q|")
      ->check(cli::non_negative);
  app.add_option("--max-iterations", a.options.max_iterations, "sweep cap (sweeps)")
      ->check(CLI::Range(0, 1'000'000'000));
  app.add_option("--check-every", a.options.check_every, "sweeps between two error evaluations")
      ->check(CLI::Range(1, 1'000'000'000));
  app.add_option("--refresh-every", a.options.refresh_every,
                 "incremental update: most sweeps between two recomputations of u = W r + q")
      ->check(CLI::Range(1, 1'000'000'000));
  app.add_option("--relaxation", a.options.relaxation, "over/under-relaxation omega, in (0, 2)")
      ->check(cli::open_interval(0, 2));
  app.add_option("--sweep", a.sweep, "contact order in each sweep (the random ones: fixed seed)")
      ->type_name("shuffled|forward|alternating|block_shuffled|shuffled_per_step")
      ->check(CLI::IsMember({"shuffled", "forward", "alternating", "block_shuffled", "shuffled_per_step"}));
  app.add_option(
         "--focus-sweeps", a.options.focus_sweeps,
         "after every fifth sweep, at most this many passes over the contacts that carry the residual "
         "and their neighbours (0: sweeps only, plain Gauss-Seidel; docs/theory.md, \"Focused passes\"; "
         "--update rows implies 0 unless this is given)")
      ->check(CLI::Range(0, 1'000'000));
  app.add_option(
         "--focus-threshold", a.options.focus_threshold,
         "the passes take the contacts whose local natural-map error squared is at least this fraction "
         "of the largest, in (0, 1]")
      ->check(CLI::Range(1e-12, 1.0));
  app.add_option("--focus-relaxation", a.options.focus_relaxation,
                 "over-relaxation of the focused passes, R <- w R* + (1 - w) R_old, in (0, 2)")
      ->check(cli::open_interval(0, 2));
  app.add_option("--sweep-block", a.sweep_block, "contacts per block of --sweep block_shuffled")
      ->check(CLI::Range(1, 1'000'000'000));
  std::string update =
      a.options.update == cdbcm::solver::velocity_update::row_recompute ? "rows" : "incremental";
  app.add_option("--update", update, "rows: b_c from block row c; incremental: keep u = W r + q up to date")
      ->type_name("rows|incremental")
      ->check(CLI::IsMember({"rows", "incremental"}));
  // --output-dir is the name every other program gives its output folder.
  app.add_option("--solution-out,--output-dir", a.solution_out,
                 "write DIR/<name>.r.txt: 2 nc impulses, normal then tangent per contact")
      ->type_name("DIR");
  app.add_option("--start", a.start_dir,
                 "start each FILE from DIR/<name>.start.txt (2 nc impulses, normal then tangent per contact, "
                 "as --solution-out writes them and cdbcm_mill_steps export.fc2d) instead of r = 0")
      ->type_name("DIR");
  app.add_option("FILE", a.files, "FC2D problem files (Siconos' test-suite format)")
      ->default_str("")
      ->type_name("");
  if (const auto status = cli::parse(app, argc, argv)) return status;
  // Checked here, not by CLI11's required(): CLI11 reports a missing positional before an unknown
  // option, so `cdbcm-fc2d --tolerence 1e-6` would say "FILE is required", not name the typo.
  if (a.files.empty()) {
    std::cerr << "cdbcm-fc2d: FILE: no input file\nRun with --help for more information.\n";
    return cli::exit_bad_input;
  }
  a.options.update = update == "rows" ? cdbcm::solver::velocity_update::row_recompute
                                      : cdbcm::solver::velocity_update::incremental;
  // The passes need the incremental update: asking for the row update alone means plain sweeps;
  // asking for both is refused below, by name.
  if (update == "rows" && app.count("--focus-sweeps") == 0) a.options.focus_sweeps = 0;
  try {
    a.options.validate();
  } catch (const cdbcm::input_error& e) {
    std::cerr << "cdbcm-fc2d: " << e.what() << "\nRun with --help for more information.\n";
    return cli::exit_bad_input;
  }
  return std::nullopt;
}

cdbcm::solver::delassus_nlgs_result solve(const cdbcm::solver::delassus_problem& p, const arguments& a,
                                          const std::vector<cdbcm::laws::impulse2>& start) {
  using namespace cdbcm::solver;
  return solve_delassus_nlgs(
      p, a.options, sweep::selectable(sweep::parse_sweep_kind(a.sweep, "--sweep"), a.sweep_block), start);
}

// The impulses of --start for a problem of nc contacts: 2 nc numbers, normal then tangent per
// contact. Throws input_error naming the file for a missing file, a bad number or a wrong count.
std::vector<cdbcm::laws::impulse2> read_start(const std::filesystem::path& path, std::size_t nc) {
  std::ifstream f(path);
  if (!f) throw cdbcm::input_error(path.string(), "cannot open the starting impulses (--start)");
  std::vector<double> v;
  std::string token;
  while (f >> token) {
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || !std::isfinite(x))
      throw cdbcm::input_error(
          path.string(), "value " + std::to_string(v.size()) + " is not a finite number: '" + token + "'");
    v.push_back(x);
  }
  if (v.size() != 2 * nc)
    throw cdbcm::input_error(
        path.string(),
        "has " + std::to_string(v.size()) + " values, the problem needs 2 nc = " + std::to_string(2 * nc));
  std::vector<cdbcm::laws::impulse2> r(nc);
  for (std::size_t c = 0; c < nc; ++c) r[c] = {v[2 * c + 1], v[2 * c]};
  return r;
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
  arguments a;
  if (const auto status = parse_arguments(argc, argv, a)) return *status;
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
      std::vector<cdbcm::laws::impulse2> warm_start;
      if (!a.start_dir.empty())
        warm_start = read_start(a.start_dir / (problem.name + ".start.txt"), problem.problem.contacts());
      // Timed around the solver's construction too (its buffers and the column-major copy of
      // W), not only solve(): that is what a caller pays to go from a read problem to impulses.
      const auto start = std::chrono::steady_clock::now();
      const auto result = solve(problem.problem, a, warm_start);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("%-42s %8zu %10d %12.3e %12.9f%s", problem.name.c_str(), problem.problem.contacts(),
                  result.iterations, result.error, seconds, result.converged ? "" : "  NOT CONVERGED");
      if (a.options.focus_sweeps > 0)
        std::printf("  focused passes: %llu visits, %.1f sweep-equivalents in all",
                    static_cast<unsigned long long>(result.focus_visits),
                    result.iterations +
                        static_cast<double>(result.focus_visits) /
                            static_cast<double>(std::max<std::size_t>(1, problem.problem.contacts())));
      std::printf("\n");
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

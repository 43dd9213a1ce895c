// 03_crush_one_particle: diametral compression of one Bonded Cell Method particle (a pentagon, or a
// 32-gon standing for a disk) between two flat platens closing at a constant speed, or (--loading
// force) under a guided upper platen pushed by a ramping load (scenarios/cdbcm_scenarios/crushing.hpp;
// physics.md validation case 14). The strength is the largest platen force before the particle
// first splits in two or more fragments. Outputs in
// --output-dir (see README.md for the columns):
//   force_curve.csv  platen forces against time and approach, broken bonded points
//   fragments.csv    the fragments at the end
//   cells.csv        the final cell polygons, one row per vertex, with their fragment
//   summary.json     the strength and the run's counts
//   strengths.csv    with --seeds N: one row per seed, and summary.json gets the statistics
// With --seeds N the detailed files are those of the first seed (--seed).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/io/atomic_file.hpp"
#include "cdbcm/io/progress_bar.hpp"
#include "cdbcm_scenarios/crushing.hpp"
#include "common/cli.hpp"

namespace {

[[noreturn]] void bad_option(const std::string& option, const std::string& why) {
  std::fprintf(stderr, "03_crush_one_particle: %s: %s\nRun with --help for more information.\n",
               option.c_str(), why.c_str());
  std::exit(cdbcm::cli::exit_bad_input);
}

struct options {
  cdbcm::scenarios::crushing_spec spec;
  long long seeds = 1;
  std::filesystem::path output_dir = "crush_out";
  bool quiet = false;
};

// Fills `o` from the command line; returns the exit status when the program must stop (--help,
// --version: 0; a mistake: 2).
std::optional<int> parse(int argc, char** argv, options& o) {
  namespace cli = cdbcm::cli;
  auto& s = o.spec;
  CLI::App app{
      "Diametral compression of one Bonded Cell Method particle between two flat platens closing at a\n"
      "constant speed or pushed by a ramping load; the strength is the largest platen force before it\n"
      "first splits (README.md).",
      "03_crush_one_particle"};
  cli::setup(app);
  app.add_option("--sides", s.sides, "sides of the particle: 5 (pentagon) or 32 (a disk); any N in [3, 1000]")
      ->type_name("N")
      ->check(CLI::Range(3, 1000));
  app.add_option("--diameter", s.diameter, "circumscribed diameter (m)")
      ->type_name("D")
      ->check(cli::positive);
  app.add_option("--d-cell", s.d_cell, "mean cell size (m)")->type_name("L")->check(cli::positive);
  app.add_option("--alpha", s.alpha, "cell-shape parameter, in [0, 1]")
      ->type_name("A")
      ->check(cli::interval(0, 1));
  app.add_option("--c-n", s.c_n, "tensile threshold between cells (Pa)")
      ->type_name("C")
      ->check(cli::positive);
  app.add_option("--mu", s.mu, "friction between cells")->type_name("MU")->check(cli::non_negative);
  app.add_option("--platen-mu", s.platen_mu, "friction of the platens (0: frictionless; docs/validation.md)")
      ->type_name("MU")
      ->check(cli::non_negative);
  std::string envelope = "mohr_coulomb";
  app.add_option(
         "--envelope", envelope,
         "shear envelope of bonded points: mohr_coulomb (C_t l + mu P), shifted_cone (beta (P + C_n l)) "
         "or box (C_t l)")
      ->type_name("NAME")
      ->check(CLI::IsMember({"mohr_coulomb", "shifted_cone", "box"}));
  app.add_option("--speed", s.platen_speed, "approach speed of the platens together (m/s)")
      ->type_name("V")
      ->check(cli::positive);
  std::string loading = "speed";
  app.add_option("--loading", loading,
                 "speed: both platens close at --speed (the BCM papers' test); force: the upper platen is a "
                 "guided plate pushed by a load ramping by --load-step C_n D per step (README.md)")
      ->type_name("MODE")
      ->check(CLI::IsMember({"speed", "force"}));
  app.add_option("--load-step", s.load_step, "force loading: load increase per step, in units of C_n D")
      ->type_name("X")
      ->check(cli::positive);
  app.add_option("--max-load", s.max_load,
                 "force loading: load (units of C_n D) that ends a test that never split")
      ->type_name("X")
      ->check(cli::positive);
  app.add_option("--platen-mass-ratio", s.platen_mass_ratio,
                 "force loading: mass of the upper platen over the particle's")
      ->type_name("X")
      ->check(cli::positive);
  app.add_option("--time-step", s.time_step, "time step (s)")->type_name("H")->check(cli::positive);
  app.add_option("--tolerance", s.tolerance, "NLGS tolerance")->type_name("TOL")->check(cli::positive);
  app.add_option("--max-iterations", s.max_iterations, "NLGS sweeps per step at most")
      ->type_name("N")
      ->check(CLI::Range(1, 1000000000));
  std::string fragments = "cells";
  app.add_option(
         "--fragments", fragments,
         "cells: every cell swept (the reference); rigid: an intact fragment solved as one rigid body, "
         "its bonds checked exactly (docs/theory.md)")
      ->type_name("MODE")
      ->check(CLI::IsMember({"cells", "rigid"}));
  std::string release = "region";
  app.add_option(
         "--release", release,
         "with --fragments rigid, where a check fails: region (the cells around the failing points leave "
         "the fragment, the rest stays rigid) or fragment (the whole fragment unlocks)")
      ->type_name("MODE")
      ->check(CLI::IsMember({"region", "fragment"}));
  cli::add_seed(app, s.seed)->description("tessellation seed (the first one with --seeds)");
  app.add_option("--seeds", o.seeds, "run seeds S .. S+N-1 and write strengths.csv")
      ->type_name("N")
      ->check(CLI::Range(1, 100000));
  cli::add_output_dir(app, o.output_dir);
  app.add_flag("--quiet", o.quiet, "no progress bar");
  if (const auto status = cli::parse(app, argc, argv)) return status;
  s.envelope = envelope == "shifted_cone" ? cdbcm::laws::cohesive_envelope::shifted_cone
               : envelope == "box"        ? cdbcm::laws::cohesive_envelope::box
                                          : cdbcm::laws::cohesive_envelope::mohr_coulomb;
  s.fragments =
      fragments == "rigid" ? cdbcm::solver::fragment_mode::rigid : cdbcm::solver::fragment_mode::cells;
  s.release_region = release == "region";
  s.loading = loading == "force" ? cdbcm::scenarios::crushing_loading::force
                                 : cdbcm::scenarios::crushing_loading::speed;
  if (o.output_dir.empty()) bad_option("--output-dir", "must not be empty");
  if (s.d_cell >= s.diameter)
    bad_option("--d-cell", "must be smaller than --diameter (" + cdbcm::detail::format_value(s.diameter) +
                               "), got " + cdbcm::detail::format_value(s.d_cell));
  return std::nullopt;
}

struct strength_row {
  std::uint64_t seed = 0;
  std::uint32_t cells = 0, bonds = 0, fragments = 0;
  double peak_force = 0, strength = 0, approach_at_peak = 0, approach_at_split = -1, load_at_split = -1;
  std::uint64_t steps = 0, unconverged_steps = 0;
  double seconds = 0;  // wall time of the test
};

struct statistics {
  double mean = 0, cv = 0, median = 0, min = 0, max = 0;
  double weibull_modulus = std::numeric_limits<double>::quiet_NaN();
  double weibull_scale = std::numeric_limits<double>::quiet_NaN();
};

// Mean, coefficient of variation (sample standard deviation / mean) and the Weibull fit: with the
// strengths sorted, P_i = (i - 0.5) / N, a least-squares line ln(-ln(1 - P)) = m ln F - m ln F0.
// tools/plot_crushing.py uses the same estimator.
statistics stats_of(std::vector<double> x) {
  statistics st;
  const double n = static_cast<double>(x.size());
  if (x.empty()) return st;
  std::sort(x.begin(), x.end());
  double sum = 0;
  for (const double v : x) sum += v;
  st.mean = sum / n;
  double var = 0;
  for (const double v : x) var += (v - st.mean) * (v - st.mean);
  st.cv = x.size() > 1 && st.mean != 0 ? std::sqrt(var / (n - 1)) / st.mean : 0;
  const std::size_t half = x.size() / 2;
  st.median = x.size() % 2 ? x[half] : 0.5 * (x[half - 1] + x[half]);
  st.min = x.front();
  st.max = x.back();
  if (x.size() >= 3 && x.front() > 0) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double p = (static_cast<double>(i) + 0.5) / n;
      const double lx = std::log(x[i]), ly = std::log(-std::log(1 - p));
      sx += lx;
      sy += ly;
      sxx += lx * lx;
      sxy += lx * ly;
    }
    const double den = n * sxx - sx * sx;
    if (den > 0) {
      st.weibull_modulus = (n * sxy - sx * sy) / den;
      const double intercept = (sy - st.weibull_modulus * sx) / n;
      st.weibull_scale = std::exp(-intercept / st.weibull_modulus);
    }
  }
  return st;
}

// A JSON number (null for NaN and infinities, which JSON lacks).
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void write_details(const std::filesystem::path& dir, const cdbcm::scenarios::crushing_result& r) {
  using cdbcm::io::write_file_atomically;
  write_file_atomically(dir / "force_curve.csv", [&](std::ostream& out) {
    out.precision(10);
    out << "time_s,approach_m,force_N_per_m,force_lower,force_upper,broken_points,load_N_per_m,locked_cells,"
           "sweeps\n";
    for (const auto& s : r.curve)
      out << s.time << ',' << s.approach << ',' << s.force << ',' << s.force_lower << ',' << s.force_upper
          << ',' << s.broken_points << ',' << s.load << ',' << s.locked_cells << ',' << s.sweeps << '\n';
  });
  write_file_atomically(dir / "fragments.csv", [&](std::ostream& out) {
    out.precision(10);
    out << "fragment,cells,area_m2,size_m,free_perimeter_m\n";
    for (const auto& f : r.fragments)
      out << f.representative << ',' << f.cell_count << ',' << f.area << ',' << f.size << ','
          << f.free_perimeter << '\n';
  });
  write_file_atomically(dir / "cells.csv", [&](std::ostream& out) {
    out.precision(10);
    out << "cell,fragment,vertex,x_m,y_m\n";
    for (std::size_t c = 0; c < r.final_cells.size(); ++c) {
      std::size_t k = 0;
      for (const auto& v : r.final_cells[c])
        out << c << ',' << r.cell_fragment[c] << ',' << k++ << ',' << v.x() << ',' << v.y() << '\n';
    }
  });
}

const char* envelope_name(cdbcm::laws::cohesive_envelope e) {
  switch (e) {
    case cdbcm::laws::cohesive_envelope::shifted_cone:
      return "shifted_cone";
    case cdbcm::laws::cohesive_envelope::box:
      return "box";
    default:
      return "mohr_coulomb";
  }
}

std::string spec_json(const cdbcm::scenarios::crushing_spec& s) {
  std::string j = "  \"spec\": {\n";
  j += "    \"sides\": " + std::to_string(s.sides) + ",\n";
  j += "    \"diameter_m\": " + num(s.diameter) + ",\n";
  j += "    \"d_cell_m\": " + num(s.d_cell) + ",\n";
  j += "    \"alpha\": " + num(s.alpha) + ",\n";
  j += "    \"c_n_Pa\": " + num(s.c_n) + ",\n";
  j += "    \"beta\": " + num(s.beta) + ",\n";
  j += "    \"epsilon_m\": " + num(s.epsilon) + ",\n";
  j += "    \"mu\": " + num(s.mu) + ",\n";
  j += "    \"platen_mu\": " + num(s.platen_mu) + ",\n";
  j += "    \"envelope\": \"" + std::string(envelope_name(s.envelope)) + "\",\n";
  const bool by_force = s.loading == cdbcm::scenarios::crushing_loading::force;
  j += "    \"loading\": \"" + std::string(by_force ? "force" : "speed") + "\",\n";
  j += "    \"platen_speed_m_per_s\": " + (by_force ? std::string("null") : num(s.platen_speed)) + ",\n";
  j += "    \"load_step_CnD\": " + (by_force ? num(s.load_step) : std::string("null")) + ",\n";
  j += "    \"max_load_CnD\": " + (by_force ? num(s.max_load) : std::string("null")) + ",\n";
  j += "    \"platen_mass_ratio\": " + (by_force ? num(s.platen_mass_ratio) : std::string("null")) + ",\n";
  j += "    \"time_step_s\": " + num(s.time_step) + ",\n";
  j += "    \"tolerance\": " + num(s.tolerance) + ",\n";
  j += "    \"max_iterations\": " + std::to_string(s.max_iterations) + ",\n";
  j += "    \"after_split_fraction_of_D\": " + num(s.after_split) + ",\n";
  j += "    \"seed\": " + std::to_string(s.seed) + "\n  }";
  return j;
}

std::string run_json(const cdbcm::scenarios::crushing_spec& s, const cdbcm::scenarios::crushing_result& r) {
  std::string j = "  \"first_seed\": {\n";
  j += "    \"seed\": " + std::to_string(s.seed) + ",\n";
  j += "    \"peak_force_N_per_m\": " + num(r.peak_force) + ",\n";
  j += "    \"F_over_CnD\": " + num(r.peak_force / (s.c_n * s.diameter)) + ",\n";
  j += "    \"sigma_c_Pa\": " + num(r.peak_force / s.diameter) + ",\n";
  j += "    \"approach_at_peak_m\": " + num(r.approach_at_peak) + ",\n";
  j += "    \"approach_at_peak_over_D\": " + num(r.approach_at_peak / s.diameter) + ",\n";
  j += "    \"approach_at_split_m\": " + (r.approach_at_split >= 0 ? num(r.approach_at_split) : "null") +
       ",\n";
  j += "    \"split\": " + std::string(r.approach_at_split >= 0 ? "true" : "false") + ",\n";
  j += "    \"load_at_split_over_CnD\": " +
       (r.load_at_split >= 0 ? num(r.load_at_split / (s.c_n * s.diameter)) : std::string("null")) + ",\n";
  j += "    \"cells\": " + std::to_string(r.cells) + ",\n";
  j += "    \"bonds\": " + std::to_string(r.bonds) + ",\n";
  j += "    \"fragments\": " + std::to_string(r.fragments.size()) + ",\n";
  j += "    \"mean_damage\": " + num(r.measures.mean_damage) + ",\n";
  j += "    \"area_relative_change\": " + num((r.final_area - r.initial_area) / r.initial_area) + ",\n";
  j += "    \"steps\": " + std::to_string(r.steps) + ",\n";
  j += "    \"unconverged_steps\": " + std::to_string(r.unconverged_steps) + "\n  }";
  return j;
}

// strengths.csv: one row per seed, rewritten atomically after every seed, so that a long series
// that is stopped keeps the seeds it finished.
void write_strengths(const std::filesystem::path& dir, const std::vector<strength_row>& rows) {
  cdbcm::io::write_file_atomically(dir / "strengths.csv", [&](std::ostream& out) {
    out.precision(10);
    out << "seed,cells,peak_force,F_over_CnD,bonds,fragments,approach_at_peak_m,approach_at_split_m,"
           "steps,unconverged_steps,load_at_split_N_per_m,seconds\n";
    for (const auto& row : rows)
      out << row.seed << ',' << row.cells << ',' << row.peak_force << ',' << row.strength << ',' << row.bonds
          << ',' << row.fragments << ',' << row.approach_at_peak << ',' << row.approach_at_split << ','
          << row.steps << ',' << row.unconverged_steps << ',' << row.load_at_split << ',' << row.seconds
          << '\n';
  });
}

}  // namespace

int main(int argc, char** argv) {
  options o;
  if (const auto status = parse(argc, argv, o)) return *status;
  try {
    std::filesystem::create_directories(o.output_dir);
  } catch (const std::exception& e) {
    bad_option("--output-dir", std::string("cannot create the directory: ") + e.what());
  }
  std::filesystem::remove(o.output_dir / "strengths.csv");  // never left over from an earlier run

  try {
    cdbcm::io::progress_bar bar;
    std::vector<strength_row> rows;
    cdbcm::scenarios::crushing_result first;
    std::uint64_t total_steps = 0, total_unconverged = 0;
    for (long long k = 0; k < o.seeds; ++k) {
      cdbcm::scenarios::crushing_spec s = o.spec;
      s.seed = o.spec.seed + static_cast<std::uint64_t>(k);
      const double end_approach = s.max_approach * s.diameter;
      std::uint64_t step = 0;
      const auto on_step = [&](const cdbcm::scenarios::crushing_sample& sample) {
        if (o.quiet || (++step % 200) != 0) return;
        // The run ends at max_approach at the latest (usually much earlier, after the split).
        const double within = std::min(1.0, sample.approach / end_approach);
        char status[160];
        std::snprintf(status, sizeof status, "seed %llu (%lld/%lld)  approach/D %.4f  F %.4g N/m",
                      static_cast<unsigned long long>(s.seed), k + 1, o.seeds, sample.approach / s.diameter,
                      sample.force);
        bar.update((static_cast<double>(k) + within) / static_cast<double>(o.seeds), status);
      };
      const auto started = std::chrono::steady_clock::now();
      cdbcm::scenarios::crushing_result r = cdbcm::scenarios::run_crushing(s, on_step);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      strength_row row;
      row.seed = s.seed;
      row.cells = r.cells;
      row.bonds = r.bonds;
      row.fragments = static_cast<std::uint32_t>(r.fragments.size());
      row.peak_force = r.peak_force;
      row.strength = r.peak_force / (s.c_n * s.diameter);
      row.approach_at_peak = r.approach_at_peak;
      row.approach_at_split = r.approach_at_split;
      row.load_at_split = r.load_at_split;
      row.seconds = seconds;
      row.steps = r.steps;
      row.unconverged_steps = r.unconverged_steps;
      total_steps += r.steps;
      total_unconverged += r.unconverged_steps;
      rows.push_back(row);
      if (o.seeds > 1) write_strengths(o.output_dir, rows);
      if (k == 0) {
        write_details(o.output_dir, r);
        first = std::move(r);
      }
    }
    if (!o.quiet) bar.finish("done");

    std::vector<double> strengths, peaks;
    for (const auto& row : rows) {
      strengths.push_back(row.strength);
      peaks.push_back(row.peak_force);
    }
    const statistics st = stats_of(strengths), sp = stats_of(peaks);
    const auto unsplit = std::count_if(rows.begin(), rows.end(),
                                       [](const strength_row& r) { return r.approach_at_split < 0; });

    std::string j = "{\n  \"program\": \"03_crush_one_particle\",\n";
    j += spec_json(o.spec) + ",\n";
    j += run_json(o.spec, first);
    if (o.seeds > 1) {
      double cells = 0;
      for (const auto& row : rows) cells += row.cells;
      j += ",\n  \"seeds\": {\n";
      j += "    \"count\": " + std::to_string(o.seeds) + ",\n";
      j += "    \"never_split\": " + std::to_string(unsplit) + ",\n";
      j += "    \"mean_cells\": " + num(cells / static_cast<double>(rows.size())) + ",\n";
      j += "    \"mean_peak_force_N_per_m\": " + num(sp.mean) + ",\n";
      j += "    \"mean_F_over_CnD\": " + num(st.mean) + ",\n";
      j += "    \"cv_F_over_CnD\": " + num(st.cv) + ",\n";
      j += "    \"median_F_over_CnD\": " + num(st.median) + ",\n";
      j += "    \"min_F_over_CnD\": " + num(st.min) + ",\n";
      j += "    \"max_F_over_CnD\": " + num(st.max) + ",\n";
      j += "    \"weibull_modulus\": " + num(st.weibull_modulus) + ",\n";
      j += "    \"weibull_scale_F_over_CnD\": " + num(st.weibull_scale) + ",\n";
      j += "    \"steps\": " + std::to_string(total_steps) + ",\n";
      j += "    \"unconverged_steps\": " + std::to_string(total_unconverged) + "\n  }";
    }
    j += "\n}\n";
    cdbcm::io::write_file_atomically(o.output_dir / "summary.json", j);

    const auto& s = o.spec;
    char loading_text[96];
    if (s.loading == cdbcm::scenarios::crushing_loading::force)
      std::snprintf(loading_text, sizeof loading_text, "load +%g C_n D per step", s.load_step);
    else
      std::snprintf(loading_text, sizeof loading_text, "%g m/s", s.platen_speed);
    std::printf(
        "%d-gon D = %g m, d_cell = %g m, alpha = %g, C_n = %g Pa, mu = %g, platen mu = %g, %s envelope, "
        "%s, h = %g s\n",
        s.sides, s.diameter, s.d_cell, s.alpha, s.c_n, s.mu, s.platen_mu, envelope_name(s.envelope),
        loading_text, s.time_step);
    std::printf("seed %llu: %u cells, %u bonds, peak %.6g N/m, F/(C_n D) = %.4f, approach/D at peak %.5f, ",
                static_cast<unsigned long long>(s.seed), first.cells, first.bonds, first.peak_force,
                first.peak_force / (s.c_n * s.diameter), first.approach_at_peak / s.diameter);
    if (first.approach_at_split >= 0)
      std::printf("at split %.5f, %zu fragments\n", first.approach_at_split / s.diameter,
                  first.fragments.size());
    else
      std::printf("never split, %zu fragments\n", first.fragments.size());
    if (o.seeds > 1) {
      std::printf(
          "%lld seeds: F/(C_n D) mean %.4f, CV %.3f, median %.4f, min %.4f, max %.4f, Weibull modulus %.2f; "
          "mean peak %.6g N/m; %lld never split\n",
          o.seeds, st.mean, st.cv, st.median, st.min, st.max, st.weibull_modulus, sp.mean,
          static_cast<long long>(unsplit));
    }
    std::printf("steps %llu, unconverged %llu, %.1f s of wall time; outputs in %s\n",
                static_cast<unsigned long long>(total_steps),
                static_cast<unsigned long long>(total_unconverged), bar.elapsed_seconds(),
                o.output_dir.c_str());
  } catch (const cdbcm::input_error& e) {
    std::fprintf(stderr, "03_crush_one_particle: invalid input: %s\n", e.what());
    return cdbcm::cli::exit_bad_input;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "03_crush_one_particle: %s\n", e.what());
    return 1;
  }
}

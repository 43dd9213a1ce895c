// 05_custom_law: a contact law written outside the library, `softening_bond`, plugged into the
// simulator through a config struct and run on the single-particle crushing test next to the
// default law (laws::bonded_cell). docs/howto/write-a-contact-law.md builds it step by step; the
// code between the "tutorial:" markers is quoted there verbatim.
//
// softening_bond is bonded_cell with linear softening: an intact point is rigid until its
// thresholds are reached, then flows plastically while its strength falls linearly with the
// plastic displacement |Delta| from C_n l_a (|Delta| = 0) to 0 at |Delta| = epsilon_soft, where it
// breaks and becomes a Signorini-Coulomb point. Outputs in --output-dir:
//   force_curve_default.csv, force_curve_softening.csv  platen force against approach (first seed)
//   strengths.csv  one row per seed: strength F/(C_n D), approach at split and work to split per law
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/io/atomic_file.hpp"
#include "cdbcm/laws/cohesive_local_solver.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/laws/signorini_coulomb.hpp"
#include "cdbcm_scenarios/crushing.hpp"
#include "common/cli.hpp"

// tutorial: law-begin
/// Bonded Cell Method law with linear softening. Per point, with l_a = l / 2 its share of the
/// interface length, h the time step and |Delta| = sqrt(max(Delta_n, 0)^2 + Delta_t^2):
///   s = 1 - |Delta| / epsilon_soft                               remaining strength fraction
///   N_c = s C_n l_a h,  T_c = beta N_c                            impulse thresholds
///   while yielding, Delta += h [(1 - theta) u- + theta u+]       plastic relative displacement
///   break when |Delta| >= epsilon_soft
struct softening_bond {
  static constexpr std::string_view name = "softening_bond";  // (2)

  struct point_state {    // (3): trivially copyable, stored per contact point
    bool bonded = false;  ///< intact cohesive point
    double length = 0;    ///< l_a, interface length carried (m)
    double delta_t = 0;   ///< plastic tangential displacement (m)
    double delta_n = 0;   ///< plastic normal opening (m)
    cdbcm::laws::signorini_coulomb::point_state friction;  ///< after breaking
  };

  // (1): public parameters with units, checked by validate()
  double c_n = 1e6;            ///< initial tensile stress threshold C_n (Pa), >= 0
  double beta = 1.0;           ///< C_t / C_n, >= 0
  double epsilon_soft = 5e-6;  ///< plastic displacement at which the strength reaches 0 (m), > 0
  double mu = 0.4;             ///< friction in the Mohr-Coulomb envelope of intact points, >= 0
  cdbcm::laws::cohesive_envelope envelope = cdbcm::laws::cohesive_envelope::mohr_coulomb;
  double drift_correction = 0.2;              ///< fraction of the excess drift corrected per step, in [0, 1]
  double drift_band = 1e-7;                   ///< drift left alone (m), >= 0 (bonded_cell: 0.1 epsilon)
  cdbcm::laws::signorini_coulomb friction{};  ///< law of broken and never-bonded points
  // tutorial: law-end

  // tutorial: factories-begin
  /// (7) A point found by the narrow phase: never bonded, frictional.
  point_state make_point_state(cdbcm::laws::pair_kind kind) const {
    point_state s;
    s.friction = friction.make_point_state(kind);
    return s;
  }

  /// (B1) One end of an intact interface of length `interface_length` (m): it carries half.
  point_state make_bond_point(double interface_length) const {
    point_state s = make_point_state(cdbcm::laws::pair_kind::between_bodies);
    s.bonded = true;
    s.length = 0.5 * interface_length;
    return s;
  }

  /// (B2) and (B4)
  static bool is_bonded(const point_state& s) { return s.bonded; }
  static cdbcm::laws::velocity2 plastic_displacement(const point_state& s) { return {s.delta_t, s.delta_n}; }
  // tutorial: factories-end

  // tutorial: strength-begin
  /// |Delta|, the plastic displacement that softens and breaks the point (m).
  static double damage_measure(const point_state& s) {
    const double opening = std::max(s.delta_n, 0.0);
    return std::sqrt(opening * opening + s.delta_t * s.delta_t);
  }

  /// The remaining strength fraction s in [0, 1].
  double remaining(const point_state& s) const {
    return std::max(0.0, 1.0 - damage_measure(s) / epsilon_soft);
  }
  // tutorial: strength-end

  // tutorial: solve-begin
  /// (4) Intact points always take part; broken ones as the frictional law says.
  bool is_active(const cdbcm::laws::local_problem& p, const point_state& s) const {
    return s.bonded || friction.is_active(p, s.friction);
  }

  /// (5) The exact local solution with the current, softened thresholds.
  cdbcm::laws::local_solution solve_local(const cdbcm::laws::local_problem& p, const point_state& s) const {
    if (!s.bonded) return friction.solve_local(p, s.friction);
    const double n_c = remaining(s) * c_n * s.length * p.time_step;
    const cdbcm::laws::shear_envelope shear = cdbcm::laws::make_shear_envelope(envelope, n_c, beta * n_c, mu);
    // The drift of (B4) is corrected on positions after the step (B5, drift_to_project), as
    // bonded_cell does by default: a correction inside this solve would act as a load and make
    // the bond yield with nothing pulling on it.
    return cdbcm::laws::solve_cohesive_local(p.w_tt, p.w_tn, p.w_nn, p.b_t, p.b_n, n_c, shear);
  }

  /// (B5) The relative displacement (m) the simulator gives an intact sticking point after the step:
  /// for restitution_shift, the drift velocity of (B4), a fraction drift_correction of the drift
  /// beyond the dead band, closing it.
  cdbcm::laws::velocity2 drift_to_project(const cdbcm::laws::local_problem& p, const point_state& s) const {
    if (!s.bonded) return {0, 0};
    const auto correction = [&](double drift_velocity) {
      const double d = drift_velocity * p.theta_h;
      const double beyond = std::max(std::abs(d) - drift_band, 0.0);
      return -drift_correction * std::copysign(beyond, d);
    };
    return {correction(p.restitution_shift.t), correction(p.restitution_shift.n)};
  }
  // tutorial: solve-end

  // tutorial: advance-begin
  /// (B3) End-of-step update of an intact point; true if it broke in this step.
  bool advance(point_state& s, const cdbcm::laws::velocity2& u_minus, const cdbcm::laws::velocity2& u_plus,
               cdbcm::laws::contact_status status, double h, double theta) const {
    if (!s.bonded || status != cdbcm::laws::contact_status::yielding) return false;
    s.delta_t += h * ((1 - theta) * u_minus.t + theta * u_plus.t);
    s.delta_n += h * ((1 - theta) * u_minus.n + theta * u_plus.n);
    if (damage_measure(s) >= epsilon_soft) {
      s.bonded = false;
      return true;
    }
    return false;
  }
  // tutorial: advance-end

  // tutorial: validate-begin
  /// (6) Throws cdbcm::input_error naming the field.
  void validate() const {
    cdbcm::require_non_negative("contact_law.c_n", c_n);
    cdbcm::require_non_negative("contact_law.beta", beta);
    cdbcm::require_positive("contact_law.epsilon_soft", epsilon_soft);
    cdbcm::require_non_negative("contact_law.mu", mu);
    cdbcm::require_in_range("contact_law.drift_correction", drift_correction, 0.0, 1.0);
    cdbcm::require_non_negative("contact_law.drift_band", drift_band);
    friction.validate();
  }
};
// tutorial: validate-end

// tutorial: check-begin
static_assert(cdbcm::laws::ContactLaw<softening_bond>);
static_assert(cdbcm::laws::HasPointStateFactory<softening_bond>);
static_assert(cdbcm::laws::BondingLaw<softening_bond>);
static_assert(cdbcm::laws::HasDriftProjection<softening_bond>);
// tutorial: check-end

// tutorial: config-begin
struct softening_config : cdbcm::default_config {
  using contact_law = softening_bond;
};
static_assert(cdbcm::SimulatorConfig<softening_config>);
// tutorial: config-end

namespace {

// tutorial: make-law-begin
/// The law of the crushing test: the spec's thresholds and friction, as crushing_law(spec) sets
/// them for bonded_cell, and epsilon_soft = soft_factor epsilon.
softening_bond softening_law(const cdbcm::scenarios::crushing_spec& spec, double soft_factor) {
  softening_bond law;
  law.c_n = spec.c_n;
  law.beta = spec.beta;
  law.epsilon_soft = soft_factor * spec.epsilon;
  law.mu = spec.mu;
  law.envelope = spec.envelope;
  law.drift_band = 0.1 * spec.epsilon;
  law.friction.mu = spec.mu;
  law.friction.wall_mu = spec.platen_mu;
  return law;
}
// tutorial: make-law-end

struct options {
  long long seeds = 10;
  double soft_factor = 5;
  std::filesystem::path output_dir = "out/05_custom_law";
};

// Fills `o` from the command line; returns the exit status when the program must stop (--help,
// --version: 0; a mistake: 2).
std::optional<int> parse(int argc, char** argv, options& o) {
  namespace cli = cdbcm::cli;
  CLI::App app{
      "A contact law written outside the library (softening_bond) against bonded_cell on the crushing\n"
      "test of one pentagon, seed by seed. Writes the force curves and strengths in the output folder.",
      "05_custom_law"};
  cli::setup(app);
  app.add_option("--seeds", o.seeds, "seeds 1 .. N")->type_name("N")->check(CLI::Range(1, 10000));
  app.add_option("--soft-factor", o.soft_factor, "epsilon_soft = K epsilon (epsilon = 1e-6 m)")
      ->type_name("K")
      ->check(cli::positive);
  cli::add_output_dir(app, o.output_dir);
  if (const auto status = cli::parse(app, argc, argv)) return status;
  if (o.output_dir.empty()) {
    std::fprintf(stderr,
                 "05_custom_law: --output-dir: must not be empty\nRun with --help for more information.\n");
    return cli::exit_bad_input;
  }
  return std::nullopt;
}

/// What the comparison keeps of one run.
struct run_summary {
  double strength = 0;       ///< F_peak / (C_n D)
  double split_over_d = -1;  ///< approach at the first split / D, -1 if never
  double work_to_split = 0;  ///< platen work up to the split (or the end) (J/m)
  std::uint64_t unconverged = 0;
};

run_summary summarize(const cdbcm::scenarios::crushing_spec& spec,
                      const cdbcm::scenarios::crushing_result& r) {
  run_summary s;
  s.strength = r.peak_force / (spec.c_n * spec.diameter);
  s.split_over_d = r.approach_at_split >= 0 ? r.approach_at_split / spec.diameter : -1;
  const double end = r.approach_at_split >= 0 ? r.approach_at_split : 1e300;
  double previous = 0;
  for (const auto& sample : r.curve) {
    if (sample.approach > end) break;
    s.work_to_split += sample.force * (sample.approach - previous);
    previous = sample.approach;
  }
  s.unconverged = r.unconverged_steps;
  return s;
}

void write_curve(const std::filesystem::path& path, const cdbcm::scenarios::crushing_result& r) {
  cdbcm::io::write_file_atomically(path, [&](std::ostream& out) {
    out.precision(10);
    out << "approach_m,force_N_per_m,broken_points\n";
    for (const auto& s : r.curve) out << s.approach << ',' << s.force << ',' << s.broken_points << '\n';
  });
}

}  // namespace

int main(int argc, char** argv) {
  options o;
  if (const auto status = parse(argc, argv, o)) return *status;
  try {
    std::filesystem::create_directories(o.output_dir);
    cdbcm::scenarios::crushing_spec spec;  // pentagon, D = 2.5 mm, d_cell = 0.5 mm, the defaults
    struct row {
      std::uint64_t seed;
      run_summary dflt, soft;
    };
    std::vector<row> rows;
    for (long long k = 0; k < o.seeds; ++k) {
      spec.seed = 1 + static_cast<std::uint64_t>(k);
      // tutorial: run-begin
      const cdbcm::scenarios::crushing_result with_default = cdbcm::scenarios::run_crushing(spec);
      const cdbcm::scenarios::crushing_result with_softening =
          cdbcm::scenarios::run_crushing_with<softening_config>(spec, softening_law(spec, o.soft_factor));
      // tutorial: run-end
      if (k == 0) {
        write_curve(o.output_dir / "force_curve_default.csv", with_default);
        write_curve(o.output_dir / "force_curve_softening.csv", with_softening);
      }
      rows.push_back({spec.seed, summarize(spec, with_default), summarize(spec, with_softening)});
      const row& r = rows.back();
      std::printf(
          "seed %2llu: F/(C_n D) default %.4f softening %.4f | split at approach/D %.5f %.5f | "
          "work to split %.4g %.4g J/m\n",
          static_cast<unsigned long long>(r.seed), r.dflt.strength, r.soft.strength, r.dflt.split_over_d,
          r.soft.split_over_d, r.dflt.work_to_split, r.soft.work_to_split);
    }
    cdbcm::io::write_file_atomically(o.output_dir / "strengths.csv", [&](std::ostream& out) {
      out.precision(10);
      out << "# 05_custom_law: pentagon D = " << spec.diameter << " m, C_n = " << spec.c_n
          << " Pa, epsilon = " << spec.epsilon << " m, epsilon_soft = " << o.soft_factor << " epsilon\n";
      out << "seed,default_F_over_CnD,softening_F_over_CnD,default_split_over_D,softening_split_over_D,"
             "default_work_to_split_J_per_m,softening_work_to_split_J_per_m,default_unconverged_steps,"
             "softening_unconverged_steps\n";
      for (const row& r : rows)
        out << r.seed << ',' << r.dflt.strength << ',' << r.soft.strength << ',' << r.dflt.split_over_d << ','
            << r.soft.split_over_d << ',' << r.dflt.work_to_split << ',' << r.soft.work_to_split << ','
            << r.dflt.unconverged << ',' << r.soft.unconverged << '\n';
    });
    double sum_d = 0, sum_s = 0, work_d = 0, work_s = 0;
    for (const row& r : rows) {
      sum_d += r.dflt.strength;
      sum_s += r.soft.strength;
      work_d += r.dflt.work_to_split;
      work_s += r.soft.work_to_split;
    }
    const double n = static_cast<double>(rows.size());
    std::printf(
        "mean over %zu seeds: F/(C_n D) default %.4f softening %.4f; work to split %.4g %.4g J/m "
        "(ratio %.2f)\nwrote %s\n",
        rows.size(), sum_d / n, sum_s / n, work_d / n, work_s / n, work_s / work_d, o.output_dir.c_str());
  } catch (const cdbcm::input_error& e) {
    std::fprintf(stderr, "05_custom_law: invalid input: %s\n", e.what());
    return cdbcm::cli::exit_bad_input;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "05_custom_law: %s\n", e.what());
    return 1;
  }
}

// 06_custom_restitution: a restitution rule written outside the library, `impact_newton`
// (Newton's rule applied only to approaching points, u_n- < 0), against the shipped
// restitution::weighted_mean on a square dropped flat onto a plane. The apex heights of
// successive bounces fall by e_n^2, so the measured coefficient of bounce k is
// sqrt(apex_k / apex_(k-1)). docs/howto/write-a-restitution-rule.md quotes the code between the
// "tutorial:" markers.
// Outputs in --output-dir (default out/06_custom_restitution):
//   bounces.csv  rule, e_n, bounce, apex height, measured e of the single square
//   column.csv   rule, e_n, time, energy over the initial energy of the column of squares
// Usage: 06_custom_restitution [--output-dir DIR] (--help)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <vector>

#include "cdbcm/config.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/laws/local_problem.hpp"
#include "cdbcm/restitution/concepts.hpp"
#include "cdbcm/simulation.hpp"
#include "common/cli.hpp"

// tutorial: rule-begin
/// Newton's impact law on impact only: w = u+ + E u- with E = diag(e_t, e_n) for a point that
/// approaches at the start of the step (u_n- < 0), w = u+ for any other point.
struct impact_newton {
  static constexpr std::string_view name = "impact_newton";  // (2)

  double e_n = 0.0;  ///< normal restitution coefficient in [0, 1] (dimensionless)
  double e_t = 0.0;  ///< tangential restitution coefficient in [0, 1] (dimensionless)

  /// (3) The shift E u- (m/s).
  cdbcm::laws::velocity2 shift(const cdbcm::laws::velocity2& u_minus) const {
    if (!(u_minus.n < 0)) return {0, 0};
    return {e_t * u_minus.t, e_n * u_minus.n};
  }

  /// (4) Throws cdbcm::input_error naming the field.
  void validate() const {
    cdbcm::require_in_range("restitution.e_n", e_n, 0.0, 1.0);
    cdbcm::require_in_range("restitution.e_t", e_t, 0.0, 1.0);
  }
};

static_assert(cdbcm::restitution::RestitutionRule<impact_newton>);

struct impact_config : cdbcm::default_config {
  using restitution = impact_newton;
};
static_assert(cdbcm::SimulatorConfig<impact_config>);
// tutorial: rule-end

namespace {

// tutorial: drop-begin
/// Drops a square of side 1 cm flat from 5 cm onto a plane and returns the heights of the first
/// apexes of its lowest side (m).
template <class Config>
std::vector<double> apexes(const typename Config::restitution& rule) {
  cdbcm::simulation_parameters params;
  params.time_step = 1e-4;
  params.solver.tolerance = 1e-10;
  cdbcm::simulation<Config> sim(params, cdbcm::laws::signorini_coulomb{0.4}, rule);
  sim.add_plane(cdbcm::body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  const double side = 0.01, drop = 0.05, y = 0.5 * side + drop;
  sim.add_body(cdbcm::geometry::convex_polygon{{-side / 2, y - side / 2},
                                               {side / 2, y - side / 2},
                                               {side / 2, y + side / 2},
                                               {-side / 2, y + side / 2}},
               1000);
  std::vector<double> out{drop};
  double previous_vy = 0;
  for (int k = 0; k < 20000 && out.size() < 5; ++k) {
    sim.step();
    const double vy = sim.bodies().velocity(0).y();
    if (previous_vy > 0 && vy <= 0) out.push_back(sim.bodies().position(0).y() - 0.5 * side);
    previous_vy = vy;
  }
  return out;
}
// tutorial: drop-end

/// A column of `count` squares of side 1 cm, 1 mm apart, dropped from 5 cm: the contacts inside
/// the column are active while already separating (u_n- > 0), where the two rules differ.
/// Returns the largest and the final energy (kinetic + potential) over the initial one after 1 s,
/// and the number of active separating points with a compressive impulse (step_report) summed
/// over the steps. Appends the energy ratio every 10 steps to `csv` as rows "rule,e_n,time,ratio".
struct column_result {
  double most = 1, last = 1;
  long separating = 0;
};

template <class Config>
column_result column_energy(const typename Config::restitution& rule, int count, std::ofstream& csv) {
  cdbcm::simulation_parameters params;
  params.time_step = 1e-4;
  params.solver.tolerance = 1e-10;
  cdbcm::simulation<Config> sim(params, cdbcm::laws::signorini_coulomb{0.4}, rule);
  sim.add_plane(cdbcm::body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  const double side = 0.01;
  for (int k = 0; k < count; ++k) {
    const double y0 = 0.05 + k * (side + 0.001);
    sim.add_body(
        cdbcm::geometry::convex_polygon{
            {-side / 2, y0}, {side / 2, y0}, {side / 2, y0 + side}, {-side / 2, y0 + side}},
        1000);
  }
  const double e0 = sim.kinetic_energy() + sim.potential_energy();
  column_result out;
  for (int k = 0; k < 10000; ++k) {
    out.separating += sim.step().separating_points;
    const double ratio = (sim.kinetic_energy() + sim.potential_energy()) / e0;
    out.most = std::max(out.most, ratio);
    if (k % 10 == 9)
      csv << Config::restitution::name << ',' << rule.e_n << ',' << sim.time() << ',' << ratio << '\n';
  }
  out.last = (sim.kinetic_energy() + sim.potential_energy()) / e0;
  return out;
}

/// One row of the table, and one line of bounces.csv per bounce.
void print_row(const char* rule, double e_n, const std::vector<double>& h, std::ofstream& csv) {
  std::printf("%-14s %4.2f ", rule, e_n);
  for (std::size_t k = 1; k < 5; ++k) {
    if (k < h.size() && h[k - 1] > 0) {
      std::printf(" %7.4f", std::sqrt(h[k] / h[k - 1]));
      csv << rule << ',' << e_n << ',' << k << ',' << h[k] << ',' << std::sqrt(h[k] / h[k - 1]) << '\n';
    } else {
      std::printf(" %7s", "-");
    }
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "out/06_custom_restitution";
  CLI::App app{
      "A restitution rule written outside the library against the weighted-mean rule: a dropped square\nand "
      "a column of squares. Writes bounces.csv and column.csv in the output folder.",
      "06_custom_restitution"};
  cdbcm::cli::setup(app);
  cdbcm::cli::add_output_dir(app, out);
  if (const auto status = cdbcm::cli::parse(app, argc, argv)) return *status;
  std::filesystem::create_directories(out);
  std::ofstream bounces(out / "bounces.csv"), column(out / "column.csv");
  bounces.precision(9);
  column.precision(9);
  bounces << "rule,e_n,bounce,apex_m,measured_e\n";
  column << "rule,e_n,time,energy_ratio\n";
  std::printf(
      "square of side 0.01 m dropped from 0.05 m, h = 1e-4 s; measured e = sqrt(apex_k / apex_k-1)\n");
  std::printf("%-14s %4s  %7s %7s %7s %7s\n", "rule", "e_n", "bounce1", "bounce2", "bounce3", "bounce4");
  for (const double e : {0.3, 0.5, 0.8, 1.0}) {
    print_row("weighted_mean", e, apexes<cdbcm::default_config>(cdbcm::restitution::weighted_mean{e, 0}),
              bounces);
    print_row("impact_newton", e, apexes<impact_config>(impact_newton{e, 0}), bounces);
  }
  std::printf("\ncolumn of 4 squares, 1 mm apart, dropped from 0.05 m: energy / initial energy over 1 s\n");
  std::printf("%-14s %4s  %7s %7s %10s\n", "rule", "e_n", "max", "final", "separating");
  for (const double e : {0.5, 1.0}) {
    const auto w = column_energy<cdbcm::default_config>(cdbcm::restitution::weighted_mean{e, 0}, 4, column);
    std::printf("%-14s %4.2f  %7.4f %7.4f %10ld\n", "weighted_mean", e, w.most, w.last, w.separating);
    const auto i = column_energy<impact_config>(impact_newton{e, 0}, 4, column);
    std::printf("%-14s %4.2f  %7.4f %7.4f %10ld\n", "impact_newton", e, i.most, i.last, i.separating);
  }
  std::printf("\nwrote %s and %s\n", (out / "bounces.csv").c_str(), (out / "column.csv").c_str());
}

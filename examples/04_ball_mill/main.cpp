// 04_ball_mill: breakable pentagons ground by unbreakable balls in a rotating drum, written with
// the library directly (the full program with checkpoints, VTK and energy budgets is
// apps/cdbcm-mill, docs/mill.md). The steps of any mill study:
//   1. a mill::mill_config: start from a preset and change the fields the study is about;
//   2. mill::build_sample: place balls and pentagons, settle them, cut the pentagons into bonded
//      cells (a bcm::particle_set keeps track of parents, fragments and damage);
//   3. step the simulation, call particle_set::update after steps that broke bonds, and measure
//      the sample (specific surface S, mean fragment size <d>) against its initial state.
// Outputs in --output-dir (default out/04_ball_mill):
//   timeseries.csv  time, revolutions, S/S0, <d>/<d0> (number and area-weighted), fragments,
//                   broken points, mean damage, kinetic energy: 100 rows over the run
//   cells.csv       the final bodies, one row per polygon vertex, with the parent's damage
// Usage: 04_ball_mill --help
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "cdbcm/bcm/particle_set.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/mill/mill_config.hpp"
#include "cdbcm/mill/sample_builder.hpp"
#include "common/cli.hpp"

namespace {

namespace fs = std::filesystem;
using namespace cdbcm;

// The final state: every body as a polygon (world coordinates), balls apart from the cells, each
// cell with its parent particle, its fragment and the parent's damage (broken share of its
// internal interface length).
void write_cells(const fs::path& file, const mill::mill_config& config, const mill::mill_sample<>& sample) {
  std::ofstream out(file);
  out.precision(9);
  out << "# drum_diameter=" << config.drum.diameter << "\n";
  out << "body,kind,parent,fragment,damage,vertex,x,y\n";
  const auto& bodies = sample.sim.bodies();
  for (body::body_index b = 0; b < bodies.size(); ++b) {
    const bcm::parent_index p = sample.particles.parent_of(b);
    // The bodies that belong to no particle are the balls: parent and fragment -1, damage 0.
    const bool cell = p != bcm::no_parent;
    const long parent = cell ? static_cast<long>(p) : -1;
    const long fragment = cell ? static_cast<long>(sample.particles.fragment_of(b)) : -1;
    const double damage = cell ? sample.particles.damage(sample.sim, p) : 0.0;
    const geometry::convex_polygon polygon = bodies.world_polygon(b);
    int vertex = 0;
    for (const auto& v : polygon) {
      out << b << ',' << (cell ? "cell" : "ball") << ',' << parent << ',' << fragment << ',' << damage << ','
          << vertex++ << ',' << v.x() << ',' << v.y() << '\n';
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    // 1. The config. The demo preset is a third of the paper's drum (5 cm, at the paper's Froude
    // number), about 50 pentagons of 2-3 mm and six 10 mm balls, solved at the paper-run tolerance
    // with rigid fragments (an intact particle is one rigid body, its bonds checked after the solve).
    mill::mill_config config = mill::preset("demo");
    // The fields a study usually changes (here set to the demo's own values, except the run
    // length): the grinding media, the powder's strength and its cell size. Every field, with its
    // unit and default, is listed in docs/mill.md.
    config.drum.revolutions = 1;    // the demo preset runs 2; one is enough to see breakage
    config.balls.count = 6;         // number of balls
    config.balls.diameter = 0.010;  // m
    config.material.c_n = 1e6;      // Pa, tensile strength of the cell interfaces
    config.material.d_cell = 5e-4;  // m, mean cell size (cells per pentagon ~ area / d_cell^2)
    fs::path output_dir = "out/04_ball_mill";
    CLI::App app{
        "Breakable pentagons ground by unbreakable balls in a rotating drum (the demo mill), written with\n"
        "the library directly. Writes timeseries.csv and cells.csv in the output folder.",
        "04_ball_mill"};
    cli::setup(app);
    app.add_option("--revolutions", config.drum.revolutions, "run length (drum revolutions)")->type_name("R");
    cli::add_seed(app, config.seed);  // seeds every random draw of the build
    cli::add_output_dir(app, output_dir);
    if (const auto status = cli::parse(app, argc, argv)) return *status;
    config.validate();  // throws input_error naming the key, e.g. "drum.revolutions"
    const mill::mill_derived derived = mill::derive(config);
    const double rev_per_second = config.drum.rpm / 60;
    std::printf("drum %.0f mm at %.1f rpm (Froude number %.3f), %d balls of %.0f mm, %.2f revolutions\n",
                1e3 * config.drum.diameter, config.drum.rpm, derived.froude_number, derived.balls,
                1e3 * config.balls.diameter, config.drum.revolutions);

    // 2. The sample: settling is done inside build_sample; the returned simulation starts at t = 0
    // with the drum turning.
    mill::mill_sample<> sample = mill::build_sample(config);
    auto& sim = sample.sim;
    auto& particles = sample.particles;
    const mill::build_report& report = sample.report;
    std::printf(
        "sample: %u pentagons cut into %u cells with %u bonds, %u balls; settled in %.2f s of simulated time "
        "(%s)\n",
        report.particles, report.cells, report.bonds, report.balls, report.settle_time,
        report.settled ? "at rest" : "time limit reached");

    // The reference state: every later measure is divided by these.
    const bcm::sample_measures m0 = particles.measure(sim);
    std::printf("initial: <d0> = %.3f mm, S0 = %.1f 1/m\n", 1e3 * m0.number_mean_size, m0.specific_surface);

    fs::create_directories(output_dir);
    std::ofstream series(output_dir / "timeseries.csv");
    series.precision(9);
    series << "time,revolutions,specific_surface_ratio,mean_size_ratio,mean_size_ratio_area_weighted,"
              "fragments,broken_points,mean_damage,kinetic_energy\n";
    std::uint64_t broken_points = 0;
    const auto write_row = [&] {
      const bcm::sample_measures m = particles.measure(sim);
      series << sim.time() << ',' << sim.time() * rev_per_second << ','
             << m.specific_surface / m0.specific_surface << ',' << m.number_mean_size / m0.number_mean_size
             << ',' << m.area_weighted_mean_size / m0.area_weighted_mean_size << ',' << m.fragments << ','
             << broken_points << ',' << m.mean_damage << ',' << sim.kinetic_energy() << '\n';
      return m;
    };
    write_row();

    // 3. The run. Rows of the time series every 1/100 of the run, a line on the terminal every
    // tenth of it.
    const double h = config.numerics.time_step;
    const auto steps = static_cast<std::uint64_t>(derived.duration / h + 0.5);
    const std::uint64_t rows = 100, lines = 10;
    // True when step s reaches the next of n equal parts of the run.
    const auto reaches_part = [&](std::uint64_t s, std::uint64_t n) { return s * n % steps < n; };
    std::uint64_t unconverged = 0;
    const auto start = std::chrono::steady_clock::now();
    std::printf("%8s %8s %8s %9s %10s %7s\n", "rev", "t (s)", "S/S0", "<d>/<d0>", "fragments", "broken");
    for (std::uint64_t s = 1; s <= steps; ++s) {
      const step_report r = sim.step();
      unconverged += !r.solve.converged;
      if (r.broken_points > 0) {
        broken_points += r.broken_points;
        // The fragments are recomputed only for the parents whose bonds broke in this step.
        particles.update(sim);
      }
      if (reaches_part(s, rows)) {
        const bcm::sample_measures m = write_row();
        if (reaches_part(s, lines))
          std::printf("%8.2f %8.3f %8.4f %9.4f %10u %7llu\n", sim.time() * rev_per_second, sim.time(),
                      m.specific_surface / m0.specific_surface, m.number_mean_size / m0.number_mean_size,
                      m.fragments, static_cast<unsigned long long>(broken_points));
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_cells(output_dir / "cells.csv", config, sample);
    std::printf("%llu steps in %.1f s, %llu of them at the %d-sweep cap; outputs in %s\n",
                static_cast<unsigned long long>(steps), seconds, static_cast<unsigned long long>(unconverged),
                config.numerics.max_iterations, output_dir.string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "04_ball_mill: %s\n", e.what());
    return cli::exit_bad_input;
  }
}

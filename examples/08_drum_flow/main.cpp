// 08_drum_flow: unbreakable pentagons (2-3 mm) in the paper's drum (15 cm, 50 rpm, mu = 0.4).
// The charge is lifted by wall friction and settles into a cascading flow; the dynamic angle of
// its free surface is measured from the major axis of the bed. Outputs in --output-dir:
//   timeseries.csv  time, revolutions, dynamic angle, kinetic energy, contacts, solver iterations
//   shapes.csv      body, vertex, local x, local y (body frame)
//   bodies_NNN.csv  body, x, y, angle, vx, vy, omega at each snapshot
// Usage: 08_drum_flow --help
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "cdbcm/io/progress_bar.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm_scenarios/drum_fill.hpp"
#include "common/cli.hpp"

namespace {
void write_bodies(const std::filesystem::path& file, const cdbcm::body::body_store& b) {
  const auto tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out.precision(17);
    out << "body,x,y,angle,vx,vy,omega\n";
    for (std::size_t k = 0; k < b.size(); ++k)
      out << k << ',' << b.position(k).x() << ',' << b.position(k).y() << ',' << b.angle(k) << ','
          << b.velocity(k).x() << ',' << b.velocity(k).y() << ',' << b.omega(k) << '\n';
  }
  std::filesystem::rename(tmp, file);  // a reader never sees a half-written snapshot
}
}  // namespace

int main(int argc, char** argv) {
  int particles = 300, balls = 0;
  double revolutions = 2, time_step = 5e-4, wall_mu = -1;
  std::filesystem::path out = "out/08_drum_flow";
  namespace cli = cdbcm::cli;
  CLI::App app{
      "Unbreakable pentagons (2-3 mm) in the paper's drum (15 cm, 50 rpm, mu = 0.4): the charge is\n"
      "lifted by wall friction into a cascading flow whose dynamic angle is measured (README.md).",
      "08_drum_flow"};
  cli::setup(app);
  app.add_option("--particles", particles, "number of pentagons")
      ->type_name("N")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--balls", balls, "number of balls")->type_name("N")->check(CLI::Range(0, 1000000));
  app.add_option("--revolutions", revolutions, "run length (drum revolutions)")
      ->type_name("R")
      ->check(cli::positive);
  app.add_option("--time-step", time_step, "time step (s)")->type_name("H")->check(cli::positive);
  app.add_option("--wall-mu", wall_mu, "friction against the drum wall (default: the particles' mu, 0.4)")
      ->type_name("MU")
      ->check(cli::non_negative)
      ->default_str("");
  cli::add_output_dir(app, out);
  if (const auto status = cli::parse(app, argc, argv)) return *status;
  std::filesystem::create_directories(out);

  cdbcm::simulation_parameters params = cdbcm::scenarios::drum_flow_parameters();
  params.time_step = time_step;
  cdbcm::simulation<> sim(params, cdbcm::laws::signorini_coulomb{.mu = 0.4, .wall_mu = wall_mu});
  cdbcm::scenarios::drum_fill_spec spec;
  spec.particles = particles;
  spec.balls = balls;
  cdbcm::scenarios::fill_drum(sim, spec);
  const auto& bodies = sim.bodies();
  {
    std::ofstream shapes(out / "shapes.csv");
    shapes.precision(17);
    shapes << "body,vertex,x,y,kind\n";
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const auto v = bodies.local_vertices(b);
      for (std::size_t k = 0; k < v.size(); ++k)
        shapes << b << ',' << k << ',' << v[k].x() << ',' << v[k].y() << ','
               << (b < std::size_t(balls) ? "ball" : "particle") << '\n';
    }
  }

  const double period = 60.0 / spec.drum_rpm;
  const auto steps = static_cast<long>(std::lround(revolutions * period / params.time_step));
  const long samples = 200, snapshots = 20;
  std::ofstream series(out / "timeseries.csv");
  series << "# 08_drum_flow: " << particles << " pentagons, " << balls
         << " balls, drum 0.15 m at 50 rpm, h = " << params.time_step << " s\n";
  series << "time,revolutions,dynamic_angle_degrees,kinetic_energy,contacts,active_points,iterations,"
            "converged\n";
  cdbcm::io::progress_bar bar;
  double angle_sum = 0;
  int angle_count = 0, unconverged = 0;
  for (long k = 1; k <= steps; ++k) {
    const auto r = sim.step();
    unconverged += r.solve.converged ? 0 : 1;
    const double rev = sim.time() / period;
    if (k % std::max(1L, steps / samples) == 0) {
      const double angle = cdbcm::scenarios::bed_angle_degrees(bodies, balls, bodies.size());
      if (rev >= 1.0) {
        angle_sum += angle;
        ++angle_count;
      }
      series << sim.time() << ',' << rev << ',' << angle << ',' << sim.kinetic_energy() << ',' << r.contacts
             << ',' << r.solve.active_points << ',' << r.solve.iterations << ','
             << (r.solve.converged ? 1 : 0) << '\n';
    }
    if (k % std::max(1L, steps / snapshots) == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "bodies_%03ld.csv", k / std::max(1L, steps / snapshots));
      write_bodies(out / name, bodies);
    }
    char status[128];
    std::snprintf(status, sizeof status, "rev %.2f/%.2f  t = %.3f s  %.0f steps/s", rev, revolutions,
                  sim.time(), k / std::max(1e-9, bar.elapsed_seconds()));
    bar.update(static_cast<double>(k) / steps, status);
  }
  bar.finish("done");
  std::printf("%d pentagons, %d balls, %.2f revolutions in %.1f s of wall time\n", particles, balls,
              revolutions, bar.elapsed_seconds());
  if (angle_count > 0)
    std::printf("dynamic angle of the free surface (after the first revolution): %.1f degrees\n",
                angle_sum / angle_count);
  std::printf("steps whose solver hit the iteration cap: %d of %ld\n", unconverged, steps);
  std::printf("outputs in %s\n", out.c_str());
}

// 02_incline: a flat block on planes of increasing slope, mu = 0.4. Below tan(theta) = mu it
// sticks; above, it slides with a = g (sin theta - mu cos theta). Writes out/02_incline/incline.csv.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "cdbcm/simulation.hpp"
#include "common/cli.hpp"

int main(int argc, char** argv) {
  std::filesystem::path out = "out/02_incline";
  CLI::App app{
      "A flat block on planes of increasing slope, mu = 0.4: below tan(theta) = mu it sticks, above "
      "it\nslides with a = g (sin theta - mu cos theta). Writes incline.csv in the output folder.",
      "02_incline"};
  cdbcm::cli::setup(app);
  cdbcm::cli::add_output_dir(app, out);
  if (const auto status = cdbcm::cli::parse(app, argc, argv)) return *status;
  std::filesystem::create_directories(out);
  const double mu = 0.4, g = 9.81;
  std::ofstream csv(out / "incline.csv");
  csv << "# 02_incline: block 3 cm x 1 cm on a plane, mu = " << mu << ", 1 s of simulated time\n";
  csv << "slope_degrees,measured_acceleration,expected_acceleration\n";
  std::printf("slope   measured a   expected a   (m/s^2, mu = %.2f, critical slope %.2f deg)\n", mu,
              std::atan(mu) * 180 / std::numbers::pi);
  for (double degrees = 5; degrees <= 45; degrees += 5) {
    const double slope = degrees * std::numbers::pi / 180;
    cdbcm::simulation_parameters params;
    params.time_step = 1e-3;
    params.solver.tolerance = 1e-10;
    cdbcm::simulation<> sim(params, cdbcm::laws::signorini_coulomb{mu});
    const cdbcm::geometry::vec2 along(std::cos(slope), std::sin(slope)),
        normal(-std::sin(slope), std::cos(slope));
    sim.add_plane(cdbcm::body::plane_wall{{0, 0}, normal, {0, 0}});
    const double w = 0.03, hgt = 0.01;
    const cdbcm::geometry::vec2 c = 0.5 * hgt * normal;
    sim.add_body(cdbcm::geometry::convex_polygon{c - 0.5 * w * along - 0.5 * hgt * normal,
                                                 c + 0.5 * w * along - 0.5 * hgt * normal,
                                                 c + 0.5 * w * along + 0.5 * hgt * normal,
                                                 c - 0.5 * w * along + 0.5 * hgt * normal},
                 1000);
    for (int k = 0; k < 1000; ++k) sim.step();
    const double measured = -sim.bodies().velocity(0).dot(along) / sim.time();
    const double expected = std::max(0.0, g * (std::sin(slope) - mu * std::cos(slope)));
    std::printf("%5.1f   %10.5f   %10.5f\n", degrees, measured, expected);
    csv << degrees << ',' << measured << ',' << expected << '\n';
  }
  std::printf("wrote %s\n", (out / "incline.csv").c_str());
}

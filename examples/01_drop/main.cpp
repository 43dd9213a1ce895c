// 01_drop: a square dropped flat onto the floor bounces with restitution e_n; successive apex
// heights fall by e_n^2. Writes out/01_drop/trajectory.csv (time, x, y, angle, vx, vy, omega).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "cdbcm/simulation.hpp"
#include "common/cli.hpp"

int main(int argc, char** argv) {
  std::filesystem::path out = "out/01_drop";
  CLI::App app{
      "A square dropped flat onto the floor bounces with restitution e_n = 0.5; successive apex\nheights "
      "fall by e_n^2. Writes trajectory.csv (time, x, y, angle, vx, vy, omega) in the output folder.",
      "01_drop"};
  cdbcm::cli::setup(app);
  cdbcm::cli::add_output_dir(app, out);
  if (const auto status = cdbcm::cli::parse(app, argc, argv)) return *status;
  std::filesystem::create_directories(out);
  const double e_n = 0.5, side = 0.01, drop_height = 0.05;

  cdbcm::simulation_parameters params;
  params.time_step = 1e-4;
  params.solver.tolerance = 1e-10;
  cdbcm::simulation<> sim(params, cdbcm::laws::signorini_coulomb{0.4},
                          cdbcm::restitution::weighted_mean{e_n, 0});
  sim.add_plane(cdbcm::body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  const double h0 = 0.5 * side + drop_height;
  sim.add_body(cdbcm::geometry::convex_polygon{{-side / 2, h0 - side / 2},
                                               {side / 2, h0 - side / 2},
                                               {side / 2, h0 + side / 2},
                                               {-side / 2, h0 + side / 2}},
               1000);

  std::ofstream csv(out / "trajectory.csv");
  csv << "# 01_drop: square of side " << side << " m dropped from " << drop_height << " m, e_n = " << e_n
      << "\n";
  csv << "time,x,y,angle,vx,vy,omega\n";
  csv.precision(17);
  std::vector<double> apexes;
  double previous_vy = 0;
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    const auto& b = sim.bodies();
    const double vy = b.velocity(0).y();
    if (previous_vy > 0 && vy <= 0) apexes.push_back(b.position(0).y() - 0.5 * side);
    previous_vy = vy;
    if (k % 10 == 0)
      csv << sim.time() << ',' << b.position(0).x() << ',' << b.position(0).y() << ',' << b.angle(0) << ','
          << b.velocity(0).x() << ',' << vy << ',' << b.omega(0) << '\n';
  }
  std::printf("drop height %.4f m, e_n = %.2f: expected apex ratio e_n^2 = %.4f\n", drop_height, e_n,
              e_n * e_n);
  double previous = drop_height;
  for (std::size_t k = 0; k < apexes.size() && k < 4; ++k) {
    std::printf("  bounce %zu: apex %.6f m, ratio %.4f\n", k + 1, apexes[k], apexes[k] / previous);
    previous = apexes[k];
  }
  std::printf("wrote %s\n", (out / "trajectory.csv").c_str());
}

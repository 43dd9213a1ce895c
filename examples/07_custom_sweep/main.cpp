// 07_custom_sweep: two sweep orders written outside the library, `reverse` (storage order
// backwards in every sweep) and `shuffled_once` (one random permutation per time step, kept for
// all its sweeps), against the shipped shuffled (a fresh permutation before every sweep, the
// default), forward and alternating orders on the same drum flow: 150 pentagons in the paper's
// drum at 50 rpm for 0.5 s. The table gives the nonlinear Gauss-Seidel sweeps per step and the
// steps that hit the cap. docs/howto/write-a-sweep-order.md quotes the code between the
// "tutorial:" markers.
// Output in --output-dir (default out/07_custom_sweep): sweeps.csv, one row per order and step:
// order, step, time, sweeps (NLGS iterations of the step), converged (0 when it hit the cap).
// Usage: 07_custom_sweep [--output-dir DIR] (--help)
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <string_view>

#include "cdbcm/config.hpp"
#include "cdbcm/random.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/sweep/alternating.hpp"
#include "cdbcm/solver/sweep/concepts.hpp"
#include "cdbcm/solver/sweep/forward.hpp"
#include "cdbcm_scenarios/drum_fill.hpp"
#include "common/cli.hpp"

// tutorial: reverse-begin
/// The points in decreasing storage order in every sweep.
struct reverse {
  static constexpr std::string_view name = "reverse";    // (2)
  void begin_step(std::uint64_t) {}                      // (3): nothing random
  void arrange(std::span<std::uint32_t> indices, int) {  // (4): in place, no allocation
    std::sort(indices.begin(), indices.end(), [](std::uint32_t a, std::uint32_t b) { return a > b; });
  }
};
static_assert(cdbcm::solver::sweep::SweepOrder<reverse>);
// tutorial: reverse-end

// tutorial: once-begin
/// One seeded random permutation per time step, drawn before its first sweep and kept for the
/// others (the solver hands back the order it left in `indices`).
struct shuffled_once {
  static constexpr std::string_view name = "shuffled_once";
  void begin_step(std::uint64_t seed) { generator_.reseed(seed); }  // (3): all randomness from seed
  void arrange(std::span<std::uint32_t> indices, int sweep) {
    if (sweep != 0) return;
    for (std::size_t k = indices.size(); k > 1; --k)
      std::swap(indices[k - 1], indices[generator_.below(static_cast<std::uint32_t>(k))]);
  }

 private:
  cdbcm::rng generator_{0};
};
static_assert(cdbcm::solver::sweep::SweepOrder<shuffled_once>);
// tutorial: once-end

// tutorial: configs-begin
template <class Order>
struct sweep_config : cdbcm::default_config {
  using sweep_order = Order;
};
// tutorial: configs-end

namespace {

template <class Order>
void run(double duration, std::ofstream& csv) {
  using config = sweep_config<Order>;
  const cdbcm::simulation_parameters params = cdbcm::scenarios::drum_flow_parameters();
  cdbcm::simulation<config> sim(params, cdbcm::laws::signorini_coulomb{.mu = 0.4});
  cdbcm::scenarios::drum_fill_spec spec;
  spec.particles = 150;
  cdbcm::scenarios::fill_drum(sim, spec);
  const auto steps = static_cast<long>(duration / params.time_step + 0.5);
  long sweeps = 0, capped = 0, late_sweeps = 0;
  int most = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    const cdbcm::step_report r = sim.step();
    sweeps += r.solve.iterations;
    if (k >= steps / 2) late_sweeps += r.solve.iterations;
    most = std::max(most, r.solve.iterations);
    if (!r.solve.converged) ++capped;
    csv << Order::name << ',' << k << ',' << sim.time() << ',' << r.solve.iterations << ','
        << (r.solve.converged ? 1 : 0) << '\n';
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("| %-13s | %6.1f | %6.1f | %4d | %5ld | %5.1f |\n", std::string(Order::name).c_str(),
              static_cast<double>(sweeps) / static_cast<double>(steps),
              static_cast<double>(late_sweeps) / static_cast<double>(steps - steps / 2), most, capped,
              seconds);
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "out/07_custom_sweep";
  CLI::App app{
      "Sweep orders written outside the library against the library's on 150 pentagons in the 0.15 m\ndrum "
      "at 50 rpm. Writes sweeps.csv (order, step, time, sweeps, converged) in the output folder.",
      "07_custom_sweep"};
  cdbcm::cli::setup(app);
  cdbcm::cli::add_output_dir(app, out);
  if (const auto status = cdbcm::cli::parse(app, argc, argv)) return *status;
  std::filesystem::create_directories(out);
  std::ofstream csv(out / "sweeps.csv");
  csv << "order,step,time,sweeps,converged\n";
  const double duration = 0.5;  // s: the charge is lifted and starts to cascade
  std::printf(
      "150 pentagons in the 0.15 m drum at 50 rpm, %.2g s (h = 5e-4 s, tolerance 1e-4, cap 200 sweeps)\n\n",
      duration);
  std::printf("| order         | sweeps/step | 2nd half | max | capped | wall s |\n");
  std::printf("|---|---|---|---|---|---|\n");
  run<cdbcm::solver::sweep::shuffled>(duration, csv);
  run<shuffled_once>(duration, csv);
  run<cdbcm::solver::sweep::forward>(duration, csv);
  run<reverse>(duration, csv);
  run<cdbcm::solver::sweep::alternating>(duration, csv);
  std::printf("\nwrote %s\n", (out / "sweeps.csv").c_str());
}

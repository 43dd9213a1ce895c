#include "cdbcm/solver/sweep/partitioned.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <set>
#include <vector>

#include "../delassus_test_problems.hpp"
#include "cdbcm/laws/bonded_cell.hpp"
#include "cdbcm/simulation.hpp"
#include "cdbcm/solver/delassus_nlgs.hpp"
#include "cdbcm/solver/natural_map_error.hpp"
#include "cdbcm/solver/sweep/selectable.hpp"
#include "cdbcm/solver/sweep/shuffled.hpp"
#include "physics_support.hpp"

namespace {

using cdbcm::body::body_index;
using cdbcm::geometry::vec2;
using cdbcm::solver::sweep::partitioned;

// A wall of nx x ny bonded unit squares of 1 cm on a plane, every pair of neighbours glued along
// its shared side, and a heavy square falling on its top corner: a connected contact graph with
// bonded points, wall points on the ground slot and, once the block lands, frictional points.
struct bonded_config : cdbcm::default_config {
  using contact_law = cdbcm::laws::bonded_cell<>;
  using sweep_order = partitioned;
};
using wall_simulation = cdbcm::simulation<bonded_config>;
// The same with the order chosen at run time (cdbcm-mill's numerics.sweep).
struct selectable_config : bonded_config {
  using sweep_order = cdbcm::solver::sweep::selectable;
};

constexpr double side = 1e-2;

// The wall scenes' step: h = 1e-4 s, tolerance 1e-6 with `max_iterations` sweeps at most.
cdbcm::simulation_parameters wall_parameters(int max_iterations) {
  cdbcm::simulation_parameters p;
  p.time_step = 1e-4;
  p.alert_distance = 1e-4;
  p.verlet_skin = 1e-3;
  p.solver.tolerance = 1e-6;
  p.solver.max_iterations = max_iterations;
  p.seed = 7;
  return p;
}

template <class Config = bonded_config>
cdbcm::simulation<Config> make_wall(typename Config::sweep_order order, int nx, int ny) {
  cdbcm::simulation_parameters p = wall_parameters(100);
  // The cell-level solve: these scenes test the partitioned sweep over bonded points (with the
  // default rigid fragments the whole wall would be one locked body and its points leave the
  // sweep). The rigid-fragment solve on parts has its own scene below.
  p.fragments.mode = cdbcm::solver::fragment_mode::cells;
  cdbcm::simulation<Config> sim(
      p, cdbcm::laws::bonded_cell<>{.c_n = 2e3, .beta = 1, .epsilon = 1e-6, .mu = 0.4}, {}, order);
  sim.add_plane(cdbcm::body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      sim.add_body(cdbcm::testing::rectangle(side, side, {(x + 0.5) * side, (y + 0.5) * side}), 2000);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const auto b = static_cast<body_index>(y * nx + x);
      if (x + 1 < nx) sim.add_bond(b, b + 1, {(x + 1) * side, y * side}, {(x + 1) * side, (y + 1) * side});
      if (y + 1 < ny) sim.add_bond(b, b + nx, {x * side, (y + 1) * side}, {(x + 1) * side, (y + 1) * side});
    }
  sim.add_body(cdbcm::testing::rectangle(2 * side, 2 * side, {(nx - 0.5) * side, (ny + 1.3) * side}, 0.3),
               8000, {0, -5});
  return sim;
}

// Rigid fragments (numerics.fragments = rigid): `walls` separate walls of 3 x 2 bonded squares
// on the plane, each one fragment, and a heavy square falling on each from its own height, so
// that over the steps some fragments stay locked and pass their checks while others are hit,
// fail them and unlock.
wall_simulation make_fragment_walls(partitioned order, int walls) {
  cdbcm::simulation_parameters p = wall_parameters(200);
  p.fragments.mode = cdbcm::solver::fragment_mode::rigid;
  p.fragments.relock_steps = 3;
  wall_simulation sim(p, cdbcm::laws::bonded_cell<>{.c_n = 2e3, .beta = 1, .epsilon = 1e-6, .mu = 0.4}, {},
                      order);
  sim.add_plane(cdbcm::body::plane_wall{{0, 0}, {0, 1}, {0, 0}});
  constexpr int nx = 3, ny = 2;
  for (int w = 0; w < walls; ++w) {
    const double x0 = w * (nx + 1) * side;
    const auto first = static_cast<body_index>(sim.bodies().size());
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        sim.add_body(cdbcm::testing::rectangle(side, side, {x0 + (x + 0.5) * side, (y + 0.5) * side}), 2000);
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const auto b = static_cast<body_index>(first + y * nx + x);
        if (x + 1 < nx)
          sim.add_bond(b, b + 1, {x0 + (x + 1) * side, y * side}, {x0 + (x + 1) * side, (y + 1) * side});
        if (y + 1 < ny)
          sim.add_bond(b, b + nx, {x0 + x * side, (y + 1) * side}, {x0 + (x + 1) * side, (y + 1) * side});
      }
  }
  for (int w = 0; w < walls; ++w)
    sim.add_body(cdbcm::testing::rectangle(
                     side, side, {w * (nx + 1) * side + 2.2 * side, (ny + 0.6 + 0.4 * w) * side}, 0.2),
                 8000, {0, -3});
  return sim;
}

wall_simulation make_wall(std::uint32_t parts, int nx, int ny) {
  return make_wall(partitioned{parts}, nx, ny);
}

// Everything a step leaves behind that the next one reads, as raw doubles.
template <class Simulation>
std::vector<double> snapshot(const Simulation& sim) {
  std::vector<double> out;
  for (body_index b = 0; b < sim.bodies().size(); ++b) {
    out.push_back(sim.bodies().position(b).x());
    out.push_back(sim.bodies().position(b).y());
    out.push_back(sim.bodies().angle(b));
    out.push_back(sim.bodies().velocity(b).x());
    out.push_back(sim.bodies().velocity(b).y());
    out.push_back(sim.bodies().omega(b));
  }
  for (const auto& c : sim.contacts()) {
    out.push_back(c.r_t);
    out.push_back(c.r_n);
  }
  return out;
}

template <class Config>
std::vector<double> run_order(typename Config::sweep_order order, int steps, int* broken = nullptr) {
  auto sim = make_wall<Config>(order, 12, 8);
  int b = 0;
  for (int k = 0; k < steps; ++k) b += static_cast<int>(sim.step().broken_points);
  if (broken) *broken = b;
  return snapshot(sim);
}

std::vector<double> run(std::uint32_t parts, int steps, int* broken = nullptr) {
  return run_order<bonded_config>(partitioned{parts}, steps, broken);
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) {
           return std::memcmp(&x, &y, sizeof x) == 0;
         });
}

}  // namespace

TEST_SUITE("solver/sweep/partitioned") {
  TEST_CASE("parts share no movable body and every active point is in exactly one part or the boundary") {
    auto sim = make_wall(2, 40, 20);
    auto few = sim.parameters().solver;
    few.max_iterations = 5;  // the partition, not the solution, is under test
    sim.set_solver_parameters(few);
    sim.step();
    const auto rows = sim.contacts();
    std::vector<std::uint32_t> active;
    for (std::uint32_t a = 0; a < rows.size(); ++a)
      if (sim.contact_statuses()[a] != cdbcm::laws::contact_status::inactive) active.push_back(a);
    REQUIRE(active.size() > 2000);
    const auto velocities = sim.bodies().velocities();
    const body_index ground = sim.bodies().ground();
    for (const std::uint32_t parts : {1u, 2u, 3u}) {
      CAPTURE(parts);
      partitioned order{parts};
      order.begin_step(11);
      order.partition(rows, active, velocities);
      REQUIRE(order.parts() == parts);
      std::vector<int> owner(sim.bodies().size() + 1, -1);  // part that touched a movable body
      std::multiset<std::uint32_t> seen;
      std::size_t smallest = active.size(), largest = 0;
      for (std::uint32_t k = 0; k < parts; ++k) {
        const auto points = order.part(k, 0);
        smallest = std::min(smallest, points.size());
        largest = std::max(largest, points.size());
        for (const std::uint32_t a : points) {
          seen.insert(a);
          for (const body_index b : {rows[a].i, rows[a].j}) {
            if (b == ground) continue;
            CHECK((owner[b] == -1 || owner[b] == static_cast<int>(k)));
            owner[b] = static_cast<int>(k);
          }
        }
      }
      // The boundary: its parts share no movable body with each other, the remainder is the rest.
      REQUIRE(order.boundary_parts() == parts);
      std::vector<int> boundary_owner(sim.bodies().size() + 1, -1);
      std::size_t in_boundary = 0;
      for (std::uint32_t q = 0; q < parts; ++q)
        for (const std::uint32_t a : order.boundary_part(q, 0)) {
          seen.insert(a);
          ++in_boundary;
          for (const body_index b : {rows[a].i, rows[a].j}) {
            // A boundary point joins two parts: both its bodies are movable.
            CHECK(b != ground);
            CHECK((boundary_owner[b] == -1 || boundary_owner[b] == static_cast<int>(q)));
            boundary_owner[b] = static_cast<int>(q);
          }
        }
      const auto remainder = order.boundary(0);
      for (const std::uint32_t a : remainder) {
        seen.insert(a);
        ++in_boundary;
        CHECK(rows[a].i != ground);
        CHECK(rows[a].j != ground);
      }
      CHECK(std::multiset<std::uint32_t>(active.begin(), active.end()) == seen);
      if (parts == 1) CHECK(in_boundary == 0);
      // A compact cut: the parts are balanced and the boundary is a thin front (a 40 x 20 grid
      // cut across needs about 20 bodies' worth of points, 4 per bonded side).
      CHECK(static_cast<double>(smallest) > 0.7 * static_cast<double>(largest));
      CHECK(in_boundary <= 0.05 * static_cast<double>(active.size()) * (parts - 1) + 0.5);
      // The front cut again is a handful of points: one or two bonded sides per cut.
      MESSAGE("parts ", parts, ": boundary ", in_boundary, ", remainder ", remainder.size());
      CHECK(remainder.size() <= 8 * (parts - 1));
    }
  }

  TEST_CASE("the orders are seeded shuffles per part: the same seed repeats them, another does not") {
    auto sim = make_wall(2, 20, 10);
    sim.step();
    std::vector<std::uint32_t> active(sim.contacts().size());
    std::iota(active.begin(), active.end(), 0u);
    const auto orders = [&](std::uint64_t seed, bool shuffle) {
      partitioned order{2, shuffle};
      order.begin_step(seed);
      order.partition(sim.contacts(), active, sim.bodies().velocities());
      std::vector<std::uint32_t> out;
      for (int sweep = 0; sweep < 3; ++sweep) {
        for (std::uint32_t k = 0; k < 2; ++k) {
          const auto p = order.part(k, sweep);
          out.insert(out.end(), p.begin(), p.end());
        }
        for (std::uint32_t q = 0; q < 2; ++q) {
          const auto p = order.boundary_part(q, sweep);
          out.insert(out.end(), p.begin(), p.end());
        }
        const auto b = order.boundary(sweep);
        out.insert(out.end(), b.begin(), b.end());
      }
      return out;
    };
    CHECK(orders(3, true) == orders(3, true));
    CHECK(orders(3, true) != orders(4, true));
    // Unshuffled, each part keeps storage order and every sweep repeats the first.
    const auto fixed = orders(3, false);
    const std::size_t n = fixed.size() / 3;
    CHECK(std::equal(fixed.begin(), fixed.begin() + n, fixed.begin() + n));
    CHECK(fixed != orders(3, true));
  }

  TEST_CASE("a trajectory is bitwise identical for a given number of parts") {
    int broken = 0;
    const auto a = run(2, 12, &broken);
    CHECK(broken > 0);  // the block breaks bonds: the steps are not trivial
    CHECK(bitwise_equal(a, run(2, 12)));
    // Another number of parts is another Gauss-Seidel order, hence other round-off.
    CHECK(!bitwise_equal(a, run(3, 12)));
  }

  TEST_CASE(
      "chosen at run time (sweep::selectable), the partitioned order is the compiled-in one, bit for bit") {
    using cdbcm::solver::sweep::selectable;
    using cdbcm::solver::sweep::sweep_kind;
    CHECK(selectable(sweep_kind::partitioned).parallel());
    CHECK(!selectable(sweep_kind::shuffled).parallel());
    CHECK(!cdbcm::solver::sweep::sweeps_in_parts(selectable(sweep_kind::forward)));
    CHECK(cdbcm::solver::sweep::sweeps_in_parts(partitioned{2}));
    for (const std::uint32_t parts : {2u, 3u}) {
      CAPTURE(parts);
      CHECK(bitwise_equal(run_order<selectable_config>(selectable(sweep_kind::partitioned, 16, parts), 12),
                          run(parts, 12)));
    }
    // A serial kind of the same type runs the serial loop: the shuffled order's trajectory.
    struct shuffled_config : bonded_config {
      using sweep_order = cdbcm::solver::sweep::shuffled;
    };
    const auto serial = run_order<selectable_config>(selectable(sweep_kind::shuffled), 12);
    CHECK(bitwise_equal(serial, run_order<shuffled_config>(cdbcm::solver::sweep::shuffled{}, 12)));
    CHECK(!bitwise_equal(serial, run(2, 12)));
  }

  TEST_CASE("prefetching the sweep's memory changes no bit, serial or in parts") {
    // solver_parameters::prefetch_above_bytes: 0 prefetches every sweep, the maximum none. The
    // 12 x 8 wall has about 400 rows (54 kB), so the default would not prefetch it.
    using cdbcm::solver::sweep::selectable;
    using cdbcm::solver::sweep::sweep_kind;
    const auto with = [](selectable order, std::size_t above) {
      auto sim = make_wall<selectable_config>(order, 12, 8);
      auto solver = sim.parameters().solver;
      solver.prefetch_above_bytes = above;
      sim.set_solver_parameters(solver);
      int broken = 0;
      for (int k = 0; k < 12; ++k) broken += static_cast<int>(sim.step().broken_points);
      CHECK(broken > 0);  // the block breaks bonds: the steps are not trivial
      return snapshot(sim);
    };
    constexpr std::size_t never = std::numeric_limits<std::size_t>::max();
    for (const sweep_kind kind : {sweep_kind::shuffled, sweep_kind::forward, sweep_kind::partitioned}) {
      CAPTURE(static_cast<int>(kind));
      CHECK(bitwise_equal(with(selectable(kind, 16, 2), 0), with(selectable(kind, 16, 2), never)));
    }
  }

  TEST_CASE(
      "anderson mixing and focused passes refuse the run-time partitioned order, naming solver.method, "
      "before "
      "any step") {
    using cdbcm::solver::sweep::selectable;
    using cdbcm::solver::sweep::sweep_kind;
    for (const auto method :
         {cdbcm::solver::solver_method::anderson, cdbcm::solver::solver_method::focused}) {
      CAPTURE(static_cast<int>(method));
      auto sim = make_wall<selectable_config>(selectable(sweep_kind::shuffled), 4, 3);
      auto serial_only = sim.parameters().solver;
      serial_only.method = method;
      sim.set_solver_parameters(serial_only);  // a serial order: accepted
      CHECK_THROWS_WITH_AS(sim.set_sweep_order(selectable(sweep_kind::partitioned)),
                           doctest::Contains("solver.method"), cdbcm::input_error);
      CHECK(sim.sweep_order().kind() == sweep_kind::shuffled);  // the refused order did not land
      CHECK_THROWS_WITH_AS((make_wall<selectable_config>(selectable(sweep_kind::partitioned), 4, 3)
                                .set_solver_parameters(serial_only)),
                           doctest::Contains("solver.method"), cdbcm::input_error);
    }
  }

#if defined(_OPENMP)
  TEST_CASE("one and two OpenMP threads give the same bits for the same parts") {
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto one = run(2, 12);
    omp_set_num_threads(2);
    REQUIRE(cdbcm::solver::detail::max_threads() == 2);
    const auto two = run(2, 12);
    omp_set_num_threads(threads);
    CHECK(bitwise_equal(one, two));
  }
#endif

  TEST_CASE("the thread count of each segment of a solve changes no bit: fixed 1, fixed 2 and measured") {
    // 40 x 30 cells: each 100-sweep solve has several segments of parallel_segment_visits visits,
    // so the measured choice may change inside a solve.
    const auto with = [](int threads) {
      auto sim = make_wall(partitioned{2, true, threads}, 40, 30);
      std::size_t points = 0;
      for (int k = 0; k < 6; ++k) points = std::max<std::size_t>(points, sim.step().solve.active_points);
      CHECK(points * static_cast<std::size_t>(sim.parameters().solver.max_iterations) >
            3 * cdbcm::solver::parallel_segment_visits);
      return snapshot(sim);
    };
    const auto one = with(1);
    CHECK(bitwise_equal(one, with(2)));
    CHECK(bitwise_equal(one, with(0)));
  }

  TEST_CASE("with rigid fragments, the internal checks on one or two threads give the same bits") {
    // The checks of the locked fragments run on the parallel sweep's threads (they share no point);
    // here over 12 fragments that pass their minimum-norm test, need the feasibility solve or unlock.
    const auto with = [](int threads, cdbcm::solver::fragment_report* total) {
      auto sim = make_fragment_walls(partitioned{2, true, threads}, 12);
      for (int k = 0; k < 60; ++k) {
        const auto r = sim.step().fragments;
        if (!total) continue;
        total->checks += r.checks;
        total->exact_checks += r.exact_checks;
        total->unlocks += r.unlocks;
        total->relocks += r.relocks;
        total->merged_sides += r.merged_sides;
      }
      return snapshot(sim);
    };
    cdbcm::solver::fragment_report one_report;
    const auto one = with(1, &one_report);
    CHECK(one_report.checks > 12 * 20);  // most fragments locked in most steps
    CHECK(one_report.exact_checks > 0);  // some minimum-norm tests fail
    CHECK(one_report.unlocks > 0);       // and some fragments are hit hard enough to deform
    CHECK(one_report.merged_sides > 0);  // straight sides on the plane solved as their two ends
    CHECK(bitwise_equal(one, with(2, nullptr)));
    CHECK(bitwise_equal(one, with(0, nullptr)));
  }

  TEST_CASE("partitioned sweeps solve a static wall: the plane carries its weight, nothing moves") {
    auto sim = make_wall(2, 12, 8);
    // Leave out the falling block: only the wall itself.
    sim.bodies().velocities()[sim.bodies().size() - 1].vy = 0;
    auto parameters = sim.parameters().solver;
    parameters.tolerance = 1e-9;
    parameters.max_iterations = 5000;
    sim.set_solver_parameters(parameters);
    cdbcm::step_report r;
    for (int k = 0; k < 5; ++k) r = sim.step();
    CHECK(r.solve.converged);
    double weight = 0;
    for (body_index b = 0; b + 1 < sim.bodies().size(); ++b) weight += sim.bodies().mass(b) * 9.81;
    double plane = 0;
    for (body_index b = 0; b + 1 < sim.bodies().size(); ++b)
      plane += cdbcm::testing::impulse_on(sim, b, sim.bodies().ground(), {0, 1});
    CHECK(plane / sim.parameters().time_step == doctest::Approx(weight).epsilon(1e-6));
    for (body_index b = 0; b + 1 < sim.bodies().size(); ++b)
      CHECK(std::abs(sim.bodies().velocity(b).y()) < 1e-9);
  }

  TEST_CASE("a solver that knows only SweepOrder gets a seeded shuffle: the Delassus NLGS converges") {
    cdbcm::rng g(5);
    cdbcm::solver::delassus_nlgs_options o;
    o.tolerance = 1e-10;
    for (int trial = 0; trial < 20; ++trial) {
      const auto c = cdbcm::test::construct(g, 2 + g.below(10), 0.5);
      const auto result = cdbcm::solver::solve_delassus_nlgs(c.p, o, partitioned{2});
      CHECK(result.converged);
      CHECK(cdbcm::solver::natural_map_error(c.p, result.r) <= 1e-10);
    }
    std::vector<std::uint32_t> a(50), b(50);
    std::iota(a.begin(), a.end(), 0u);
    b = a;
    partitioned p{2}, q{2}, forward{2, false};
    p.begin_step(9);
    q.begin_step(9);
    p.arrange(a, 0);
    q.arrange(b, 0);
    CHECK(a == b);
    CHECK(!std::is_sorted(a.begin(), a.end()));
    forward.begin_step(9);
    forward.arrange(a, 0);
    CHECK(std::is_sorted(a.begin(), a.end()));
  }
}

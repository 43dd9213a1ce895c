// Diametral crushing of one Bonded Cell Method particle between frictionless platens
// (physics.md validation case 14; scenarios/cdbcm_scenarios/crushing.hpp). With rigid cells the
// only force scale is C_n l, so in the quasi-static limit the strength is proportional to C_n and,
// for geometrically similar particles (D, d_cell and epsilon scaled together), to D.
#include "cdbcm_scenarios/crushing.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace cdbcm;
using scenarios::crushing_spec;
using scenarios::run_crushing;

namespace {
double strength(const scenarios::crushing_result& r, const crushing_spec& s) {
  return r.peak_force / (s.c_n * s.diameter);
}

// The test as specified and with C_n doubled; both must split.
struct c_n_pair {
  scenarios::crushing_result once, twice;
};
c_n_pair crush_at_c_n_and_twice(const crushing_spec& s) {
  crushing_spec doubled = s;
  doubled.c_n = 2 * s.c_n;
  c_n_pair r{run_crushing(s), run_crushing(doubled)};
  REQUIRE(r.once.approach_at_split > 0);
  REQUIRE(r.twice.approach_at_split > 0);
  return r;
}
}  // namespace

TEST_CASE("doubling C_n doubles the crushing strength of the same tessellation") {
  for (const int sides : {5, 32}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      if (sides == 32 && seed > 1) continue;
      CAPTURE(sides);
      CAPTURE(seed);
      crushing_spec s;
      s.sides = sides;
      s.seed = seed;
      const auto [a, b] = crush_at_c_n_and_twice(s);
      // A real strength: well above the weakest single interface, well below frictional jamming.
      CHECK(strength(a, s) > 1.0);
      CHECK(strength(a, s) < 20.0);
      CHECK(b.peak_force / a.peak_force == doctest::Approx(2.0).epsilon(0.02));
    }
  }
}

TEST_CASE("a geometrically similar particle twice as large is twice as strong") {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    crushing_spec s;
    s.seed = seed;
    crushing_spec large = s;
    large.diameter *= 2;
    large.d_cell *= 2;
    large.epsilon *= 2;
    const auto a = run_crushing(s), b = run_crushing(large);
    CHECK(b.cells == a.cells);
    CHECK(b.peak_force / a.peak_force == doctest::Approx(2.0).epsilon(0.10));
  }
}

TEST_CASE("crushing conserves the particle's area and is reproducible with its seed") {
  crushing_spec s;
  s.seed = 2;
  const auto a = run_crushing(s), b = run_crushing(s);
  CHECK(a.measures.fragments >= 2);
  CHECK(a.final_area == doctest::Approx(a.initial_area).epsilon(1e-14));
  std::uint32_t cells_in_fragments = 0;
  for (const auto& f : a.fragments) cells_in_fragments += f.cell_count;
  CHECK(cells_in_fragments == a.cells);
  // Bitwise the same run.
  REQUIRE(a.curve.size() == b.curve.size());
  bool identical = true;
  for (std::size_t k = 0; k < a.curve.size(); ++k)
    identical =
        identical && a.curve[k].force == b.curve[k].force && a.curve[k].approach == b.curve[k].approach;
  CHECK(identical);
  CHECK(a.peak_force == b.peak_force);
  // Another seed is another tessellation.
  crushing_spec other = s;
  other.seed = 3;
  CHECK(run_crushing(other).peak_force != a.peak_force);
}

TEST_CASE("rigid fragments crush at the peak force of the cell-level solve") {
  // The whole 30-seed comparison is in docs/validation.md ("Rigid fragments"): 29 seeds identical,
  // the last within 0.23 %. The platens' prescribed approach cannot be met by a rigid particle, so
  // the fragment unlocks at first contact and the step is solved again from the same warm start as
  // the cell-level solve; relocking in the load-free intervals is what may still differ.
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    crushing_spec s;
    s.seed = seed;
    crushing_spec rigid = s;
    rigid.fragments = solver::fragment_mode::rigid;
    const auto a = run_crushing(s), b = run_crushing(rigid);
    REQUIRE(a.approach_at_split > 0);
    CHECK(b.approach_at_split > 0);
    CHECK(b.peak_force == doctest::Approx(a.peak_force).epsilon(0.02));
  }
}

TEST_CASE(
    "under a ramped load the platens carry the load until the particle splits, at a strength that scales "
    "with C_n") {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    crushing_spec s;
    s.seed = seed;
    s.loading = scenarios::crushing_loading::force;
    const auto [a, b] = crush_at_c_n_and_twice(s);
    // Quasi-static until the particle yields: the guided platen rests on it, so each platen's
    // force is the applied load (the solver's tolerance, 1e-6, bounds the difference), up to half
    // the peak.
    int checked = 0;
    for (const auto& sample : a.curve) {
      if (sample.load > 0.5 * a.peak_force) break;
      CHECK(sample.force_upper == doctest::Approx(sample.load).epsilon(1e-4));
      CHECK(sample.force_lower == doctest::Approx(sample.load).epsilon(1e-4));
      ++checked;
    }
    CHECK(checked > 50);
    CHECK(strength(a, s) > 1.0);
    CHECK(strength(a, s) < 20.0);
    // The load fails the particle: the peak is the load within two load steps (the platen's inertia
    // at the failing step).
    CHECK(a.load_at_split >= a.peak_force - 2 * s.load_step * s.c_n * s.diameter);
    // The load grows in units of C_n D, so twice C_n gives the same steps at twice the forces.
    CHECK(b.peak_force / a.peak_force == doctest::Approx(2.0).epsilon(0.02));
  }
}

TEST_CASE("under a ramped load rigid fragments reach the cell-level strength, with only a region released") {
  // The cells at the platens yield long before the particle fails; releasing them (and one ring of
  // neighbours) keeps the rest rigid, and every locked part is still checked exactly, so the load
  // that splits the particle is the cell-level one to within a load step or two (where the
  // indeterminate internal impulses differ).
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    crushing_spec s;
    s.seed = seed;
    s.loading = scenarios::crushing_loading::force;
    crushing_spec region = s, whole = s;
    region.fragments = whole.fragments = solver::fragment_mode::rigid;
    whole.release_region = false;
    const auto a = run_crushing(s), b = run_crushing(region), c = run_crushing(whole);
    REQUIRE(a.approach_at_split > 0);
    REQUIRE(b.approach_at_split > 0);
    REQUIRE(c.approach_at_split > 0);
    const double step = s.load_step * s.c_n * s.diameter;
    CHECK(std::abs(b.peak_force - a.peak_force) <= 3 * step);
    CHECK(std::abs(c.peak_force - a.peak_force) <= 3 * step);
    // Some step before the split had part of the particle locked and part of it released.
    bool partly = false;
    for (const auto& sample : b.curve)
      if (sample.broken_points == 0 && sample.locked_cells > 0 && sample.locked_cells < b.cells)
        partly = true;
    CHECK(partly);
  }
}

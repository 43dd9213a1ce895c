// Side merging of the rigid-fragment solve (solver/side_merge.hpp): the points of one straight
// side between two rigid bodies become its two ends with the same force and moment, and the
// solved end impulses spread back over the points.
#include "cdbcm/solver/side_merge.hpp"

#include <doctest/doctest.h>

#include <vector>

#include "cdbcm/laws/signorini_coulomb.hpp"

using namespace cdbcm;
using namespace cdbcm::solver;

namespace {
// Body 0 (a block resting on body 1) and body 1; points along y = 0 at x = xs, normal +y from 1 to
// 0. The point at index `flipped` is written the other way round (i = 1, j = 0, normal -y).
struct side_scene {
  std::vector<contact_row> rows;
  std::vector<laws::signorini_coulomb::point_state> states;
  std::vector<laws::contact_status> status;
  std::vector<std::uint32_t> origin;
  std::vector<geometry::vec2> positions;
  std::vector<body::body_velocity> bodies{{0.1, -0.2, 0.3, 1.0 / 2, 1.0 / 0.4},
                                          {0, 0, 0, 1.0 / 5, 1.0 / 0.9}};
  // slope: the points lie on y = slope x, a side tilted against the normal's reference edge (the
  // narrow phase puts points on either body within the gap); ratio: per point r_t / r_n (0.3 if
  // empty).
  side_scene(const std::vector<double>& xs, const std::vector<double>& r_n, int flipped, double slope = 0,
             const std::vector<double>& ratio = {}) {
    const geometry::vec2 x0(0.1, 0.5), x1(-0.2, -0.6);
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const bool flip = static_cast<int>(k) == flipped;
      const geometry::vec2 xc(xs[k], slope * xs[k]), n = flip ? geometry::vec2(0, -1) : geometry::vec2(0, 1);
      const geometry::vec2 t(-n.y(), n.x());
      contact_row c;
      c.i = flip ? 1 : 0;
      c.j = flip ? 0 : 1;
      c.nx = n.x();
      c.ny = n.y();
      const geometry::vec2 xi = flip ? x1 : x0, xj = flip ? x0 : x1;
      c.rti = geometry::cross(xc - xi, t);
      c.rni = geometry::cross(xc - xi, n);
      c.rtj = geometry::cross(xc - xj, t);
      c.rnj = geometry::cross(xc - xj, n);
      set_delassus_block(c, bodies[c.i], bodies[c.j]);
      c.r_n = r_n[k];
      c.r_t = (ratio.empty() ? 0.3 : ratio[k]) * r_n[k];
      rows.push_back(c);
      states.push_back({0.4});
      status.push_back(laws::contact_status::stick);
      origin.push_back(static_cast<std::uint32_t>(k));
      positions.push_back(xc);
    }
  }
  // Force (x, y) and moment about the origin that the rows' impulses put on body 0.
  std::array<double, 3> load_on_0(const std::vector<contact_row>& rs) const {
    std::array<double, 3> f{0, 0, 0};
    for (std::size_t k = 0; k < rs.size(); ++k) {
      const contact_row& c = rs[k];
      const geometry::vec2 n(c.nx, c.ny), t(-c.ny, c.nx);
      geometry::vec2 p = c.r_n * n + c.r_t * t;
      if (c.i != 0) p = -p;
      const geometry::vec2 x = positions[origin[k]];
      f[0] += p.x();
      f[1] += p.y();
      f[2] += geometry::cross(x, p);
    }
    return f;
  }
};

// Merges scene s with the frictional law and the tests' tolerances.
void merge_scene(side_merge& m, side_scene& s) {
  m.merge(
      s.rows, s.states, s.status, s.origin, s.positions, std::span<body::body_velocity>(s.bodies),
      laws::signorini_coulomb{}, [](std::uint32_t) { return true; }, 1e-9, 1e-5);
}

// The rows of the unmerged problem `original` with the impulses m spreads back from the merged
// scene; `status` gets the spread statuses.
std::vector<contact_row> spread_back(const side_merge& m, const side_scene& merged,
                                     const std::vector<contact_row>& original,
                                     std::vector<laws::contact_status>& status) {
  std::vector<contact_row> spread = original;
  status.assign(original.size(), laws::contact_status::open);
  for (std::size_t k = 0; k < merged.rows.size(); ++k) {
    spread[merged.origin[k]].r_t = merged.rows[k].r_t;
    spread[merged.origin[k]].r_n = merged.rows[k].r_n;
  }
  m.spread(merged.rows, merged.status, spread, status);
  return spread;
}

// Merging the spread impulses of `whole` again gives the same two ends (the warm start survives).
void check_merges_back_to(side_scene& whole, const std::vector<contact_row>& ends) {
  side_merge again;
  merge_scene(again, whole);
  REQUIRE(whole.rows.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(whole.rows[k].r_n == doctest::Approx(ends[k].r_n).epsilon(1e-12));
    CHECK(whole.rows[k].r_t == doctest::Approx(ends[k].r_t).epsilon(1e-12));
  }
}
}  // namespace

TEST_SUITE("solver/side_merge") {
  TEST_CASE("five points of one side: two ends with the same force and moment, velocities unchanged") {
    side_scene s({-0.4, -0.1, 0.05, 0.2, 0.4}, {1.0, 0.5, 0.2, 0.7, 0.3}, 2);
    const auto before = s.load_on_0(s.rows);
    const std::vector<body::body_velocity> v0 = s.bodies;
    const std::vector<contact_row> original = s.rows;
    side_merge m;
    merge_scene(m, s);
    CHECK(m.sides() == 1);
    CHECK(m.removed_points() == 3);
    REQUIRE(s.rows.size() == 2);
    const auto after = s.load_on_0(s.rows);
    for (int x = 0; x < 3; ++x) CHECK(after[x] == doctest::Approx(before[x]).epsilon(1e-12));
    for (std::size_t b = 0; b < 2; ++b) {
      CHECK(s.bodies[b].vx == doctest::Approx(v0[b].vx).epsilon(1e-12));
      CHECK(s.bodies[b].vy == doctest::Approx(v0[b].vy).epsilon(1e-12));
      CHECK(s.bodies[b].omega == doctest::Approx(v0[b].omega).epsilon(1e-12));
    }
    // Spread back: every point gets a nonnegative share, the side's force and moment kept, and the
    // tangential impulse in proportion (inside each point's cone).
    std::vector<laws::contact_status> status;
    const std::vector<contact_row> spread = spread_back(m, s, original, status);
    side_scene whole({-0.4, -0.1, 0.05, 0.2, 0.4}, {0, 0, 0, 0, 0}, 2);
    for (std::size_t k = 0; k < spread.size(); ++k) {
      CHECK(spread[k].r_n >= 0);
      CHECK(std::abs(spread[k].r_t) <= 0.4 * spread[k].r_n + 1e-15);
      CHECK(status[k] == laws::contact_status::stick);
      whole.rows[k].r_t = spread[k].r_t;
      whole.rows[k].r_n = spread[k].r_n;
    }
    const auto spread_load = whole.load_on_0(whole.rows);
    for (int x = 0; x < 3; ++x) CHECK(spread_load[x] == doctest::Approx(before[x]).epsilon(1e-12));
    check_merges_back_to(whole, s.rows);
  }

  TEST_CASE(
      "a tilted side: the spread keeps the tangential impulses' moment, so merging it again gives the same "
      "ends") {
    // On y = 0.02 x the tangential impulses have moment arms that vary along the side. With one
    // ratio r_t / r_n the ends are parallel and the proportional spread keeps the moment; with
    // another ratio near end B a proportional spread would move it, and the ends keep theirs.
    const std::vector<double> xs{-0.4, -0.1, 0.05, 0.2, 0.4};
    for (const bool parallel : {true, false}) {
      CAPTURE(parallel);
      const double far_ratio = parallel ? 0.3 : 0.1;
      const std::vector<double> rn{1.0, 0.8, 0.7, 0.9, 1.1}, ratio{0.3, 0.3, 0.3, far_ratio, far_ratio};
      side_scene s(xs, rn, 2, 0.02, ratio);
      const auto before = s.load_on_0(s.rows);
      const std::vector<contact_row> original = s.rows;
      side_merge m;
      merge_scene(m, s);
      REQUIRE(m.removed_points() == 3);
      std::vector<laws::contact_status> status;
      const std::vector<contact_row> spread = spread_back(m, s, original, status);
      side_scene whole(xs, {0, 0, 0, 0, 0}, 2, 0.02);
      double interior = 0;
      for (std::size_t k = 0; k < spread.size(); ++k) {
        CHECK(spread[k].r_n >= 0);
        CHECK(std::abs(spread[k].r_t) <= 0.4 * spread[k].r_n + 1e-15);
        if (k != 0 && k + 1 != spread.size()) interior += spread[k].r_n;
        whole.rows[k].r_t = spread[k].r_t;
        whole.rows[k].r_n = spread[k].r_n;
      }
      if (parallel)
        CHECK(interior > 0.5);
      else
        CHECK(interior == 0);
      const auto spread_load = whole.load_on_0(whole.rows);
      for (int x = 0; x < 3; ++x) CHECK(spread_load[x] == doctest::Approx(before[x]).epsilon(1e-12));
      check_merges_back_to(whole, s.rows);
    }
  }

  TEST_CASE("no merge off the line, across a gap sign, with another law, or for fewer than three points") {
    const std::vector<double> xs{-0.4, -0.1, 0.05, 0.2, 0.4}, rn{1, 1, 1, 1, 1};
    const auto merged = [](side_scene& s) {
      side_merge m;
      merge_scene(m, s);
      return m.removed_points();
    };
    side_scene off(xs, rn, -1);
    off.positions[2] = {0.05, 1e-3};  // 1e-3 above the line: beyond 1e-9 of the side's extent
    CHECK(merged(off) == 0);
    side_scene gaps(xs, rn, -1);
    gaps.rows[1].gap = 1e-6;  // one point open, the others closed: the offsets are not affine
    CHECK(merged(gaps) == 0);
    side_scene mu(xs, rn, -1);
    mu.states[3].mu = 0.5;  // one point of another friction coefficient stays out, the rest merge
    CHECK(merged(mu) == 2);
    side_scene two({-0.4, 0.4}, {1, 1}, -1);
    CHECK(merged(two) == 0);
  }
}

#include "cdbcm/contact/polygon_half_plane.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "polygon_fixture.hpp"

using cdbcm::contact::collide_polygon_half_plane;
using cdbcm::contact::contact_point;
using cdbcm::geometry::vec2;
using cdbcm::test::box;

TEST_SUITE("contact/polygon_half_plane") {
  TEST_CASE("a flat face on the floor gives its two end vertices at the exact gap") {
    const double g = 1e-4, alert = 1e-3;
    const auto sq = box(-1, g, 1, 2 + g);
    std::vector<contact_point> out;
    REQUIRE(collide_polygon_half_plane(sq.view(), {0, 0}, {0, 1}, alert, out) == 2);
    CHECK(out[0].position == vec2(-1, g));
    CHECK(out[1].position == vec2(1, g));
    for (const auto& p : out) {
      CHECK(p.gap == g);
      CHECK(p.normal == vec2(0, 1));
    }
    CHECK(out[0].feature == 0);
    CHECK(out[1].feature == 1);
  }

  TEST_CASE("a square lying on an incline of normal (-0.6, 0.8): both bottom corners at gap g") {
    const vec2 n(-0.6, 0.8), t(0.8, 0.6), p0(3, -2);
    const double g = 2.5e-3, side = 0.4, alert = 1e-2;
    const vec2 c0 = p0 + g * n + 1.5 * t;
    const cdbcm::test::world_polygon sq{c0, c0 + side * t, c0 + side * (t + n), c0 + side * n};
    std::vector<contact_point> out;
    REQUIRE(collide_polygon_half_plane(sq.view(), p0, n, alert, out) == 2);
    for (const auto& p : out) {
      // Coordinates ~3 m: a few roundings of 4e-16 m each.
      CHECK(std::abs(p.gap - g) < 1e-14);
      CHECK(p.normal == n);
    }

    // Corner-down: the square turned by 0.3 rad about its lowest corner touches with one vertex.
    const auto tilted = sq.transformed(-c0, 0).transformed(c0, 0.3);
    out.clear();
    REQUIRE(collide_polygon_half_plane(tilted.view(), p0, n, alert, out) == 1);
    CHECK(std::abs(out[0].gap - g) < 1e-14);
    CHECK(out[0].feature == 0);
  }

  TEST_CASE("penetration gives a negative gap, vertices beyond the alert distance are skipped") {
    const auto sq = box(0, -0.01, 1, 1);
    std::vector<contact_point> out;
    REQUIRE(collide_polygon_half_plane(sq.view(), {0, 0}, {0, 1}, 0.5, out) == 2);
    CHECK(out[0].gap == doctest::Approx(-0.01).epsilon(1e-14));
    // The wall at x = 2 facing -x: the right face is 1 m away, the left face 2 m.
    out.clear();
    CHECK(collide_polygon_half_plane(sq.view(), {2, 0}, {-1, 0}, 1.5, out) == 2);
    CHECK(out[0].gap == doctest::Approx(1).epsilon(1e-14));
    CHECK(collide_polygon_half_plane(sq.view(), {2, 0}, {-1, 0}, 0.999, out) == 0);
  }

  TEST_CASE("invalid input is rejected with the field named") {
    const auto sq = box(0, 0, 1, 1);
    std::vector<contact_point> out;
    auto message = [&](vec2 p0, vec2 n, double alert) {
      try {
        collide_polygon_half_plane(sq.view(), p0, n, alert, out);
      } catch (const cdbcm::input_error& e) {
        return std::string(e.what());
      }
      return std::string();
    };
    CHECK(message({0, 0}, {0, 2}, 0.1).find("|n_w|") != std::string::npos);
    CHECK(message({0, 0}, {0, 0}, 0.1).find("|n_w|") != std::string::npos);
    CHECK(message({0, 0}, {0, 1}, -1).find("alert_distance") != std::string::npos);
    CHECK(message({0, INFINITY}, {0, 1}, 0.1).find("p0.y") != std::string::npos);
    CHECK(out.empty());
  }
}

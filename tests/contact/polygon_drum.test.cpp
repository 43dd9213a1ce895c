#include "cdbcm/contact/polygon_drum.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/random.hpp"
#include "polygon_fixture.hpp"

using cdbcm::contact::collide_polygon_drum;
using cdbcm::contact::contact_point;
using cdbcm::geometry::vec2;
using cdbcm::test::box;

TEST_SUITE("contact/polygon_drum") {
  TEST_CASE("square inside a circle: the two bottom corners at the exact gap, normals towards the centre") {
    // Drum of radius 5 m; the bottom corners sit at radius 4.9 = 5 - 0.1 on the 3-4-5 directions.
    const double radius = 5, alert = 0.2;
    for (const vec2& center : {vec2(0, 0), vec2(1.5, -2.25)}) {
      const auto sq = box(-2.94, -3.92, 2.94, 1.96).transformed(center, 0);
      std::vector<contact_point> out;
      REQUIRE(collide_polygon_drum(sq.view(), center, radius, alert, out) == 2);
      REQUIRE(out.size() == 2);
      for (const auto& p : out) {
        CHECK(p.gap == doctest::Approx(0.1).epsilon(1e-14));
        const vec2 expected_normal = p.feature == 0 ? vec2(0.6, 0.8) : vec2(-0.6, 0.8);
        CHECK((p.normal - expected_normal).norm() < 1e-15);
        CHECK((p.position - sq.vertices[p.feature]).norm() == 0);
      }
      CHECK(out[0].feature == 0);
      CHECK(out[1].feature == 1);
    }
  }

  TEST_CASE("every vertex within the alert distance, and only those, with g = R - |p - c|") {
    cdbcm::rng g(3);
    const vec2 center(0.2, -0.1);
    const double radius = 0.075, alert = 50e-6;
    int found = 0;
    for (int trial = 0; trial < 500; ++trial) {
      // A pentagon near the wall, sometimes poking through it.
      const double angle = g.uniform(0, 6.3), d = 0.8e-3;
      const double reach = radius - 0.5 * d + g.uniform(-2e-4, 1e-4);
      const auto cell = cdbcm::test::world_polygon(cdbcm::geometry::regular_polygon(
          5, d, g.uniform(0, 6.3), center + reach * vec2(std::cos(angle), std::sin(angle))));
      std::vector<contact_point> out(1);  // the function appends: existing entries stay
      const int n = collide_polygon_drum(cell.view(), center, radius, alert, out);
      REQUIRE(out.size() == static_cast<std::size_t>(n) + 1);
      int expected = 0;
      for (std::size_t k = 0; k < 5; ++k) {
        const vec2 r = cell.vertices[k] - center;
        if (radius - r.norm() < alert) ++expected;
      }
      CHECK(n == expected);
      for (std::size_t k = 1; k < out.size(); ++k) {
        const auto& p = out[k];
        const vec2 r = p.position - center;
        // Coordinates ~0.1 m: one rounding is ~1e-17 m.
        CHECK(std::abs(p.gap - (radius - r.norm())) < 1e-16);
        CHECK((p.normal + r / r.norm()).norm() < 1e-15);
        CHECK(p.position == cell.vertices[p.feature]);
        ++found;
      }
    }
    CHECK(found > 200);
  }

  TEST_CASE("invalid input is rejected with the field named") {
    const auto sq = box(0, 0, 1, 1);
    std::vector<contact_point> out;
    auto message = [&](vec2 c, double r, double alert) {
      try {
        collide_polygon_drum(sq.view(), c, r, alert, out);
      } catch (const cdbcm::input_error& e) {
        return std::string(e.what());
      }
      return std::string();
    };
    CHECK(message({0, 0}, 0, 0.1).find("radius") != std::string::npos);
    CHECK(message({0, 0}, -1, 0.1).find("radius") != std::string::npos);
    CHECK(message({0, 0}, 5, -0.1).find("alert_distance") != std::string::npos);
    CHECK(message({NAN, 0}, 5, 0.1).find("center.x") != std::string::npos);
    CHECK(out.empty());
  }
}

// A downstream program: builds a pentagon through the public headers and checks its area.
#include <cdbcm/geometry/regular_polygon.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>

int main() {
  const double diameter = 2.5e-3;
  const auto pentagon = cdbcm::geometry::regular_polygon(5, diameter);
  const double r = diameter / 2;
  const double expected = 2.5 * r * r * std::sin(2 * std::numbers::pi / 5);
  const double error = std::abs(pentagon.area() - expected) / expected;
  std::printf("pentagon area %.6e m^2 (relative error %.1e)\n", pentagon.area(), error);
  return error < 1e-12 ? 0 : 1;
}

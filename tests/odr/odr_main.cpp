// Links odr_a.cpp and odr_b.cpp together and checks that both ran the same simulation: the linker
// keeps one copy of every inline definition, so the two must agree bit for bit.
#include <cstdio>

#include "odr_functions.hpp"

int main() {
  const double a = cdbcm_odr::drop_square_in_a();
  const double b = cdbcm_odr::drop_square_in_b();
  if (!(a > 0) || a != b) {
    std::fprintf(stderr, "odr: translation units disagree (%.17g vs %.17g)\n", a, b);
    return 1;
  }
  std::printf("odr: both translation units ran, kinetic energy %.17g J/m\n", a);
  return 0;
}

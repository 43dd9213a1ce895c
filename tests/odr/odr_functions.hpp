#pragma once
// One function per translation unit of the ODR test, so that main() depends on both objects.

namespace cdbcm_odr {
double drop_square_in_a();
double drop_square_in_b();
}  // namespace cdbcm_odr

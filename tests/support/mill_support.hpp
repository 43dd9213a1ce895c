#pragma once
// The small mill the mill tests build: a 4 cm drum at the paper's Froude number with about 20
// pentagons of 2-3 mm and two 8 mm balls, time step 5e-5 s, settling for at most 0.3 s, the
// cell-level solve at tolerance 1e-3 with a 200-sweep cap.
#include "cdbcm/mill/mill_config.hpp"

namespace cdbcm::testing {

inline mill::mill_config small_mill() {
  mill::mill_config c = mill::preset("demo");
  c.drum.diameter = 0.04;
  c.powder.area = 20 * 3.566e-6;
  c.balls.diameter = 0.008;
  c.balls.count = 2;
  c.output.settle_max_time = 0.3;
  c.numerics.time_step = 5e-5;
  // The numerics the mill tests' expectations were set with (the demo preset's before it moved to
  // the converged solve with rigid fragments): each test that needs the other solve says so.
  c.numerics.tolerance = 1e-3;
  c.numerics.max_iterations = 200;
  c.numerics.fragments = "cells";
  return c;
}

}  // namespace cdbcm::testing

#pragma once
// Module header: every public header of cdbcm/contact/, contact detection: broad phase (grid, Verlet list)
// and the narrow phases. Kept complete by tests/static/umbrella_check.cmake.

#include "cdbcm/contact/broad_phase.hpp"
#include "cdbcm/contact/contact_point.hpp"
#include "cdbcm/contact/polygon_drum.hpp"
#include "cdbcm/contact/polygon_half_plane.hpp"
#include "cdbcm/contact/polygon_polygon.hpp"
#include "cdbcm/contact/polygon_view.hpp"

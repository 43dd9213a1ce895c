#pragma once
// Module header: every public header of cdbcm/geometry/, convex polygons, clipping, intersection, smallest
// enclosing circle, Boost.Geometry registration. Kept complete by tests/static/umbrella_check.cmake.

#include "cdbcm/geometry/aabb.hpp"
#include "cdbcm/geometry/boost_adapt.hpp"
#include "cdbcm/geometry/clip.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/enclosing_circle.hpp"
#include "cdbcm/geometry/intersection.hpp"
#include "cdbcm/geometry/regular_polygon.hpp"
#include "cdbcm/geometry/vec.hpp"

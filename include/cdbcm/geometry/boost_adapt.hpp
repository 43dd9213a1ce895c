#pragma once
// Boost.Geometry registration of cdbcm's geometry types, all in one place:
//  - vec2 (Eigen::Matrix<double, 2, 1>) is a 2D cartesian point (coordinates in m);
//  - convex_polygon is a read-only, counter-clockwise, OPEN ring (no repeated closing vertex),
//    so that bg::area, bg::centroid, bg::within, bg::intersects ... take it as is.
// Also the editable ring type `ring` and the conversions to and from convex_polygon.
// For polygon-polygon overlays prefer cdbcm::geometry::intersect (intersection.hpp): Boost 1.74
// rescales overlay inputs to an integer grid, which costs about 8 digits of accuracy.
//
// Registering a type with Boost.Geometry means specialising its traits (tag, coordinate_type,
// coordinate_system, dimension, access for points; tag, point_order, closure for rings) and making
// the ring a Boost.Range (iterator metafunctions). Doing it in a single header keeps the
// specialisations from being seen in some translation units and not others (an ODR hazard).
// Note that the point registration applies to every Eigen::Vector2d of the program.

// Boost 1.74's math constants, pulled in by Boost.Geometry, include a header that Boost itself
// deprecated and prints a #pragma message in every translation unit; silence only that include.
#ifndef BOOST_ALLOW_DEPRECATED_HEADERS
#define BOOST_ALLOW_DEPRECATED_HEADERS
#define CDBCM_UNDEF_BOOST_ALLOW_DEPRECATED_HEADERS
#endif
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/ring.hpp>
#include <boost/geometry/policies/robustness/no_rescale_policy.hpp>
#include <boost/mpl/int.hpp>
#include <boost/range/iterator.hpp>
#ifdef CDBCM_UNDEF_BOOST_ALLOW_DEPRECATED_HEADERS
#undef BOOST_ALLOW_DEPRECATED_HEADERS
#undef CDBCM_UNDEF_BOOST_ALLOW_DEPRECATED_HEADERS
#endif
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/detail/ring_cleanup.hpp"
#include "cdbcm/geometry/vec.hpp"

/// \cond BOOST_GEOMETRY_REGISTRATION
// Registration of vec2 as a Boost.Geometry point and convex_polygon as an open, counter-clockwise
// ring: implementation detail of the clipping and intersection functions, left out of the API
// reference.
namespace boost::geometry::traits {

template <>
struct tag<cdbcm::geometry::vec2> {
  using type = point_tag;
};
template <>
struct coordinate_type<cdbcm::geometry::vec2> {
  using type = double;
};
template <>
struct coordinate_system<cdbcm::geometry::vec2> {
  using type = cs::cartesian;
};
template <>
struct dimension<cdbcm::geometry::vec2> : boost::mpl::int_<2> {};
template <std::size_t Dimension>
struct access<cdbcm::geometry::vec2, Dimension> {
  static_assert(Dimension < 2, "vec2 has two coordinates");
  static double get(const cdbcm::geometry::vec2& p) { return p[Dimension]; }
  static void set(cdbcm::geometry::vec2& p, double value) { p[Dimension] = value; }
};

template <>
struct tag<cdbcm::geometry::convex_polygon> {
  using type = ring_tag;
};
template <>
struct point_order<cdbcm::geometry::convex_polygon> {
  static const order_selector value = counterclockwise;
};
template <>
struct closure<cdbcm::geometry::convex_polygon> {
  static const closure_selector value = open;
};

}  // namespace boost::geometry::traits

namespace boost {

// convex_polygon only exposes const iteration: it is a read-only ring, and even a non-const
// polygon iterates with const iterators, so that Boost can never break its invariants.
template <>
struct range_mutable_iterator<cdbcm::geometry::convex_polygon> {
  using type = std::vector<cdbcm::geometry::vec2>::const_iterator;
};
template <>
struct range_const_iterator<cdbcm::geometry::convex_polygon> {
  using type = std::vector<cdbcm::geometry::vec2>::const_iterator;
};

}  // namespace boost
/// \endcond

namespace cdbcm::geometry {

/// An editable counter-clockwise open ring (std::vector<vec2> underneath), for Boost.Geometry outputs.
using ring = boost::geometry::model::ring<vec2, /*clockwise*/ false, /*closed*/ false>;

/// The vertices of p as a ring (counter-clockwise, open).
inline ring to_ring(const convex_polygon& p) {
  return ring(p.begin(), p.end());
}

/// A convex polygon from a ring of either orientation, closed or open: the closing vertex is
/// dropped, the orientation corrected, and consecutive near-duplicate vertices (closer than
/// convex_polygon::relative_tolerance times the ring's size) and collinear vertices removed.
/// Throws input_error if what remains is not a valid convex polygon (fewer than 3 vertices, zero
/// area, a reflex vertex, a NaN coordinate).
inline convex_polygon from_ring(const ring& r) {
  for (std::size_t k = 0; k < r.size(); ++k)
    if (!is_finite(r[k]))
      throw input_error(std::string("ring point ") + std::to_string(k), "coordinate is NaN or infinite");
  ring oriented = r;
  boost::geometry::correct(oriented);  // reverses a clockwise ring; an open ring stays open
  std::vector<vec2> v = std::move(static_cast<std::vector<vec2>&>(oriented));
  const double tolerance = convex_polygon::relative_tolerance * detail::extent_of(v);
  // A reflex vertex must reach the constructor, which reports it, instead of being removed.
  detail::clean_ring(v, tolerance, /*drop_reflex=*/false);
  return convex_polygon(std::move(v));
}

}  // namespace cdbcm::geometry

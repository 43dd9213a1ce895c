#pragma once
// Polygon/polygon narrow phase (physics.md §3.2): the separating-axis test over the edge normals of
// both convex polygons, then reference/incident edge clipping, giving 0, 1 or 2 contact points.
//
//  1. For every edge k of a polygon P, s_k = min over the other polygon's vertices q of (q - p_k).n_k.
//     The largest s_k over both polygons is (minus) the penetration depth when they overlap and a lower
//     bound of their distance when they are apart, so s_k > d_alert on any edge proves there is no
//     contact. The reference edge is the one with the largest s_k; a bias of 1e-3 of the smaller
//     polygon's size keeps last step's reference face while it stays nearly as good, because a flip
//     changes every feature key and throws the warm start away (physics.md §8.7).
//  2. The incident edge is the edge of the other polygon whose normal is most anti-parallel to the
//     reference normal n; it holds the other polygon's deepest vertex along -n. Its two ends are clipped
//     against the two side lines through the ends of the reference edge.
//  3. Each clipped point p gets g = (p - p_ref).n and is kept if g < d_alert; x_c = p lies on the
//     incident body (the candidate i), n points from the reference body (the antagonist j) to it.
//     When the two edges face each other (|n_inc + n| <= 1e-2) both ends are kept as soon as one is
//     within the alert distance: a side-side contact is always the two ends of the overlap of the two
//     facing edges, so the count does not flicker while the faces rock.
//  The deeper end of the incident edge (its polygon's support point along -n, whose gap is the SAT
//  separation) is always inside the side lines when the polygons overlap. When they are apart it may
//  fall outside them, near a corner (vertex-vertex): unless the edges face each other it is then kept
//  unclipped, so that the gap never exceeds the distance. When the whole incident edge misses the side
//  lines, the one point is that deeper end (or, with both ends level, the end nearer the side lines).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "cdbcm/contact/contact_point.hpp"
#include "cdbcm/contact/polygon_view.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::contact {

/// The contact between two polygons: 0, 1 or 2 points sharing one normal.
struct pair_manifold {
  int count = 0;  ///< 0, 1 or 2 points
  bool first_is_candidate =
      false;  ///< true if polygon a (first argument) is the candidate i (n points towards a)
  /// The points; only the first `count` are meaningful.
  contact_point points[2];
  int reference_edge = -1;         ///< edge of the reference polygon whose normal is n, for hysteresis
  bool reference_on_first = true;  ///< true if that edge belongs to polygon a
};

/// Dimensionless tolerances of the polygon/polygon narrow phase (physics.md §3.2 and §9).
struct polygon_contact_settings {
  /// Bias towards last step's reference face, relative to the smaller polygon's size (dimensionless).
  double reference_bias = 1e-3;
  /// Two edges are "facing" (side-side contact) when |n_incident + n| <= this (dimensionless, ~ rad).
  double parallel_tolerance = 1e-2;
};

/// Feature key of a polygon/polygon contact point, 32 bits from least significant:
///   bit  0      side: for a clipped point, the side line it lies on (0 through reference vertex k,
///               1 through vertex k+1); 0 for an incident vertex;
///   bit  1      kind: 0 = an incident vertex, 1 = the incident edge cut by a side line;
///   bit  2      1 if the second polygon (b) is the reference;
///   bits 3-16   the incident vertex (kind 0) or incident edge (kind 1) index;
///   bits 17-31  the reference edge index.
/// A point that is an incident vertex is keyed by that vertex rather than by the incident edge, so that
/// a corner resting on a face keeps its key when the two edges around the corner trade places as the
/// incident edge. The two points of a side-side contact are both keyed as kind 1 with the incident
/// edge and the end of the overlap they sit at (side 1 towards reference vertex k+1, side 0 towards k).
struct polygon_feature {
  /// Edge of the reference polygon whose normal is the contact normal.
  int reference_edge = 0;
  int incident_index = 0;  ///< vertex index (kind 0) or edge index (kind 1) on the incident polygon
  bool clipped = false;    ///< kind bit
  int side = 0;            ///< side bit
  /// True if the reference edge belongs to the second polygon (b).
  bool reference_on_second = false;

  /// Largest incident index that fits its 14 bits.
  static constexpr int max_incident_index = (1 << 14) - 1;
  /// Largest reference edge index that fits its 15 bits.
  static constexpr int max_reference_edge = (1 << 15) - 1;

  /// The 32-bit key laid out as above.
  constexpr std::uint32_t pack() const {
    return static_cast<std::uint32_t>(side & 1) | (static_cast<std::uint32_t>(clipped) << 1) |
           (static_cast<std::uint32_t>(reference_on_second) << 2) |
           (static_cast<std::uint32_t>(incident_index) << 3) |
           (static_cast<std::uint32_t>(reference_edge) << 17);
  }
  /// The fields of a key made by pack().
  static constexpr polygon_feature unpack(std::uint32_t key) {
    polygon_feature f;
    f.side = static_cast<int>(key & 1u);
    f.clipped = ((key >> 1) & 1u) != 0;
    f.reference_on_second = ((key >> 2) & 1u) != 0;
    f.incident_index = static_cast<int>((key >> 3) & 0x3FFFu);
    f.reference_edge = static_cast<int>(key >> 17);
    return f;
  }
};

namespace detail {

struct face_separation {
  double separation;  ///< largest s_k (m)
  std::size_t edge;   ///< the edge attaining it
};

/// s_k = min over inc's vertices q of (q - p_k).n_k (m): how far inc lies beyond the line of edge k of ref.
inline double edge_separation(const polygon_view& ref, std::size_t k, const polygon_view& inc) {
  const geometry::vec2 p = ref.vertices[k];
  const geometry::vec2 n = ref.normals[k];
  double s = std::numeric_limits<double>::infinity();
  for (const geometry::vec2& q : inc.vertices) s = std::min(s, (q - p).dot(n));
  return s;
}

/// The edge of ref with the largest separation; returns as soon as one exceeds `stop`, which already
/// proves the polygons farther apart than `stop`.
inline face_separation max_face_separation(const polygon_view& ref, const polygon_view& inc, double stop) {
  face_separation best{-std::numeric_limits<double>::infinity(), 0};
  for (std::size_t k = 0; k < ref.vertices.size(); ++k) {
    const double s = edge_separation(ref, k, inc);
    if (s > best.separation) {
      best = {s, k};
      if (s > stop) return best;
    }
  }
  return best;
}

/// A size scale of the polygon (m): the largest distance from vertex 0 to another vertex.
inline double polygon_size(const polygon_view& p) {
  double d2 = 0;
  for (const geometry::vec2& q : p.vertices) d2 = std::max(d2, (q - p.vertices[0]).squaredNorm());
  return std::sqrt(d2);
}

inline double edge_length(const polygon_view& p, std::size_t k) {
  return (p.vertices[(k + 1) % p.vertices.size()] - p.vertices[k]).norm();
}

struct reference_choice {
  bool on_first;
  std::size_t edge;
};

inline reference_choice choose_reference(const polygon_view& a, const polygon_view& b,
                                         const face_separation& fa, const face_separation& fb,
                                         const pair_manifold* previous, double reference_bias) {
  const double best = std::max(fa.separation, fb.separation);
  const double scale = std::min(polygon_size(a), polygon_size(b));
  if (previous != nullptr && previous->reference_edge >= 0) {
    const bool on_first = previous->reference_on_first;
    const polygon_view& ref = on_first ? a : b;
    const polygon_view& inc = on_first ? b : a;
    const auto edge = static_cast<std::size_t>(previous->reference_edge);
    if (edge < ref.vertices.size()) {
      const double tolerance = reference_bias * scale;
      if (edge_separation(ref, edge, inc) >= best - tolerance) return {on_first, edge};
      const face_separation& own = on_first ? fa : fb;
      if (own.separation >= best - tolerance) return {on_first, own.edge};
    }
  }
  // No history: the better axis, and on a tie (two parallel faces give the same separation up to
  // round-off) the longer reference edge, which clips the other one, then the first polygon. Neither
  // rule depends on the argument order unless everything is equal.
  const double tie = 1e-9 * scale;
  if (fa.separation > fb.separation + tie) return {true, fa.edge};
  if (fb.separation > fa.separation + tie) return {false, fb.edge};
  const double la = edge_length(a, fa.edge), lb = edge_length(b, fb.edge);
  if (lb > la * (1 + 1e-9)) return {false, fb.edge};
  return {true, fa.edge};
}

}  // namespace detail

/// Polygon/polygon contact (physics.md §3.2). Points with gap < alert_distance (m) are kept, and both
/// ends of a side-side contact once one is. `previous` (may be nullptr) is last step's manifold of this
/// pair, in the same argument order; it biases the choice of the reference face. Throws input_error for
/// a view with fewer than 3 vertices, mismatched normals, more vertices than the feature key holds, or
/// a negative or non-finite alert distance.
inline pair_manifold collide_polygons(const polygon_view& a, const polygon_view& b, double alert_distance,
                                      const pair_manifold* previous,
                                      const polygon_contact_settings& settings) {
  using geometry::vec2;
  detail::require_valid_view("polygon a", a);
  detail::require_valid_view("polygon b", b);
  require_non_negative("alert_distance", alert_distance);
  require_non_negative("settings.reference_bias", settings.reference_bias);
  require_non_negative("settings.parallel_tolerance", settings.parallel_tolerance);
  constexpr auto max_vertices = static_cast<std::size_t>(polygon_feature::max_incident_index) + 1;
  if (a.vertices.size() > max_vertices || b.vertices.size() > max_vertices)
    throw input_error("polygon",
                      "more than " + std::to_string(max_vertices) + " vertices do not fit the feature key");

  pair_manifold m;
  const detail::face_separation fa = detail::max_face_separation(a, b, alert_distance);
  if (fa.separation > alert_distance) return m;
  const detail::face_separation fb = detail::max_face_separation(b, a, alert_distance);
  if (fb.separation > alert_distance) return m;

  const detail::reference_choice choice =
      detail::choose_reference(a, b, fa, fb, previous, settings.reference_bias);
  const polygon_view& ref = choice.on_first ? a : b;
  const polygon_view& inc = choice.on_first ? b : a;
  m.first_is_candidate = !choice.on_first;
  m.reference_on_first = choice.on_first;
  m.reference_edge = static_cast<int>(choice.edge);

  const std::size_t n_ref = ref.vertices.size(), n_inc = inc.vertices.size();
  const std::size_t k = choice.edge;
  const vec2 v1 = ref.vertices[k];
  const vec2 n = ref.normals[k];
  const vec2 u = geometry::perp(n);  // along the reference edge, from v1 to v2
  const double len = (ref.vertices[(k + 1) % n_ref] - v1).dot(u);

  std::size_t e = 0;
  double most_anti = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < n_inc; ++j) {
    const double d = inc.normals[j].dot(n);
    if (d < most_anti) {
      most_anti = d;
      e = j;
    }
  }
  const std::size_t e1 = (e + 1) % n_inc;
  const vec2 w1 = inc.vertices[e], w2 = inc.vertices[e1];
  // Coordinates along u relative to v1. The incident edge runs against u (its normal has a negative
  // component along n), so t1 > t2 strictly and the clip below never divides by zero.
  const double t1 = (w1 - v1).dot(u), t2 = (w2 - v1).dot(u);

  polygon_feature base;
  base.reference_edge = static_cast<int>(k);
  base.reference_on_second = !choice.on_first;
  auto vertex_point = [&](const vec2& w, std::size_t index) {
    polygon_feature f = base;
    f.incident_index = static_cast<int>(index);
    return contact_point{w, n, (w - v1).dot(n), f.pack()};
  };
  auto clipped_point = [&](double s, int side) {
    polygon_feature f = base;
    f.incident_index = static_cast<int>(e);
    f.clipped = true;
    f.side = side;
    const vec2 p = w1 + s * (w2 - w1);
    return contact_point{p, n, (p - v1).dot(n), f.pack()};
  };

  const bool facing = (inc.normals[e] + n).norm() <= settings.parallel_tolerance;
  const double g1 = (w1 - v1).dot(n), g2 = (w2 - v1).dot(n);
  // The deeper end is the incident polygon's support point along -n: its gap is the SAT separation,
  // a lower bound of the distance. Two ends level within round-off count as level.
  const bool level = std::abs(g1 - g2) <= 1e-9 * len;
  const bool w1_deeper = g1 < g2;
  auto keep = [&](const contact_point& p) {
    if (p.gap < alert_distance) m.points[m.count++] = p;
  };

  if (t1 < 0 || t2 > len) {
    // The incident edge misses the slab of the reference edge: a corner meets a corner. Report the
    // deeper end, or with level ends the one nearer the slab.
    const bool use_w1 = level ? t1 < 0 : w1_deeper;
    keep(use_w1 ? vertex_point(w1, e) : vertex_point(w2, e1));
    return m;
  }

  contact_point p1 = t1 > len ? clipped_point((t1 - len) / (t1 - t2), 1) : vertex_point(w1, e);
  contact_point p2 = t2 < 0 ? clipped_point(t1 / (t1 - t2), 0) : vertex_point(w2, e1);
  if (!facing && !level) {
    // The deeper end lies in the slab whenever the polygons overlap (at the minimum translation the
    // touching point is on the reference edge), so it can only be cut off when they are apart, near a
    // corner. Its clipped image would then overestimate the distance; keep the vertex itself.
    if (w1_deeper && t1 > len) p1 = vertex_point(w1, e);
    if (!w1_deeper && t2 < 0) p2 = vertex_point(w2, e1);
  }
  const double overlap = std::min(t1, len) - std::max(t2, 0.0);
  if (overlap <= 1e-9 * len) {
    // The two ends coincide (faces touching at a single point): one constraint, not two copies of it.
    keep(p2.gap < p1.gap ? p2 : p1);
    return m;
  }

  if (facing && std::min(p1.gap, p2.gap) < alert_distance) {
    // Side-side: the two ends of the overlap are keyed by the edge pair and the end, whether an end
    // is an incident vertex or a clipped point. Aligned corners (stacked equal blocks) switch
    // between the two by round-off from one step to the next, which would lose the warm start.
    polygon_feature f = base;
    f.incident_index = static_cast<int>(e);
    f.clipped = true;
    f.side = 1;
    p1.feature = f.pack();
    f.side = 0;
    p2.feature = f.pack();
    m.points[m.count++] = p1;
    m.points[m.count++] = p2;
  } else {
    keep(p1);
    keep(p2);
  }
  return m;
}

inline pair_manifold collide_polygons(const polygon_view& a, const polygon_view& b, double alert_distance,
                                      const pair_manifold* previous = nullptr) {
  return collide_polygons(a, b, alert_distance, previous, polygon_contact_settings{});
}

}  // namespace cdbcm::contact

#pragma once
// A non-owning, world-space view of a convex polygon as the narrow phases read it: counter-clockwise
// vertices p_k and the outward unit normal n_k of every edge k (from p_k to p_{k+1}), so that
// n_k = (e_y, -e_x)/|e| with e = p_{k+1} - p_k, and the edge direction is z x n_k (physics.md §0).
// Normals are passed in rather than recomputed per pair: the body store computes them once per body
// and step, and every pair touching that body then sees exactly the same normals.

#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::contact {

/// A polygon as the narrow phase reads it: world vertices and edge normals, without copies.
struct polygon_view {
  std::span<const geometry::vec2> vertices;  ///< CCW vertices (m)
  std::span<const geometry::vec2> normals;   ///< outward unit normal of edge k, vertex k to k+1
};

/// Fills normals[k] with the outward unit normal of edge k of the CCW polygon `vertices`.
/// Throws input_error if the spans differ in size or an edge has zero length.
inline void compute_edge_normals(std::span<const geometry::vec2> vertices,
                                 std::span<geometry::vec2> normals) {
  if (normals.size() != vertices.size())
    throw input_error("normals", "size " + std::to_string(normals.size()) + " differs from the " +
                                     std::to_string(vertices.size()) + " vertices");
  const std::size_t n = vertices.size();
  for (std::size_t k = 0; k < n; ++k) {
    const geometry::vec2 e = vertices[(k + 1) % n] - vertices[k];
    const double len = e.norm();
    if (!(len > 0)) throw input_error("vertex " + std::to_string(k), "edge of zero length");
    normals[k] = geometry::vec2(e.y() / len, -e.x() / len);
  }
}

/// World-space vertices and normals of a body whose body-frame vertices and normals are given,
/// placed at `position` (m) with rotation `angle` (rad, CCW). Output spans must have the input sizes.
inline void transform_polygon(std::span<const geometry::vec2> body_vertices,
                              std::span<const geometry::vec2> body_normals, const geometry::vec2& position,
                              double angle, std::span<geometry::vec2> world_vertices,
                              std::span<geometry::vec2> world_normals) {
  if (body_normals.size() != body_vertices.size() || world_vertices.size() != body_vertices.size() ||
      world_normals.size() != body_vertices.size())
    throw input_error("transform_polygon",
                      "vertex and normal spans must all have size " + std::to_string(body_vertices.size()));
  const geometry::mat2 rot = geometry::rotation(angle);
  for (std::size_t k = 0; k < body_vertices.size(); ++k) {
    world_vertices[k] = rot * body_vertices[k] + position;
    world_normals[k] = rot * body_normals[k];
  }
}

namespace detail {
/// The checks every narrow phase runs on its polygon argument; `field` names it in the message.
inline void require_valid_view(const char* field, const polygon_view& p) {
  if (p.vertices.size() < 3)
    throw input_error(field, "needs at least 3 vertices, got " + std::to_string(p.vertices.size()));
  if (p.normals.size() != p.vertices.size())
    throw input_error(field, "has " + std::to_string(p.normals.size()) + " normals for " +
                                 std::to_string(p.vertices.size()) + " vertices");
}
}  // namespace detail

}  // namespace cdbcm::contact

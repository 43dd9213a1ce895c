#pragma once
// Dense placement of a ball-mill charge and measures of the settled bed (docs/mill.md, "Sample
// builder").
//
// pack_discs places discs (the circumscribed circles of the balls and pentagons) without overlap
// in the lower part of a circular drum by growing them to size: the centres start uniform at
// random in the placement region with the radii scaled down, then Gauss-Seidel passes push every
// overlapping pair apart (the smaller disc moves more) and project each disc back into the region,
// and the radii grow whenever the deepest overlap is small. This reaches disc area fractions far
// above random sequential addition (about 0.55 for discs) without any dynamics, so a dense charge
// is placed in a fraction of a second, deterministically for a seed (one thread, fixed order).
//
// measure_bed gives the free-surface height, the packing fraction and the filling degree of a
// settled bed; deepest_overlap the deepest penetration between bodies and through the drum wall.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <span>
#include <vector>

#include "cdbcm/geometry/clip.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/vec.hpp"
#include "cdbcm/random.hpp"

namespace cdbcm::mill {

/// Area of the part of a disc of radius r (centred at the origin) below the height y (m^2).
inline double disc_segment_area(double r, double y) {
  const double c = std::clamp(-y / r, -1.0, 1.0);
  const double a = std::acos(c);  // half the angle of the segment, seen from the centre
  return r * r * (a - std::sin(a) * c);
}

/// The height y with disc_segment_area(r, y) = area (area clamped to [0, pi r^2]).
inline double disc_segment_height(double r, double area) {
  double lo = -r, hi = r;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (disc_segment_area(r, mid) < area ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Disc area fraction a random dense placement is asked to reach at most, below the random close
/// packing of polydisperse discs (about 0.84). Measured with the paper's powder: 58 balls of 15 mm
/// (0.780 of the drum) placed in 15 343 passes, 59 (0.790) not within 20 000; the powder alone
/// 0.793 in 4604 passes.
inline constexpr double max_placement_fraction = 0.78;

/// Disc area fraction of the placement region when the charge is small enough: a dense start
/// (short fall, short settling) that the growth still reaches in a few hundred passes.
inline constexpr double target_placement_fraction = 0.65;

/// Result of pack_discs.
struct disc_packing {
  std::vector<geometry::vec2> centres;  ///< one per disc, in input order (m)
  double lid = 0;                       ///< top of the placement region (m, drum centre at 0)
  double fraction = 0;                  ///< disc area over the area of the region
  std::uint32_t passes = 0;             ///< relaxation passes done
  double deepest_overlap = 0;           ///< of the last pass (m); <= 0 when placed
  bool placed = false;                  ///< no two discs overlap and all are inside the drum
};

/// Places discs of the given radii in a drum of radius `drum_radius`: in the segment of the drum
/// below a lid chosen so that the discs fill target_placement_fraction of it, or in the whole
/// drum at a higher fraction when they need more. `clearance` (m) is the gap aimed at between
/// neighbours and to the walls. Gives up after max_passes (placed = false). `on_pass(scale,
/// deepest_overlap)` is called every 100 passes (radius scale, 1 at full size; overlap in m).
inline disc_packing pack_discs(std::span<const double> radii, double drum_radius, double clearance, rng& g,
                               std::uint32_t max_passes = 20000,
                               const std::function<void(double, double)>& on_pass = {}) {
  disc_packing out;
  const std::size_t n = radii.size();
  out.centres.assign(n, geometry::vec2(0, 0));
  if (n == 0) {
    out.placed = true;
    return out;
  }
  const double r_max = *std::max_element(radii.begin(), radii.end());
  const double r_min = *std::min_element(radii.begin(), radii.end());
  double disc_area = 0;
  for (const double r : radii) disc_area += std::numbers::pi * r * r;
  const double drum_area = std::numbers::pi * drum_radius * drum_radius;
  // The lid: the discs fill the target fraction of the segment below it, and the largest disc
  // fits below it with room to move.
  out.lid = disc_segment_height(drum_radius, disc_area / target_placement_fraction);
  out.lid = std::max(out.lid, -drum_radius + 2.5 * r_max);
  if (disc_area / target_placement_fraction >= drum_area) out.lid = drum_radius;
  out.fraction = disc_area / disc_segment_area(drum_radius, out.lid);

  // Uniform random centres in the region (rejection in its bounding box).
  for (auto& c : out.centres) {
    do {
      const double x = g.uniform(-drum_radius, drum_radius);  // two statements: a fixed draw order
      const double y = g.uniform(-drum_radius, out.lid);
      c = geometry::vec2(x, y);
    } while (c.norm() > drum_radius || c.y() > out.lid);
  }
  // Start at a disc fraction of 0.35 (or at full size if the charge is that loose).
  double scale = std::min(1.0, std::sqrt(0.35 / out.fraction));
  // Grow by 0.5 % while the deepest overlap is below 5 % of the smallest radius.
  const double grow_below = 0.05 * r_min;

  // Uniform grid over the drum's bounding square, cell = the largest interaction distance.
  std::vector<std::int32_t> head, next(n);
  const auto relax_pass = [&](bool move) {
    const double cell = 2 * r_max * scale + clearance;
    const int cells = std::max(1, static_cast<int>(std::ceil(2 * drum_radius / cell)) + 1);
    head.assign(static_cast<std::size_t>(cells) * cells, -1);
    const auto index = [&](double v) {
      return std::clamp(static_cast<int>(std::floor((v + drum_radius) / cell)), 0, cells - 1);
    };
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = static_cast<std::size_t>(index(out.centres[i].y())) * cells +
                            static_cast<std::size_t>(index(out.centres[i].x()));
      next[i] = head[k];
      head[k] = static_cast<std::int32_t>(i);
    }
    double deepest = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const int cx = index(out.centres[i].x()), cy = index(out.centres[i].y());
      for (int y = std::max(0, cy - 1); y <= std::min(cells - 1, cy + 1); ++y)
        for (int x = std::max(0, cx - 1); x <= std::min(cells - 1, cx + 1); ++x)
          for (std::int32_t j = head[static_cast<std::size_t>(y) * cells + x]; j >= 0; j = next[j]) {
            if (static_cast<std::size_t>(j) <= i) continue;
            const double reach = (radii[i] + radii[j]) * scale;
            geometry::vec2 d = out.centres[j] - out.centres[i];
            const double dist2 = d.dot(d);
            if (dist2 >= (reach + clearance) * (reach + clearance)) continue;
            const double dist = std::sqrt(dist2);
            deepest = std::max(deepest, reach - dist);
            if (!move) continue;
            geometry::vec2 u = dist > 1e-12 * drum_radius ? geometry::vec2(d / dist) : geometry::vec2(1, 0);
            if (dist <= 1e-12 * drum_radius) {  // coincident centres: a fixed direction per pair
              const double a = 2.399963 * static_cast<double>(i + 7 * static_cast<std::size_t>(j));
              u = geometry::vec2(std::cos(a), std::sin(a));
            }
            // Moves inversely proportional to the disc areas: a ball barely moves for a pentagon.
            const double push = reach + clearance - dist;
            const double wi = 1 / (radii[i] * radii[i]), wj = 1 / (radii[j] * radii[j]);
            out.centres[i] -= u * (push * wi / (wi + wj));
            out.centres[j] += u * (push * wj / (wi + wj));
          }
    }
    // Back into the region: inside the drum and below the lid, with the clearance.
    for (std::size_t i = 0; i < n; ++i) {
      auto& c = out.centres[i];
      const double r = radii[i] * scale;
      if (move) {
        for (int twice = 0; twice < 2; ++twice) {
          c = geometry::vec2(c.x(), std::min(c.y(), out.lid - r - clearance));
          const double room = drum_radius - r - clearance;
          if (c.norm() > room) c *= room / c.norm();
        }
      }
      deepest = std::max(deepest, c.norm() + r - drum_radius);
    }
    return deepest;
  };

  for (out.passes = 1; out.passes <= max_passes; ++out.passes) {
    out.deepest_overlap = relax_pass(true);
    if (on_pass && out.passes % 100 == 0) on_pass(scale, out.deepest_overlap);
    if (out.deepest_overlap < grow_below && scale < 1) {
      scale = std::min(1.0, scale * 1.005);
    } else if (scale == 1 && out.deepest_overlap <= 0) {
      // Check the state the moves left: no pair closer than its radii, nothing through the wall.
      out.deepest_overlap = relax_pass(false);
      if (out.deepest_overlap <= 0) {
        out.placed = true;
        return out;
      }
    }
  }
  out.passes = max_passes;
  return out;
}

/// Deepest penetrations of a set of convex bodies in a drum of radius drum_radius (m).
struct overlap_measures {
  double between_bodies = 0;  ///< largest SAT penetration depth over all pairs (0 if none)
  double through_wall = 0;    ///< largest distance of a vertex outside the drum (0 if none)
};

/// Penetration depth of two convex polygons: the smallest overlap of their projections on the
/// edge normals of both (separating axis theorem); <= 0 when they are apart.
inline double penetration_depth(const geometry::convex_polygon& a, const geometry::convex_polygon& b) {
  double depth = 1e300;
  const auto axes_of = [&](const geometry::convex_polygon& p) {
    const auto v = p.vertices();
    for (std::size_t k = 0; k < v.size() && depth > 0; ++k) {
      const geometry::vec2 e = v[(k + 1) % v.size()] - v[k];
      const geometry::vec2 axis = geometry::vec2(e.y(), -e.x()) / e.norm();
      double a_lo = 1e300, a_hi = -1e300, b_lo = 1e300, b_hi = -1e300;
      for (const auto& q : a.vertices()) {
        a_lo = std::min(a_lo, q.dot(axis));
        a_hi = std::max(a_hi, q.dot(axis));
      }
      for (const auto& q : b.vertices()) {
        b_lo = std::min(b_lo, q.dot(axis));
        b_hi = std::max(b_hi, q.dot(axis));
      }
      depth = std::min(depth, std::min(a_hi, b_hi) - std::max(a_lo, b_lo));
    }
  };
  axes_of(a);
  axes_of(b);
  return depth;
}

inline overlap_measures deepest_overlap(std::span<const geometry::convex_polygon> bodies,
                                        double drum_radius) {
  overlap_measures m;
  std::vector<geometry::vec2> centre(bodies.size());
  std::vector<double> reach(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    centre[i] = bodies[i].centroid();
    reach[i] = bodies[i].bounding_radius();
    for (const auto& v : bodies[i].vertices()) {
      m.through_wall = std::max(m.through_wall, v.norm() - drum_radius);
    }
  }
  // All pairs with overlapping bounding circles: a thousand bodies take milliseconds.
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (std::size_t j = i + 1; j < bodies.size(); ++j)
      if ((centre[i] - centre[j]).norm() < reach[i] + reach[j])
        m.between_bodies = std::max(m.between_bodies, penetration_depth(bodies[i], bodies[j]));
  return m;
}

/// The settled bed, measured on the bodies' outlines (docs/mill.md, "Sample builder").
struct bed_measures {
  double surface = 0;           ///< free-surface height y_s (m, drum centre at 0)
  double level = 0;             ///< top of the measuring segment, y_s - exclusion (m)
  double packing_fraction = 0;  ///< solid area below `level` over the drum segment below it
  double filling_degree = 0;    ///< drum segment below y_s over the drum area: [P]'s apparent volume
};

/// The free surface y_s is the median, over vertical bins of width `bin` across the middle half of
/// the surface chord, of the highest body point in the bin; the packing fraction is measured in
/// the drum segment below y_s - `exclusion` (one largest body diameter: the rough top layer is
/// left out), the filling degree is the segment below y_s over the drum area.
inline bed_measures measure_bed(std::span<const geometry::convex_polygon> bodies, double drum_radius,
                                double bin, double exclusion) {
  bed_measures m;
  if (bodies.empty()) return m;
  double solid = 0;
  for (const auto& b : bodies) solid += b.area();
  // First guess of the surface: the solids at a packing fraction of 0.8.
  double surface = disc_segment_height(drum_radius, solid / 0.8);
  for (int round = 0; round < 2; ++round) {
    const double half_chord = std::sqrt(std::max(0.0, drum_radius * drum_radius - surface * surface));
    const int bins = std::max(1, static_cast<int>(half_chord / bin));  // across [-c/2, c/2]
    const double width = half_chord / bins;
    std::vector<double> top(static_cast<std::size_t>(bins), -1e300);
    for (const auto& b : bodies) {
      double x_lo = 1e300, x_hi = -1e300, y_hi = -1e300;
      for (const auto& v : b.vertices()) {
        x_lo = std::min(x_lo, v.x());
        x_hi = std::max(x_hi, v.x());
        y_hi = std::max(y_hi, v.y());
      }
      const int first = std::max(0, static_cast<int>(std::floor((x_lo + 0.5 * half_chord) / width)));
      const int last = std::min(bins - 1, static_cast<int>(std::floor((x_hi + 0.5 * half_chord) / width)));
      for (int k = first; k <= last; ++k) top[static_cast<std::size_t>(k)] = std::max(top[k], y_hi);
    }
    std::erase_if(top, [](double t) { return t < -1e299; });
    if (top.empty()) break;
    std::nth_element(top.begin(), top.begin() + top.size() / 2, top.end());
    surface = top[top.size() / 2];
  }
  m.surface = std::min(surface, drum_radius);
  m.level = m.surface - exclusion;
  if (m.level < -drum_radius + exclusion) m.level = m.surface;  // too shallow to leave a layer out
  double below = 0;
  std::vector<geometry::vec2> cut;
  for (const auto& b : bodies) {
    if (!geometry::clip_half_plane_into(b.vertices(), geometry::vec2(0, m.level), geometry::vec2(0, 1), cut))
      continue;
    double twice_area = 0;  // shoelace
    for (std::size_t k = 0; k < cut.size(); ++k)
      twice_area += geometry::cross(cut[k], cut[(k + 1) % cut.size()]);
    below += 0.5 * twice_area;
  }
  const double segment = disc_segment_area(drum_radius, m.level);
  m.packing_fraction = segment > 0 ? below / segment : 0;
  m.filling_degree =
      disc_segment_area(drum_radius, m.surface) / (std::numbers::pi * drum_radius * drum_radius);
  return m;
}

}  // namespace cdbcm::mill

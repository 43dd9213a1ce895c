#pragma once
// The breakable particles of a Bonded Cell Method sample and what they have become: each parent
// particle is cut into cells by a tessellation generator, every shared side becomes a bond of
// the simulation, and the set keeps the parent -> cells -> fragments bookkeeping that the
// observables need (physics.md sections 5.1, 5.3 and 5.4):
//
//   fragment      connected component of one parent's cells through bonds with an intact point
//                 (a hinge, one intact point, still holds two cells together)
//   damage D_p    broken interface length / total interface length of the parent, per point
//                 (each point carries half its interface)
//   size d_f      diameter of the smallest enclosing circle of the fragment's vertices
//   free perimeter  the cells' perimeters minus twice the intact bonded length inside the fragment,
//                 so that the sample's total is P0 + 2 * (broken interface length)
//
// Cells of one fragment that share only a Voronoi vertex are kept out of the generic contact
// detection (their gap is exactly 0 and their normal undefined); they get it back as soon as
// they belong to different fragments. Cells of one fragment split by an internal crack are
// detected normally, so that crack faces cannot interpenetrate.
//
// The set does not own the simulation: add particles through it, step the simulation, and call
// update() after steps that broke bonds (step_report::broken_points > 0).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cdbcm/bcm/disjoint_sets.hpp"
#include "cdbcm/body/body_store.hpp"
#include "cdbcm/error.hpp"
#include "cdbcm/geometry/convex_polygon.hpp"
#include "cdbcm/geometry/enclosing_circle.hpp"
#include "cdbcm/geometry/vec.hpp"
#include "cdbcm/tessellation/concepts.hpp"
#include "cdbcm/tessellation/shared_sides.hpp"

namespace cdbcm::bcm {

using parent_index = std::uint32_t;
inline constexpr parent_index no_parent = std::numeric_limits<parent_index>::max();

/// One parent particle: its cells are the bodies [first_cell, first_cell + cell_count) and its
/// bonds the simulation's bonds [first_bond, first_bond + bond_count).
struct parent_record {
  body::body_index first_cell = 0;  ///< body index of its first cell
  std::uint32_t cell_count = 0;     ///< number of cells (consecutive bodies)
  std::uint32_t first_bond = 0;     ///< index of its first bond in the simulation
  std::uint32_t bond_count = 0;     ///< number of bonds (consecutive)
  double area = 0;                  ///< m^2, the sum of its cells' areas
  double perimeter = 0;             ///< outline perimeter P0 of the intact particle (m)
  double size = 0;                  ///< circumscribed (smallest enclosing circle) diameter at creation (m)
  double interface_length = 0;      ///< total length of its internal interfaces (m)
};

/// One fragment at the time of measurement.
struct fragment {
  parent_index parent = 0;              ///< the particle it comes from
  body::body_index representative = 0;  ///< its lowest-index cell (a stable fragment id)
  std::uint32_t cell_count = 0;         ///< number of cells
  double area = 0;                      ///< m^2
  double size = 0;                      ///< smallest enclosing circle diameter (m)
  double free_perimeter = 0;            ///< m
};

/// Whole-sample observables (physics.md section 5.4).
struct sample_measures {
  std::uint32_t fragments = 0;         ///< number of fragments (an intact particle counts as one)
  double powder_area = 0;              ///< m^2, conserved
  double free_perimeter = 0;           ///< P_free (m)
  double number_mean_size = 0;         ///< \<d\>, number mean over fragments (m)
  double area_weighted_mean_size = 0;  ///< \<d\>_A = sum A_f d_f / sum A_f (m)
  double specific_surface = 0;         ///< S = P_free / A_p (1/m)
  double mean_damage = 0;              ///< mean of D_p over parents
  double broken_interface_length = 0;  ///< sum of the broken points' shares (m)
};

/// Area fraction of fragments with size <= each of `sizes` (the cumulative passing curve of a
/// particle size distribution). `sizes` must be increasing.
inline std::vector<double> passing_fraction(std::span<const fragment> fragments,
                                            std::span<const double> sizes) {
  for (std::size_t k = 1; k < sizes.size(); ++k)
    if (!(sizes[k] > sizes[k - 1]))
      throw input_error("passing_fraction.sizes", "must be increasing, got " +
                                                      detail::format_value(sizes[k - 1]) + " then " +
                                                      detail::format_value(sizes[k]));
  double total = 0;
  for (const auto& f : fragments) total += f.area;
  std::vector<double> out(sizes.size(), 0.0);
  if (total <= 0) return out;
  for (const auto& f : fragments) {
    const auto first = std::lower_bound(sizes.begin(), sizes.end(), f.size);
    for (auto it = first; it != sizes.end(); ++it)
      out[static_cast<std::size_t>(it - sizes.begin())] += f.area;
  }
  for (auto& x : out) x /= total;
  return out;
}

/// The breakable particles of a Bonded Cell Method sample: which cells make up which parent,
/// the fragments (connected cells through bonds with an intact point, tracked by union-find and
/// rebuilt only for parents touched by breakage), damage and the size and surface measures.
/// It adds bodies and bonds to a simulation it does not own; call update(sim) after each step.
class particle_set {
 public:
  /// Cuts `outline` (world coordinates) into cells with `generator` and adds them to `sim` as
  /// dynamic bodies of `density` (kg/m^3) moving rigidly with the parent (velocity of its
  /// centroid, omega), glued by one bond per shared side. Returns the parent's index.
  /// Throws input_error (from the generator, the polygon or the simulation) on bad input;
  /// nothing is added to the set in that case.
  template <class Sim, tessellation::TessellationGenerator Generator>
  parent_index add_particle(Sim& sim, const geometry::convex_polygon& outline, double density,
                            const Generator& generator, std::uint64_t seed,
                            const geometry::vec2& velocity = {0, 0}, double omega = 0) {
    require_positive("particle.density", density);
    require_finite("particle.velocity.x", velocity.x());
    require_finite("particle.velocity.y", velocity.y());
    require_finite("particle.omega", omega);
    const std::vector<geometry::convex_polygon> cells = generator.tessellate(outline, seed);
    const std::vector<tessellation::shared_side> sides = tessellation::shared_sides(cells);
    const geometry::vec2 center = outline.centroid();

    parent_record rec;
    rec.first_cell = static_cast<body::body_index>(sim.bodies().size());
    rec.cell_count = static_cast<std::uint32_t>(cells.size());
    rec.first_bond = static_cast<std::uint32_t>(sim.bond_count());
    rec.perimeter = perimeter_of(outline.vertices());
    rec.size = enclosing_diameter(outline.vertices());
    const auto parent = static_cast<parent_index>(parents_.size());

    for (const auto& cell : cells) {
      const geometry::vec2 v = velocity + omega * geometry::perp(cell.centroid() - center);
      const body::body_index b = sim.add_body(cell, density, v, omega);
      rec.area += cell.area();
      set_cell(b, parent, perimeter_of(cell.vertices()));
    }
    for (const auto& s : sides) {
      sim.add_bond(rec.first_cell + s.cell_a, rec.first_cell + s.cell_b, s.p, s.q);
      rec.interface_length += s.length;
    }
    rec.bond_count = static_cast<std::uint32_t>(sides.size());

    // Cells meeting at a vertex without sharing a side: excluded while in one fragment.
    vertex_pair_offset_.push_back(static_cast<std::uint32_t>(vertex_pairs_.size()));
    for (const auto& [a, b] : vertex_only_neighbours(cells, sides)) {
      sim.exclude_pair(rec.first_cell + a, rec.first_cell + b);
      vertex_pairs_.push_back({rec.first_cell + a, rec.first_cell + b, true});
    }

    parents_.push_back(rec);
    fragment_root_.resize(cell_perimeter_.size());
    for (std::uint32_t k = 0; k < rec.cell_count; ++k) fragment_root_[rec.first_cell + k] = rec.first_cell;
    if (rec.cell_count > 0) relabel(sim, parent);
    return parent;
  }

  /// Every parent particle, by parent index.
  std::span<const parent_record> parents() const { return parents_; }
  /// Number of parent particles.
  std::size_t parent_count() const { return parents_.size(); }

  /// Parent of body b, or no_parent for a body that is not a cell of this set (a ball, a wall).
  parent_index parent_of(body::body_index b) const {
    return b < cell_parent_.size() ? cell_parent_[b] : no_parent;
  }
  /// The lowest-index cell of the fragment body b belongs to (valid after update()).
  body::body_index fragment_of(body::body_index b) const {
    return parent_of(b) == no_parent ? b : fragment_root_[b];
  }

  /// Brings the fragments up to date with the bonds broken since the last call (from the
  /// simulation's breakage events; parents touched only). Returns true if any fragment split.
  /// Call update_all() instead after break_bond(), which records no event.
  template <class Sim>
  bool update(Sim& sim) {
    const auto events = sim.breakage_events();
    touched_.clear();
    for (std::size_t e = processed_events_; e < events.size(); ++e) {
      const parent_index p = parent_of(events[e].cell_i);
      if (p != no_parent) touched_.push_back(p);
    }
    processed_events_ = events.size();
    std::sort(touched_.begin(), touched_.end());
    touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
    bool split = false;
    for (const parent_index p : touched_) split |= relabel(sim, p);
    return split;
  }

  /// Recomputes every parent's fragments.
  template <class Sim>
  bool update_all(Sim& sim) {
    processed_events_ = sim.breakage_events().size();
    bool split = false;
    for (parent_index p = 0; p < parents_.size(); ++p) split |= relabel(sim, p);
    return split;
  }

  /// Damage of parent p: the broken share of its interface length, in [0, 1] (0 without interfaces).
  template <class Sim>
  double damage(const Sim& sim, parent_index p) const {
    const parent_record& rec = parents_.at(p);
    if (rec.interface_length <= 0) return 0.0;
    return broken_length(sim, rec) / rec.interface_length;
  }

  /// Every fragment at the simulation's current configuration, parent by parent, each parent's
  /// fragments in order of their lowest cell. Positions are read from the body store (end of the
  /// last step).
  template <class Sim>
  std::vector<fragment> fragments(const Sim& sim) const {
    std::vector<fragment> out;
    const auto& bodies = sim.bodies();
    for (parent_index p = 0; p < parents_.size(); ++p) {
      const parent_record& rec = parents_[p];
      const std::size_t first = out.size();
      // Fragments of this parent keyed by their root cell (roots are cells of the parent, in order).
      for (std::uint32_t k = 0; k < rec.cell_count; ++k) {
        const body::body_index b = rec.first_cell + k;
        if (fragment_root_[b] == b) out.push_back({p, b, 0, 0, 0, 0});
      }
      const auto slot = [&](body::body_index root) -> fragment& {
        const auto it =
            std::lower_bound(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(), root,
                             [](const fragment& f, body::body_index r) { return f.representative < r; });
        return *it;
      };
      for (std::uint32_t k = 0; k < rec.cell_count; ++k) {
        const body::body_index b = rec.first_cell + k;
        fragment& f = slot(fragment_root_[b]);
        ++f.cell_count;
        f.area += bodies.area(b);
        f.free_perimeter += cell_perimeter_[b];
      }
      for (std::uint32_t k = 0; k < rec.bond_count; ++k) {
        const std::uint32_t bond = rec.first_bond + k;
        if (!sim.bond_alive(bond)) continue;
        const int intact = int(sim.bond_point_intact(bond, 0)) + int(sim.bond_point_intact(bond, 1));
        slot(fragment_root_[sim.bond_bodies(bond).first]).free_perimeter -= intact * sim.bond_length(bond);
      }
      for (auto it = out.begin() + static_cast<std::ptrdiff_t>(first); it != out.end(); ++it) {
        points_.clear();
        for (std::uint32_t k = 0; k < rec.cell_count; ++k) {
          const body::body_index b = rec.first_cell + k;
          if (fragment_root_[b] != it->representative) continue;
          const geometry::mat2 rot = geometry::rotation(bodies.angle(b));
          for (const auto& v : bodies.local_vertices(b)) points_.push_back(rot * v + bodies.position(b));
        }
        it->size = 2 * geometry::smallest_enclosing_circle_in_place(points_).radius;
      }
    }
    return out;
  }

  /// The whole-sample observables at the current configuration.
  template <class Sim>
  sample_measures measure(const Sim& sim) const {
    return summarize(sim, fragments(sim));
  }

  /// The same from an already computed fragment list.
  template <class Sim>
  sample_measures summarize(const Sim& sim, std::span<const fragment> frags) const {
    sample_measures m;
    m.fragments = static_cast<std::uint32_t>(frags.size());
    double size_sum = 0, weighted = 0;
    for (const auto& f : frags) {
      m.powder_area += f.area;
      m.free_perimeter += f.free_perimeter;
      size_sum += f.size;
      weighted += f.area * f.size;
    }
    if (!frags.empty()) m.number_mean_size = size_sum / static_cast<double>(frags.size());
    if (m.powder_area > 0) {
      m.area_weighted_mean_size = weighted / m.powder_area;
      m.specific_surface = m.free_perimeter / m.powder_area;
    }
    double damage_sum = 0;
    for (const auto& rec : parents_) {
      const double broken = broken_length(sim, rec);
      m.broken_interface_length += broken;
      if (rec.interface_length > 0) damage_sum += broken / rec.interface_length;
    }
    if (!parents_.empty()) m.mean_damage = damage_sum / static_cast<double>(parents_.size());
    return m;
  }

  /// Every member that outlives a call, for restart checkpoints (io/checkpoint.hpp); the scratch
  /// arrays are rebuilt by each use.
  template <class Archive>
  void serialize(Archive& ar) {
    ar.io(parents_);
    ar.io(cell_parent_);
    ar.io(cell_perimeter_);
    ar.io(fragment_root_);
    ar.io(vertex_pairs_);
    ar.io(vertex_pair_offset_);
    ar.io(processed_events_);
  }

 private:
  struct vertex_pair {
    body::body_index a, b;
    bool excluded;
  };

  void set_cell(body::body_index b, parent_index p, double perimeter) {
    if (cell_parent_.size() <= b) {
      cell_parent_.resize(b + 1, no_parent);
      cell_perimeter_.resize(b + 1, 0.0);
    }
    cell_parent_[b] = p;
    cell_perimeter_[b] = perimeter;
  }

  static double perimeter_of(std::span<const geometry::vec2> v) {
    double s = 0;
    for (std::size_t k = 0; k < v.size(); ++k) s += (v[(k + 1) % v.size()] - v[k]).norm();
    return s;
  }

  static double enclosing_diameter(std::span<const geometry::vec2> v) {
    return 2 * geometry::smallest_enclosing_circle(v).radius;
  }

  // Pairs of cells (local indices, a < b) with a common vertex (bitwise equal, as the generators
  // weld them) but no common side.
  static std::vector<std::pair<std::uint32_t, std::uint32_t>> vertex_only_neighbours(
      std::span<const geometry::convex_polygon> cells, std::span<const tessellation::shared_side> sides) {
    std::map<std::pair<double, double>, std::vector<std::uint32_t>> at_vertex;
    for (std::uint32_t c = 0; c < cells.size(); ++c)
      for (const auto& v : cells[c]) at_vertex[{v.x(), v.y()}].push_back(c);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (const auto& [point, users] : at_vertex)
      for (std::size_t i = 0; i < users.size(); ++i)
        for (std::size_t j = i + 1; j < users.size(); ++j)
          out.emplace_back(std::min(users[i], users[j]), std::max(users[i], users[j]));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    std::erase_if(out, [&](const std::pair<std::uint32_t, std::uint32_t>& pr) {
      return std::any_of(sides.begin(), sides.end(),
                         [&](const auto& s) { return s.cell_a == pr.first && s.cell_b == pr.second; });
    });
    return out;
  }

  template <class Sim>
  static double broken_length(const Sim& sim, const parent_record& rec) {
    double broken = 0;
    for (std::uint32_t k = 0; k < rec.bond_count; ++k) {
      const std::uint32_t bond = rec.first_bond + k;
      const int lost = int(!sim.bond_point_intact(bond, 0)) + int(!sim.bond_point_intact(bond, 1));
      broken += 0.5 * lost * sim.bond_length(bond);
    }
    return broken;
  }

  // Rebuilds parent p's components from its live bonds; gives vertex-sharing pairs that now lie
  // in different fragments back to the detection. Returns true if the fragment count changed.
  template <class Sim>
  bool relabel(Sim& sim, parent_index p) {
    const parent_record& rec = parents_[p];
    std::uint32_t before = 0;
    for (std::uint32_t k = 0; k < rec.cell_count; ++k)
      before += fragment_root_[rec.first_cell + k] == rec.first_cell + k;
    sets_.reset(rec.cell_count);
    for (std::uint32_t k = 0; k < rec.bond_count; ++k) {
      const std::uint32_t bond = rec.first_bond + k;
      if (!sim.bond_alive(bond)) continue;
      const auto [a, b] = sim.bond_bodies(bond);
      sets_.unite(a - rec.first_cell, b - rec.first_cell);
    }
    // Root = the lowest cell of each component: scanning in order, the first cell seen of a set
    // names it.
    lowest_.assign(rec.cell_count, std::numeric_limits<std::uint32_t>::max());
    std::uint32_t after = 0;
    for (std::uint32_t k = 0; k < rec.cell_count; ++k) {
      const std::uint32_t r = sets_.find(k);
      if (lowest_[r] == std::numeric_limits<std::uint32_t>::max()) {
        lowest_[r] = k;
        ++after;
      }
      fragment_root_[rec.first_cell + k] = rec.first_cell + lowest_[r];
    }
    const std::uint32_t end = p + 1 < vertex_pair_offset_.size()
                                  ? vertex_pair_offset_[p + 1]
                                  : static_cast<std::uint32_t>(vertex_pairs_.size());
    for (std::uint32_t k = vertex_pair_offset_[p]; k < end; ++k) {
      auto& vp = vertex_pairs_[k];
      if (vp.excluded && fragment_root_[vp.a] != fragment_root_[vp.b]) {
        sim.restore_pair(vp.a, vp.b);
        vp.excluded = false;
      }
    }
    return after != before;
  }

  std::vector<parent_record> parents_;
  std::vector<parent_index> cell_parent_;        // per body
  std::vector<double> cell_perimeter_;           // per body (0 for bodies that are not cells)
  std::vector<body::body_index> fragment_root_;  // per body
  std::vector<vertex_pair> vertex_pairs_;
  std::vector<std::uint32_t> vertex_pair_offset_;  // per parent, start in vertex_pairs_
  std::size_t processed_events_ = 0;
  // Scratch, kept to avoid reallocation.
  std::vector<parent_index> touched_;
  disjoint_sets sets_;
  std::vector<std::uint32_t> lowest_;
  mutable std::vector<geometry::vec2> points_;
};

}  // namespace cdbcm::bcm

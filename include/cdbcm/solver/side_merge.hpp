#pragma once
// Side merging for the reduced solve of rigid fragments: the contact points that one straight
// side of a locked fragment has with another rigid body are solved as the side's two extreme
// points, and the solved impulses are spread back over all of them afterwards.
//
// Why. A locked fragment touches a neighbouring pentagon, a ball or the drum along its side
// through many cell-cell contacts, two points each: five overlapping cell pairs give ten points
// where the same rigid pentagon has two. The reduced sweep of the full-scale mill had 3.8 times
// the points of the one-cell sample (docs/performance.md) though both describe rigid polygons.
//
// Exactness. Two rigid bodies i, j and points p_k = p_A + s_k t + delta(s_k) n on one straight
// line, with one normal n (t = (-n_y, n_x)), 0 = s_A <= s_k <= s_B, delta affine in s (the line may
// be tilted against the normal's reference edge). With r = p - x, r x n = (p_A - x) x n + s (t x n)
// and r x t = (p_A - x) x t + delta(s), so both relative velocities
//   u_n(s) = n.(v_i - v_j) + w_i (r_i x n) - w_j (r_j x n),   u_t(s) likewise with t,
// are affine in s. With offsets c affine in s too (gaps of two straight sides, restitution, wall
// velocity) every interior condition follows from the ends': w_n + c_n >= 0 at both ends gives it
// between them, and a tangential velocity that vanishes (or keeps its sign) at both ends does so
// between. With one Coulomb cone for all (laws/mergeable_points.hpp), any solution of the two-end
// problem is a solution of the whole side's with the interior impulses zero, and any nonnegative
// impulses on the line have a resultant that two end impulses of the same force and moment
// reproduce (the lever rule: a point at fraction phi gives 1 - phi of its impulse to A, phi to B).
// The merged problem is that of the one-cell polygon, exactly (to the 1e-9 tolerances of the
// tests on normals and collinearity, and the offsets' affinity to 1e-3 of the velocity floor).

// The spread back. The end impulses fix the side's force and moment, not how they distribute over
// its points (Contact Dynamics' indeterminacy of hyperstatic contacts). The points get the linear
// profile r_n(s) = alpha + beta s of that force and moment, and tangential impulses proportional
// to it, which keeps every point in its cone. On a side whose points lie on the normal's reference
// line (delta constant) that keeps the moment exactly: a tangential impulse's arm is the same
// everywhere. On a tilted side (delta affine with a slope, the usual case: the narrow phase puts
// points on either body within the gap) a tangential impulse's moment arm varies, and the
// proportional spread keeps the moment only if the two end impulses are parallel (one ratio
// r_t / r_n). Otherwise no spread inside the cone the two ends span keeps both sums: writing each
// point's impulse as a_k e_A + b_k e_B with a_k, b_k >= 0, sum(phi_k a_k) = 0 forces a to sit at
// end A, and b at end B. So there, as where the normal profile would pull (a resultant near one
// end), the ends keep their impulses and the interior gets none (about 2 % of the demo's sides).
// Either way the spread impulses have the ends' force and moment exactly, so merging them again
// gives the same end impulses (a force and moment on a line have one two-point representation)
// and a warm start survives the round trip.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/geometry/vec.hpp"
#include "cdbcm/laws/local_problem.hpp"
#include "cdbcm/laws/mergeable_points.hpp"
#include "cdbcm/solver/contact_row.hpp"

namespace cdbcm::solver {

/// Merges straight sides of a reduced contact problem and spreads the solved impulses back (see
/// the file comment). Its arrays are kept from step to step: no allocation once they have grown.
class side_merge {
 public:
  /// Largest difference of two unit normals of one side, per component.
  static constexpr double normal_tolerance = 1e-9;
  /// Largest distance of a point from the straight line through the side's ends, as a fraction of
  /// the side's extent.
  static constexpr double line_tolerance = 1e-9;
  /// Largest sine of the angle between a tilted side's two end impulses for which the proportional
  /// spread counts as keeping the tangential moment.
  static constexpr double parallel_tolerance = 1e-9;

  /// Forgets the last merge (spread() then writes nothing).
  void clear() {
    sides_.clear();
    members_.clear();
    side_start_.assign(1, 0);
    removed_ = 0;
  }

  /// Sides merged by the last merge().
  std::uint32_t sides() const { return static_cast<std::uint32_t>(side_start_.size() - 1); }
  /// Interior points the last merge() took out of the sweep.
  std::uint32_t removed_points() const { return removed_; }

  /// Merges the sides of the reduced problem in place. rows, states and status are the reduced
  /// rows (body slots as solved); origin[k] is row k's index into `positions` (the contact points,
  /// m) and into the rows spread() writes. velocities are the bodies' current velocities (warm
  /// impulses applied): moving an interior impulse to the ends changes them as it must. A row is a
  /// candidate if `candidate(k)` (the caller's: not an intact bond) and the law calls its state
  /// the same as its side's first. velocity_tolerance (m/s) bounds how far an interior point's
  /// offsets (restitution shift, gap / h, wall velocity) may lie from the ends' interpolation.
  template <class Law, class State, class Candidate>
  requires laws::HasMergeablePoints<Law>
  void merge(std::vector<contact_row>& rows, std::vector<State>& states,
             std::vector<laws::contact_status>& status, std::vector<std::uint32_t>& origin,
             std::span<const geometry::vec2> positions, std::span<body::body_velocity> velocities,
             const Law& law, Candidate&& candidate, double velocity_tolerance, double time_step) {
    origin_ = &origin;
    removed_ = 0;
    sides_.clear();
    side_start_.assign(1, 0);
    members_.clear();
    const std::size_t n = rows.size();
    // Rows grouped by their unordered pair of bodies.
    order_.clear();
    for (std::uint32_t k = 0; k < n; ++k)
      if (candidate(k)) order_.push_back(k);
    const auto key = [&](std::uint32_t k) {
      const auto a = std::min(rows[k].i, rows[k].j), b = std::max(rows[k].i, rows[k].j);
      return (static_cast<std::uint64_t>(a) << 32) | b;
    };
    std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) {
      const auto ka = key(a), kb = key(b);
      return ka != kb ? ka < kb : a < b;
    });
    drop_.assign(n, 0);
    for (std::size_t lo = 0; lo < order_.size();) {
      std::size_t hi = lo + 1;
      while (hi < order_.size() && key(order_[hi]) == key(order_[lo])) ++hi;
      if (hi - lo >= 3)
        merge_pair(lo, hi, rows, states, positions, velocities, law, velocity_tolerance, time_step);
      lo = hi;
    }
    if (removed_ == 0) return;
    // Compact: the ends stay at their rows; remap the members' end indices.
    remap_.assign(n, 0);
    std::size_t out = 0;
    for (std::size_t k = 0; k < n; ++k) {
      remap_[k] = static_cast<std::uint32_t>(out);
      if (drop_[k]) continue;
      if (out != k) {
        rows[out] = rows[k];
        states[out] = states[k];
        status[out] = status[k];
        origin[out] = origin[k];
      }
      ++out;
    }
    rows.resize(out);
    states.resize(out);
    status.resize(out);
    origin.resize(out);
    for (side& s : sides_) {
      s.a = remap_[s.a];
      s.b = remap_[s.b];
    }
  }

  /// Spreads the solved end impulses of every merged side over its points (file comment), writing
  /// impulse and status of each member's row in `rows` / `status` (indexed by origin), after the
  /// caller wrote the ends' own results there.
  void spread(std::span<const contact_row> reduced, std::span<const laws::contact_status> reduced_status,
              std::span<contact_row> rows, std::span<laws::contact_status> status) const {
    for (std::size_t si = 0; si < sides_.size(); ++si) {
      const side& s = sides_[si];
      const contact_row& ea = reduced[s.a];
      const contact_row& eb = reduced[s.b];
      const double force_n = ea.r_n + eb.r_n, force_t = ea.r_t + eb.r_t;
      const double moment_n = eb.r_n;  // about end A, in units of the side's extent (s_B = 1)
      const std::uint32_t first = side_start_[si], last = side_start_[si + 1];
      const double count = static_cast<double>(last - first);
      double mean = 0;
      for (std::uint32_t m = first; m < last; ++m) mean += members_[m].phi;
      mean /= count;
      double spread2 = 0;
      for (std::uint32_t m = first; m < last; ++m)
        spread2 += (members_[m].phi - mean) * (members_[m].phi - mean);
      const double alpha = force_n / count;
      const double beta = (moment_n - mean * force_n) / spread2;
      const auto normal_at = [&](double phi) { return alpha + beta * (phi - mean); };
      bool nonnegative = force_n > 0;
      for (std::uint32_t m = first; m < last && nonnegative; ++m)
        nonnegative = normal_at(members_[m].phi) >= 0;
      // On a tilted side the proportional spread keeps the tangential moment only if the two ends'
      // impulses are parallel; otherwise the only exact spread inside their cones is the ends'
      // own (file comment).
      if (nonnegative && s.tilted) {
        const double cross = ea.r_t * eb.r_n - eb.r_t * ea.r_n;
        const double scale = std::hypot(ea.r_t, ea.r_n) * std::hypot(eb.r_t, eb.r_n);
        nonnegative = std::abs(cross) <= parallel_tolerance * scale;
      }
      const laws::contact_status flowing = is_sliding(reduced_status[s.a])   ? reduced_status[s.a]
                                           : is_sliding(reduced_status[s.b]) ? reduced_status[s.b]
                                                                             : laws::contact_status::stick;
      for (std::uint32_t m = first; m < last; ++m) {
        const member& x = members_[m];
        if (!nonnegative) {
          if (x.end) continue;  // the ends keep their own impulses and statuses
          rows[x.row].r_t = rows[x.row].r_n = 0;
          status[x.row] = laws::contact_status::open;
          continue;
        }
        const double r_n = normal_at(x.phi);
        rows[x.row].r_n = r_n;
        rows[x.row].r_t = force_t * (r_n / force_n);
        status[x.row] = r_n > 0 ? flowing : laws::contact_status::open;
      }
    }
  }

 private:
  struct side {
    std::uint32_t a = 0, b = 0;  // reduced indices of the two ends
    bool tilted = false;         // delta has a slope along the side (file comment)
  };
  struct member {
    std::uint32_t row = 0;  // origin index
    double phi = 0;         // fraction along the side, 0 at end A, 1 at end B
    bool end = false;
  };

  static bool is_sliding(laws::contact_status s) {
    return s == laws::contact_status::slide_positive || s == laws::contact_status::slide_negative;
  }

  // One pair of bodies, rows order_[lo, hi): sides grown from each unassigned row in turn.
  template <class Law, class State>
  void merge_pair(std::size_t lo, std::size_t hi, std::vector<contact_row>& rows, std::vector<State>& states,
                  std::span<const geometry::vec2> positions, std::span<body::body_velocity> velocities,
                  const Law& law, double velocity_tolerance, double time_step) {
    used_.assign(hi - lo, 0);
    for (std::size_t seed = lo; seed < hi; ++seed) {
      if (used_[seed - lo]) continue;
      const std::uint32_t k0 = order_[seed];
      const contact_row& c0 = rows[k0];
      const geometry::vec2 n0(c0.nx, c0.ny), t0(-c0.ny, c0.nx);
      const geometry::vec2 p0 = positions[origin_of(k0)];
      // The candidates parallel to the seed, with the orientation of the seed's pair.
      group_.clear();
      for (std::size_t q = seed; q < hi; ++q) {
        if (used_[q - lo]) continue;
        const std::uint32_t k = order_[q];
        const contact_row& c = rows[k];
        const double sign = c.i == c0.i ? 1.0 : -1.0;
        if (std::abs(sign * c.nx - c0.nx) > normal_tolerance ||
            std::abs(sign * c.ny - c0.ny) > normal_tolerance)
          continue;
        if (!law.same_local_law(states[k], states[k0])) continue;
        group_.push_back({k, (positions[origin_of(k)] - p0).dot(t0)});
      }
      if (group_.size() < 3) continue;
      for (std::size_t q = seed; q < hi; ++q)
        for (const line_point& g : group_)
          if (order_[q] == g.k) used_[q - lo] = 1;
      try_merge(rows, positions, velocities, n0, p0, velocity_tolerance, time_step);
    }
  }

  struct line_point {
    std::uint32_t k = 0;  // reduced index
    double s = 0;         // coordinate along t0 (m)
  };

  std::uint32_t origin_of(std::uint32_t k) const { return (*origin_)[k]; }

  void try_merge(std::vector<contact_row>& rows, std::span<const geometry::vec2> positions,
                 std::span<body::body_velocity> velocities, const geometry::vec2& n0,
                 const geometry::vec2& p0, double velocity_tolerance, double time_step) {
    std::sort(group_.begin(), group_.end(),
              [](const line_point& a, const line_point& b) { return a.s != b.s ? a.s < b.s : a.k < b.k; });
    const line_point& ga = group_.front();
    const line_point& gb = group_.back();
    const double extent = gb.s - ga.s;
    const contact_row& ca = rows[ga.k];
    const contact_row& cb = rows[gb.k];
    const double size = std::abs(ca.rti) + std::abs(ca.rni) + std::abs(ca.rtj) + std::abs(ca.rnj);
    if (!(extent > 1e-7 * size)) return;
    // Every point on the line, its gaps on one side of zero, its offsets affine along the side.
    const bool open = ca.gap > 0;
    // A row with the pair the other way round (j, i, -n) has t and n reversed with it: its
    // relative velocity, impulses and offsets mean the same numbers, so none is flipped here.
    const auto off = [&](const contact_row& c) {
      return std::array<double, 5>{c.gap / time_step, c.shift.t, c.shift.n, c.wall_t, c.wall_n};
    };
    const auto oa = off(ca), ob = off(cb);
    // The points' offsets from the seed's tangent line: on one straight line they are affine in s
    // (a side tilted against the normal's reference edge gives a slope).
    const double delta_a = (positions[origin_of(ga.k)] - p0).dot(n0);
    const double delta_b = (positions[origin_of(gb.k)] - p0).dot(n0);
    for (const line_point& g : group_) {
      const contact_row& c = rows[g.k];
      if ((c.gap > 0) != open) return;
      const double phi = (g.s - ga.s) / extent;
      const double delta = (positions[origin_of(g.k)] - p0).dot(n0);
      if (std::abs(delta - ((1 - phi) * delta_a + phi * delta_b)) > line_tolerance * extent) return;
      const auto o = off(c);
      for (int x = 0; x < 5; ++x)
        if (std::abs(o[x] - ((1 - phi) * oa[x] + phi * ob[x])) > velocity_tolerance) return;
    }
    // Merge: interior impulses to the ends by the lever rule, applied to the bodies through the
    // rows' own lever arms, so that the velocities stay those of the impulses held.
    for (std::size_t q = 1; q + 1 < group_.size(); ++q) {
      const line_point& g = group_[q];
      contact_row& c = rows[g.k];
      const double phi = (g.s - ga.s) / extent;
      if (c.r_t != 0 || c.r_n != 0) {
        apply_impulse(c, velocities[c.i], velocities[c.j], -c.r_t, -c.r_n);
        contact_row& a = rows[ga.k];
        contact_row& b = rows[gb.k];
        apply_impulse(a, velocities[a.i], velocities[a.j], (1 - phi) * c.r_t, (1 - phi) * c.r_n);
        apply_impulse(b, velocities[b.i], velocities[b.j], phi * c.r_t, phi * c.r_n);
        a.r_t += (1 - phi) * c.r_t;
        a.r_n += (1 - phi) * c.r_n;
        b.r_t += phi * c.r_t;
        b.r_n += phi * c.r_n;
        c.r_t = c.r_n = 0;
      }
      drop_[g.k] = 1;
      ++removed_;
    }
    sides_.resize(side_start_.size());
    sides_.back() = {ga.k, gb.k, std::abs(delta_b - delta_a) > line_tolerance * extent};
    for (std::size_t q = 0; q < group_.size(); ++q) {
      const line_point& g = group_[q];
      members_.push_back({origin_of(g.k), (g.s - ga.s) / extent, q == 0 || q + 1 == group_.size()});
    }
    side_start_.push_back(static_cast<std::uint32_t>(members_.size()));
  }

  std::vector<std::uint32_t> order_, remap_;
  std::vector<std::uint8_t> drop_, used_;
  std::vector<line_point> group_;
  std::vector<side> sides_;
  std::vector<std::uint32_t> side_start_{0};
  std::vector<member> members_;
  const std::vector<std::uint32_t>* origin_ = nullptr;
  std::uint32_t removed_ = 0;
};

}  // namespace cdbcm::solver

#pragma once
// Chain extrapolation: the focused passes' slow, steady drift of a chain's impulses carried ahead
// to where it is heading (docs/theory.md, "Chain extrapolation"; docs/performance.md, "Chain
// extrapolation").
//
// A 15 mm ball pressing light pentagons into the drum wall is a chain whose Gauss-Seidel error
// shrinks by a factor of about 1 - m/M per pass (M/m = 260 in the paper's mill): each pass adds
// nearly the same impulse increment along the chain, and 100 over-relaxed passes carry it only part
// of the way. Where the increments of two consecutive groups of passes over one chain point the same
// way, with c_k = R_k - R_{k-1} the impulse change of group k over the chain's points,
//     rho = <c_k, c_{k-1}> / |c_{k-1}|^2   and   <c_k, c_{k-1}> >= min_alignment |c_k| |c_{k-1}|,
// the iteration behaves there as a linear one with one slow mode, c_{k+j} = rho^j c_k, whose
// remaining course is the geometric sum c_k (rho + rho^2 + ...) = c_k rho / (1 - rho). That
// increment, capped at `largest_factor` times c_k, is added to the chain's impulses and the bodies'
// velocities at once (Aitken's delta-squared extrapolation of the chain, one scalar per chain).
//
// The chains are the connected components of the chosen points, joined through the movable bodies
// they share (walls and drums do not join): two balls' chains have their own rates. A chain that
// holds an intact cohesive point (a BondingLaw's bonded point) is not extrapolated: over 12 seeds of
// the demo, extrapolating those moved the number of particles with breakage events by 2.8-3.5 units
// of the seed scatter, and leaving them out kept every statistic within 1.5 (docs/validation.md,
// "Chain extrapolation").
//
// At a point on a wall or the drum (an immovable body) only the normal impulse is carried ahead,
// never the tangential one. The friction a wall mobilises is the indeterminate part of the solve
// that decides whether a charge is lifted or slides on the drum: carried ahead, a wall point's
// tangential impulse leaves its cone and the next visit projects it onto the sliding edge. With
// both components extrapolated the charge of four 10.3 mm balls slid on the wall in all four seeds
// (wall share 0.94 against 0.68 without the extrapolation and 0.61 for converged Gauss-Seidel);
// with the normal alone it cascades as without it (0.74, within 0.8 units of the seed scatter),
// and the flowing bed keeps the speed (457 sweep-equivalents per step against 470 with both and 632
// without). Leaving out the wall points altogether made one run of four blow up, and leaving out
// every chain that touches a wall was slower than no extrapolation (730): the slow chains are
// those a ball presses against the drum (docs/validation.md, "The extrapolation at the wall").
//
// Nothing here decides convergence: the passes go on after an extrapolation, and a solve still
// ends on a plain checked full sweep, so a converged solution is the same problem's solution. An
// extrapolated iterate may leave the law's admissible set; the next visit of each point projects
// it back (its local solve). Speed only changes where the work goes, and which of a hyperstatic
// packing's solutions the solve ends with may change, as with any change of the iteration's path.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "cdbcm/body/body_store.hpp"
#include "cdbcm/laws/concepts.hpp"
#include "cdbcm/solver/contact_row.hpp"

namespace cdbcm::solver {

/// Work arrays of chain_extrapolation, kept between solves (no allocation once they have grown).
struct chain_extrapolation_workspace {
  std::vector<double> start;            ///< (r_t, r_n) of each chosen point before the group
  std::vector<double> change;           ///< c_k, the group's change of (r_t, r_n)
  std::vector<double> previous;         ///< c_{k-1}
  std::vector<double> sums;             ///< per chain: <c_k, c_{k-1}>, |c_{k-1}|^2, |c_k|^2
  std::vector<double> factor;           ///< per chain: the extrapolation factor of this group, or 0
  std::vector<std::uint32_t> chain_of;  ///< per chosen point: its chain
  std::vector<std::uint32_t> parent;    ///< union-find over the bodies
  std::vector<std::uint32_t> label;     ///< per root body: its chain number
  std::vector<std::uint8_t> cohesive;   ///< per chain: holds an intact cohesive point
  std::size_t chains = 0;               ///< chains of the current selection
};

/// The extrapolation of the chains of one selection of the focused passes (the file comment).
/// Make one per selection, call before_group() before and after_group() after each group of passes.
template <class Law>
class chain_extrapolation {
 public:
  /// Two consecutive groups' changes extrapolate only when their cosine is at least this. Measured
  /// on the flowing one-cell bed (500 steps, factors capped at 50): 0.7, 0.8, 0.9 and 0.95 gave 418,
  /// 446, 414 and 508 sweep-equivalents per step (fewer chains pass at 0.95); one factor per
  /// selection with no test at all, 471.
  static constexpr double min_alignment = 0.9;

  /// Over the chosen points `hot` of rows (indices into rows and states), for bodies; factors above
  /// largest_factor are cut to it.
  chain_extrapolation(std::span<contact_row> rows, std::span<const typename Law::point_state> states,
                      std::span<body::body_velocity> bodies, std::span<const std::uint32_t> hot,
                      double largest_factor, chain_extrapolation_workspace& work)
      : rows_(rows), states_(states), bodies_(bodies), hot_(hot), largest_(largest_factor), w_(work) {
    find_chains();
  }

  /// Records the chosen points' impulses before a group of passes.
  void before_group() {
    w_.start.resize(2 * hot_.size());
    for (std::size_t q = 0; q < hot_.size(); ++q) {
      w_.start[2 * q] = rows_[hot_[q]].r_t;
      w_.start[2 * q + 1] = rows_[hot_[q]].r_n;
    }
  }

  /// After the group: its change, and the extrapolation of every chain whose last two changes are
  /// aligned (the file comment). Returns the number of chains extrapolated. After an extrapolation
  /// the next group's change is not compared with this one (it is what the extrapolation left), so a
  /// chain is extrapolated at most every second group.
  std::uint32_t after_group() {
    const std::size_t n = hot_.size();
    w_.change.resize(2 * n);
    for (std::size_t q = 0; q < n; ++q) {
      w_.change[2 * q] = rows_[hot_[q]].r_t - w_.start[2 * q];
      w_.change[2 * q + 1] = rows_[hot_[q]].r_n - w_.start[2 * q + 1];
    }
    std::uint32_t extrapolated = 0;
    if (have_previous_) {
      w_.sums.assign(3 * w_.chains, 0.0);
      for (std::size_t e = 0; e < 2 * n; ++e) {
        double* s = &w_.sums[3 * w_.chain_of[e / 2]];
        s[0] += w_.change[e] * w_.previous[e];
        s[1] += w_.previous[e] * w_.previous[e];
        s[2] += w_.change[e] * w_.change[e];
      }
      w_.factor.assign(w_.chains, 0.0);
      for (std::size_t g = 0; g < w_.chains; ++g) {
        const double dot = w_.sums[3 * g], before = w_.sums[3 * g + 1], now = w_.sums[3 * g + 2];
        if (w_.cohesive[g] || !(before > 0) || !(now > 0)) continue;
        const double rho = dot / before;  // the group's contraction along the chain
        if (rho > 0 && rho < 1 && dot >= min_alignment * std::sqrt(before * now)) {
          w_.factor[g] = std::min(rho / (1 - rho), largest_);
          ++extrapolated;
        }
      }
      if (extrapolated > 0) {
        for (std::size_t q = 0; q < n; ++q) {
          const double k = w_.factor[w_.chain_of[q]];
          if (k == 0) continue;  // exactly 0: the chain is not extrapolated
          contact_row& c = rows_[hot_[q]];
          // On a wall or the drum the normal impulse only (the file comment).
          const bool on_wall = !(movable(c.i) && movable(c.j));
          const double d_t = on_wall ? 0.0 : k * w_.change[2 * q], d_n = k * w_.change[2 * q + 1];
          c.r_t += d_t;
          c.r_n += d_n;
          apply_impulse(c, bodies_[c.i], bodies_[c.j], d_t, d_n);
        }
        have_previous_ = false;
        return extrapolated;
      }
    }
    w_.previous.swap(w_.change);
    have_previous_ = true;
    return 0;
  }

 private:
  bool movable(body::body_index b) const { return body::is_movable(bodies_[b]); }

  std::uint32_t root(std::uint32_t b) {
    while (w_.parent[b] != b) b = w_.parent[b] = w_.parent[w_.parent[b]];
    return b;
  }

  // The chains: the chosen points joined through the movable bodies they share.
  void find_chains() {
    constexpr std::uint32_t none = 0xFFFFFFFFu;
    w_.parent.resize(bodies_.size());
    for (std::uint32_t b = 0; b < w_.parent.size(); ++b) w_.parent[b] = b;
    for (const std::uint32_t a : hot_) {
      const contact_row& c = rows_[a];
      if (movable(c.i) && movable(c.j)) {
        const std::uint32_t x = root(c.i), y = root(c.j);
        if (x != y) w_.parent[x] = y;
      }
    }
    w_.label.assign(bodies_.size(), none);
    w_.chain_of.resize(hot_.size());
    w_.cohesive.clear();
    w_.chains = 0;
    for (std::size_t q = 0; q < hot_.size(); ++q) {
      const contact_row& c = rows_[hot_[q]];
      const std::uint32_t r = root(movable(c.i) ? c.i : c.j);
      if (w_.label[r] == none) {
        w_.label[r] = static_cast<std::uint32_t>(w_.chains++);
        w_.cohesive.push_back(0);
      }
      w_.chain_of[q] = w_.label[r];
      if constexpr (laws::BondingLaw<Law>) {
        if (Law::is_bonded(states_[hot_[q]])) w_.cohesive[w_.label[r]] = 1;
      }
    }
  }

  std::span<contact_row> rows_;
  std::span<const typename Law::point_state> states_;
  std::span<body::body_velocity> bodies_;
  std::span<const std::uint32_t> hot_;
  double largest_;
  chain_extrapolation_workspace& w_;
  bool have_previous_ = false;
};

}  // namespace cdbcm::solver

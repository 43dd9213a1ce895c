#pragma once
// Broad phase (physics.md §3.1): every unordered pair of bodies whose bounding circles, centred on
// the centres of mass, come closer than a search distance d,
//     |x_i - x_j| < R_i + R_j + d,
// and a Verlet list over it that only rebuilds when some body may have crossed its skin.
//
// The scene is bidisperse in size (cells R ~ 0.4 mm, balls R ~ 7.5 mm, 20x larger), so a single grid
// sized for the largest body would put hundreds of cells in each box. Instead:
//  - "small" bodies, R <= large_radius_factor x (median radius), go into a uniform grid of cell size
//    h >= 2 R_s + d, R_s the largest small radius, so that every small/small pair within reach lies in
//    the same or an adjacent cell;
//  - each "large" body queries the grid cells within R + R_s + d of its centre;
//  - large/large pairs come from a sort-and-sweep along x, so many large bodies stay cheap too.
// The grid is a counting sort of bodies by cell (CSR arrays), built in O(N), and the pairs are put in
// lexicographic (i, j) order by a counting sort on i, so the output is deterministic and the whole
// rebuild is O(N) for bounded neighbour counts. All buffers are members and are reused: once their
// capacities are reached, a rebuild allocates nothing.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cdbcm/error.hpp"
#include "cdbcm/geometry/vec.hpp"

namespace cdbcm::contact {

/// Two body indices, first < second.
using body_pair = std::pair<std::uint32_t, std::uint32_t>;

/// Tuning of the uniform-grid broad phase; the defaults suit polydisperse polygons with a few large balls.
struct broad_phase_settings {
  /// Bodies with R > this x the median radius are handled as large bodies (dimensionless, > 0).
  double large_radius_factor = 2.0;
  /// Upper bound on grid cells per small body (dimensionless, >= 1): sparse scenes get coarser cells
  /// instead of a huge, mostly empty grid.
  double max_cells_per_body = 4.0;
};

/// Uniform-grid broad phase: all body pairs whose bounding circles come closer than a search
/// distance. Bodies much larger than the median (balls among powder) are kept out of the grid and
/// tested against it by range queries, so that the cell size follows the small bodies.
class broad_phase {
 public:
  /// Returns false to exclude the pair (i, j), i < j, from the output.
  using pair_filter = std::function<bool(std::uint32_t, std::uint32_t)>;

  broad_phase() = default;
  /// Throws input_error naming the field if a setting is out of range.
  explicit broad_phase(const broad_phase_settings& settings) : settings_(settings) { validate_settings(); }

  /// Excludes pairs for which keep(i, j) is false (for example cells sharing only a Voronoi vertex,
  /// physics.md §5.3). An empty function keeps every pair.
  void set_pair_filter(pair_filter keep) { filter_ = std::move(keep); }

  /// Every pair (i < j) with |x_i - x_j| < R_i + R_j + search_distance, sorted lexicographically.
  /// centres (m) and radii (m, >= 0) have one entry per body; search_distance (m) >= 0. The returned
  /// reference stays valid until the next call. Throws input_error for mismatched sizes, a non-finite
  /// centre, a negative or non-finite radius or search distance.
  const std::vector<body_pair>& find_pairs(std::span<const geometry::vec2> centres,
                                           std::span<const double> radii, double search_distance) {
    validate_input(centres, radii, search_distance);
    pairs_.clear();
    raw_.clear();
    tests_ = 0;
    const std::size_t n = centres.size();
    large_.clear();
    small_.clear();
    if (n < 2) return pairs_;
    distance_ = search_distance;
    centres_ = centres;
    radii_ = radii;

    classify();
    build_grid();
    small_small_pairs();
    large_small_pairs();
    large_large_pairs();
    sort_pairs(n);
    return pairs_;
  }

  /// The pairs found by the last find_pairs call, sorted.
  const std::vector<body_pair>& pairs() const { return pairs_; }
  /// Number of bodies treated as large in the last call.
  std::size_t large_count() const { return large_.size(); }
  /// Grid cell size of the last call (m).
  double cell_size() const { return cell_; }
  /// Largest radius of the bodies counted as small in the last call (m).
  double small_radius() const { return small_radius_; }
  /// Candidate pairs whose distance was tested in the last call (a measure of the work done).
  std::size_t tests() const { return tests_; }

  /// The last result and what its getters report, for restart checkpoints (io/checkpoint.hpp).
  /// The grid arrays are scratch rebuilt by every find_pairs(); the settings and the pair filter
  /// are configuration, not saved.
  template <class Archive>
  void serialize(Archive& ar) {
    ar.io(pairs_);
    ar.io(small_);
    ar.io(large_);
    ar.io(small_radius_);
    ar.io(cell_);
    ar.io(origin_);
    ar.io(nx_);
    ar.io(ny_);
    ar.io(distance_);
    ar.io(tests_);
  }

 private:
  void validate_settings() const {
    require_positive("large_radius_factor", settings_.large_radius_factor);
    require_finite("max_cells_per_body", settings_.max_cells_per_body);
    if (!(settings_.max_cells_per_body >= 1))
      throw input_error("max_cells_per_body",
                        "must be >= 1, got " + detail::format_value(settings_.max_cells_per_body));
  }

  static void validate_input(std::span<const geometry::vec2> centres, std::span<const double> radii,
                             double search_distance) {
    require_non_negative("search_distance", search_distance);
    if (centres.size() != radii.size())
      throw input_error("radii", "has " + std::to_string(radii.size()) + " entries for " +
                                     std::to_string(centres.size()) + " centres");
    if (centres.size() > std::numeric_limits<std::uint32_t>::max())
      throw input_error("centres", "more bodies than 32-bit indices hold");
    for (std::size_t k = 0; k < centres.size(); ++k) {
      if (!geometry::is_finite(centres[k]))
        throw input_error("centres[" + std::to_string(k) + "]", "coordinate is NaN or infinite");
      if (!(std::isfinite(radii[k]) && radii[k] >= 0))
        throw input_error("radii[" + std::to_string(k) + "]",
                          "must be finite and >= 0, got " + detail::format_value(radii[k]));
    }
  }

  void classify() {
    const std::size_t n = centres_.size();
    sorted_radii_.assign(radii_.begin(), radii_.end());
    auto mid = sorted_radii_.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(sorted_radii_.begin(), mid, sorted_radii_.end());
    const double limit = settings_.large_radius_factor * *mid;
    // The grid is sized on the largest small body, not on the limit: the cells are as tight as the
    // classification allows.
    small_radius_ = 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      if (radii_[k] > limit) {
        large_.push_back(k);
      } else {
        small_.push_back(k);
        small_radius_ = std::max(small_radius_, radii_[k]);
      }
    }
  }

  void build_grid() {
    // The margin keeps a pair closer than 2 R_s + d in adjacent cells despite round-off in x / h.
    cell_ = (2 * small_radius_ + distance_) * (1 + 1e-9);
    cell_start_.clear();
    nx_ = ny_ = 0;
    if (small_.empty()) return;
    geometry::vec2 lo = centres_[small_[0]], hi = lo;
    for (const std::uint32_t k : small_) {
      lo = lo.cwiseMin(centres_[k]);
      hi = hi.cwiseMax(centres_[k]);
    }
    origin_ = lo;
    const geometry::vec2 extent = hi - lo;
    const double max_cells =
        std::max(16.0, settings_.max_cells_per_body * static_cast<double>(small_.size()));
    if (!(cell_ > 0)) {
      // Zero-size bodies and d = 0: no two can be closer than 0, but large bodies still query the grid.
      cell_ = std::max({extent.x(), extent.y(), 1.0}) / std::sqrt(max_cells);
    }
    auto cells_along = [&](double e) { return std::floor(e / cell_) + 1; };
    if (cells_along(extent.x()) * cells_along(extent.y()) > max_cells)
      cell_ =
          std::max({cell_, std::sqrt(extent.x() * extent.y() / max_cells), extent.maxCoeff() / max_cells});
    while (cells_along(extent.x()) * cells_along(extent.y()) > max_cells) cell_ *= 1.5;
    nx_ = static_cast<std::size_t>(cells_along(extent.x()));
    ny_ = static_cast<std::size_t>(cells_along(extent.y()));

    const std::size_t n_cells = nx_ * ny_;
    cell_start_.assign(n_cells + 1, 0);
    cell_of_.resize(small_.size());
    for (std::size_t s = 0; s < small_.size(); ++s) {
      const geometry::vec2& x = centres_[small_[s]];
      cell_of_[s] = static_cast<std::uint32_t>(cell_y(x.y()) * nx_ + cell_x(x.x()));
      ++cell_start_[cell_of_[s] + 1];
    }
    for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
    // Bodies are copied into cell order (positions, radii, ids side by side), so that a cell and its
    // neighbours are contiguous in memory whatever the body numbering.
    slot_position_.resize(small_.size());
    slot_radius_.resize(small_.size());
    slot_id_.resize(small_.size());
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t s = 0; s < small_.size(); ++s) {
      const std::uint32_t slot = fill_[cell_of_[s]]++;
      slot_position_[slot] = centres_[small_[s]];
      slot_radius_[slot] = radii_[small_[s]];
      slot_id_[slot] = small_[s];
    }
  }

  std::size_t cell_x(double x) const { return clamp_cell((x - origin_.x()) / cell_, nx_); }
  std::size_t cell_y(double y) const { return clamp_cell((y - origin_.y()) / cell_, ny_); }
  static std::size_t clamp_cell(double c, std::size_t count) {
    if (!(c > 0)) return 0;
    const double top = static_cast<double>(count - 1);
    return c >= top ? count - 1 : static_cast<std::size_t>(c);
  }

  void emit(std::uint32_t i, std::uint32_t j) {
    const body_pair p = i < j ? body_pair{i, j} : body_pair{j, i};
    if (filter_ && !filter_(p.first, p.second)) return;
    raw_.push_back(p);
  }

  /// Tests body (x, r, id) against the grid slots [begin, end).
  void test_slots(const geometry::vec2& x, double r, std::uint32_t id, std::uint32_t begin,
                  std::uint32_t end) {
    tests_ += end - begin;
    for (std::uint32_t q = begin; q < end; ++q) {
      const double reach = r + slot_radius_[q] + distance_;
      if ((x - slot_position_[q]).squaredNorm() < reach * reach) emit(id, slot_id_[q]);
    }
  }

  void small_small_pairs() {
    // Half of the 3x3 stencil (the cell itself, E, NW, N, NE) meets every adjacent pair of cells once.
    constexpr int offsets[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (std::size_t cy = 0; cy < ny_; ++cy) {
      for (std::size_t cx = 0; cx < nx_; ++cx) {
        const std::size_t c = cy * nx_ + cx;
        const std::uint32_t begin = cell_start_[c], end = cell_start_[c + 1];
        if (begin == end) continue;
        for (std::uint32_t p = begin; p < end; ++p)
          test_slots(slot_position_[p], slot_radius_[p], slot_id_[p], p + 1, end);
        for (const auto& o : offsets) {
          const auto ox = static_cast<std::ptrdiff_t>(cx) + o[0], oy = static_cast<std::ptrdiff_t>(cy) + o[1];
          if (ox < 0 || ox >= static_cast<std::ptrdiff_t>(nx_) || oy >= static_cast<std::ptrdiff_t>(ny_))
            continue;
          const auto d = static_cast<std::size_t>(oy) * nx_ + static_cast<std::size_t>(ox);
          if (cell_start_[d] == cell_start_[d + 1]) continue;
          for (std::uint32_t p = begin; p < end; ++p)
            test_slots(slot_position_[p], slot_radius_[p], slot_id_[p], cell_start_[d], cell_start_[d + 1]);
        }
      }
    }
  }

  void large_small_pairs() {
    if (small_.empty()) return;
    for (const std::uint32_t l : large_) {
      const geometry::vec2& x = centres_[l];
      const double reach = (radii_[l] + small_radius_ + distance_) * (1 + 1e-9);
      const geometry::vec2 lo = (x.array() - reach - origin_.array()) / cell_;
      const geometry::vec2 hi = (x.array() + reach - origin_.array()) / cell_;
      if (hi.x() < 0 || hi.y() < 0 || lo.x() >= static_cast<double>(nx_) ||
          lo.y() >= static_cast<double>(ny_))
        continue;
      const std::size_t x0 = clamp_cell(lo.x(), nx_), x1 = clamp_cell(hi.x(), nx_);
      const std::size_t y0 = clamp_cell(lo.y(), ny_), y1 = clamp_cell(hi.y(), ny_);
      for (std::size_t cy = y0; cy <= y1; ++cy) {
        // Skip the cells of the square that the disc of radius `reach` does not touch.
        const double by = origin_.y() + static_cast<double>(cy) * cell_;
        const double dy = std::max({by - x.y(), 0.0, x.y() - by - cell_});
        for (std::size_t cx = x0; cx <= x1; ++cx) {
          const double bx = origin_.x() + static_cast<double>(cx) * cell_;
          const double dx = std::max({bx - x.x(), 0.0, x.x() - bx - cell_});
          if (dx * dx + dy * dy >= reach * reach) continue;
          const std::size_t c = cy * nx_ + cx;
          test_slots(x, radii_[l], l, cell_start_[c], cell_start_[c + 1]);
        }
      }
    }
  }

  void large_large_pairs() {
    if (large_.size() < 2) return;
    // Sort-and-sweep along x on the intervals [x - R, x + R + d].
    sweep_.assign(large_.begin(), large_.end());
    auto left = [&](std::uint32_t k) { return centres_[k].x() - radii_[k]; };
    std::sort(sweep_.begin(), sweep_.end(), [&](std::uint32_t a, std::uint32_t b) {
      const double la = left(a), lb = left(b);
      return la < lb || (la == lb && a < b);
    });
    for (std::size_t p = 0; p < sweep_.size(); ++p) {
      const std::uint32_t i = sweep_[p];
      const double right = centres_[i].x() + radii_[i] + distance_;
      for (std::size_t q = p + 1; q < sweep_.size() && left(sweep_[q]) < right; ++q) {
        ++tests_;
        const std::uint32_t j = sweep_[q];
        const double reach = radii_[i] + radii_[j] + distance_;
        if ((centres_[i] - centres_[j]).squaredNorm() < reach * reach) emit(i, j);
      }
    }
  }

  void sort_pairs(std::size_t n) {
    offsets_.assign(n + 1, 0);
    for (const auto& p : raw_) ++offsets_[p.first + 1];
    for (std::size_t k = 0; k < n; ++k) offsets_[k + 1] += offsets_[k];
    pairs_.resize(raw_.size());
    fill_.assign(offsets_.begin(), offsets_.end() - 1);
    for (const auto& p : raw_) pairs_[fill_[p.first]++] = p;
    for (std::size_t k = 0; k < n; ++k)
      if (offsets_[k + 1] - offsets_[k] > 1)
        std::sort(pairs_.begin() + offsets_[k], pairs_.begin() + offsets_[k + 1]);
  }

  broad_phase_settings settings_{};
  pair_filter filter_;

  // Inputs of the current call.
  std::span<const geometry::vec2> centres_;
  std::span<const double> radii_;
  double distance_ = 0;

  // Classification and grid (reused buffers).
  std::vector<double> sorted_radii_;
  std::vector<std::uint32_t> small_, large_, sweep_;
  double small_radius_ = 0, cell_ = 0;
  geometry::vec2 origin_{0, 0};
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_of_, cell_start_, fill_, offsets_;
  std::vector<geometry::vec2> slot_position_;
  std::vector<double> slot_radius_;
  std::vector<std::uint32_t> slot_id_;
  std::size_t tests_ = 0;

  std::vector<body_pair> raw_, pairs_;
};

/// A Verlet neighbour list: the broad-phase pairs for d = alert + skin, rebuilt only when a pair within
/// the alert distance could be missing from it. If every body has moved by at most skin/2 (and its
/// bounding radius has not grown by more than what is left of that) since the last rebuild, any pair
/// now within R_i + R_j + alert was within R_i + R_j + alert + skin then, so the list still holds it.
/// The bounding circles are centred on the centres of mass, so rotations never invalidate the list.
class verlet_list {
 public:
  verlet_list() = default;
  /// alert_distance (m) >= 0 and skin (m) >= 0.
  verlet_list(double alert_distance, double skin, const broad_phase_settings& settings = {})
      : broad_(settings) {
    set_distances(alert_distance, skin);
  }

  /// Rebuilds the list if a body moved more than skin/2 since the last rebuild, the number of bodies
  /// changed, a rebuild was requested, or the update limit was reached; returns whether it rebuilt.
  bool update(std::span<const geometry::vec2> centres, std::span<const double> radii) {
    if (centres.size() != radii.size())
      throw input_error("radii", "has " + std::to_string(radii.size()) + " entries for " +
                                     std::to_string(centres.size()) + " centres");
    ++updates_since_rebuild_;
    rebuilt_ = must_rebuild_ || centres.size() != reference_centres_.size() ||
               (max_updates_ > 0 && updates_since_rebuild_ >= max_updates_) || moved_too_far(centres, radii);
    if (rebuilt_) {
      broad_.find_pairs(centres, radii, alert_ + skin_);
      reference_centres_.assign(centres.begin(), centres.end());
      reference_radii_.assign(radii.begin(), radii.end());
      must_rebuild_ = false;
      updates_since_rebuild_ = 0;
      ++rebuilds_;
    }
    return rebuilt_;
  }

  /// The same, with the distances given at each call (m); a change of either forces a rebuild.
  bool update(std::span<const geometry::vec2> centres, std::span<const double> radii, double alert_distance,
              double skin) {
    if (alert_distance != alert_ || skin != skin_) set_distances(alert_distance, skin);
    return update(centres, radii);
  }

  /// The next update rebuilds (for example after bonds broke and the pair filter changed its answers).
  void request_rebuild() { must_rebuild_ = true; }
  /// See broad_phase::set_pair_filter; forces a rebuild.
  void set_pair_filter(broad_phase::pair_filter keep) {
    broad_.set_pair_filter(std::move(keep));
    must_rebuild_ = true;
  }
  /// Rebuild at least every `count` updates (0: only on the displacement rule).
  void set_max_updates_between_rebuilds(std::size_t count) { max_updates_ = count; }

  /// Candidate pairs (i < j), sorted; valid until the next rebuild.
  const std::vector<body_pair>& pairs() const { return broad_.pairs(); }
  /// True if the last update rebuilt the candidate list.
  bool rebuilt_last_update() const { return rebuilt_; }
  /// Rebuilds since construction.
  std::size_t rebuild_count() const { return rebuilds_; }
  /// The search distance the list guarantees (m).
  double alert_distance() const { return alert_; }
  /// Extra margin of the stored list beyond the alert distance (m).
  double skin() const { return skin_; }
  /// The grid broad phase that builds the list.
  const broad_phase& grid() const { return broad_; }

  /// Everything that decides later rebuilds and the pair order, for restart checkpoints
  /// (io/checkpoint.hpp).
  template <class Archive>
  void serialize(Archive& ar) {
    ar.io(broad_);
    ar.io(alert_);
    ar.io(skin_);
    ar.io(reference_centres_);
    ar.io(reference_radii_);
    ar.io(must_rebuild_);
    ar.io(rebuilt_);
    ar.io(max_updates_);
    ar.io(updates_since_rebuild_);
    ar.io(rebuilds_);
  }

 private:
  void set_distances(double alert_distance, double skin) {
    require_non_negative("alert_distance", alert_distance);
    require_non_negative("skin", skin);
    alert_ = alert_distance;
    skin_ = skin;
    must_rebuild_ = true;
  }

  bool moved_too_far(std::span<const geometry::vec2> centres, std::span<const double> radii) const {
    const double half = 0.5 * skin_;
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const double move2 = (centres[k] - reference_centres_[k]).squaredNorm();
      const double growth = radii[k] - reference_radii_[k];
      // A NaN also triggers the rebuild, whose validation then reports it.
      if (!std::isfinite(move2) || !std::isfinite(growth)) return true;
      if (growth > 0 ? std::sqrt(move2) + growth > half : move2 > half * half) return true;
    }
    return false;
  }

  broad_phase broad_;
  double alert_ = 0, skin_ = 0;
  std::vector<geometry::vec2> reference_centres_;
  std::vector<double> reference_radii_;
  bool must_rebuild_ = true, rebuilt_ = false;
  std::size_t max_updates_ = 0, updates_since_rebuild_ = 0, rebuilds_ = 0;
};

}  // namespace cdbcm::contact

#pragma once
// Union-find over n elements with path halving and union by size: the fragments of the Bonded
// Cell Method are the connected components of cells through intact interfaces (physics.md
// section 5.4). Components only ever split as bonds break, so callers rebuild a parent's sets
// from its live bonds rather than trying to undo unions.

#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace cdbcm::bcm {

/// Union-find over 0..n-1 with path halving and union by size: the fragments of a parent are
/// the classes of its cells under "joined by a bond with an intact point".
class disjoint_sets {
 public:
  /// n singletons.
  explicit disjoint_sets(std::uint32_t n = 0) { reset(n); }

  /// n singletons 0..n-1 (keeps the capacity: no allocation when n does not grow).
  void reset(std::uint32_t n) {
    parent_.resize(n);
    size_.assign(n, 1);
    std::iota(parent_.begin(), parent_.end(), 0u);
  }

  /// Number of elements.
  std::uint32_t size() const { return static_cast<std::uint32_t>(parent_.size()); }

  /// Representative of x's class (compresses the path on the way).
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }

  /// Joins the sets of a and b; returns false if they were already one set.
  bool unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    return true;
  }

  /// True if a and b are in the same class.
  bool connected(std::uint32_t a, std::uint32_t b) { return find(a) == find(b); }

 private:
  std::vector<std::uint32_t> parent_, size_;
};

}  // namespace cdbcm::bcm

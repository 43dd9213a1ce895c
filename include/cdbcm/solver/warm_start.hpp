#pragma once
// Warm start: the impulses of the previous step, looked up by contact identity.
//
// A contact point's identity is its body pair plus the features that touch (edge and vertex
// indices from the narrow phase), never its position, so a point keeps its impulse while it
// slides and loses it when the features change (vertex-side becoming side-side, say).
// The table is an open-addressing hash map rebuilt every step: O(1) per point, no allocation
// once its capacity has grown to the number of contacts, and results independent of the
// table's internal order (it is only queried).

#include <bit>
#include <cstdint>
#include <vector>

namespace cdbcm::solver {

/// Identity of a contact point: the pair (candidate, antagonist or wall) and the feature key.
struct contact_key {
  std::uint64_t pair = 0;     ///< (candidate << 32) | antagonist, walls use ids from wall_id_base
  std::uint32_t feature = 0;  ///< narrow-phase feature key, or the bond point index
  /// Same pair and feature.
  friend bool operator==(const contact_key&, const contact_key&) = default;
};

inline constexpr std::uint32_t wall_id_base = 0xFFF00000u;

inline std::uint64_t pair_key(std::uint32_t candidate, std::uint32_t antagonist) {
  return (static_cast<std::uint64_t>(candidate) << 32) | antagonist;
}

/// Open-addressing hash table from contact_key to the last step's impulse (or any Value):
/// the warm start. Sized once per step, no allocation when the number of points does not grow.
template <class Value>
class contact_table {
 public:
  /// Empties the table and makes room for n entries at a load factor of at most 1/2.
  void reset(std::size_t n) {
    const std::size_t wanted = std::bit_ceil(std::max<std::size_t>(16, 2 * n));
    if (slots_.size() < wanted) slots_.resize(wanted);
    for (auto& s : slots_) s.used = false;
    mask_ = slots_.size() - 1;
    size_ = 0;
  }

  /// Inserts or overwrites. reset() must have made room for every entry inserted since.
  void insert(const contact_key& key, const Value& value) {
    std::size_t k = hash(key) & mask_;
    while (slots_[k].used && !(slots_[k].key == key)) k = (k + 1) & mask_;
    if (!slots_[k].used) ++size_;
    slots_[k] = {key, value, true};
  }

  /// The stored value, or nullptr.
  const Value* find(const contact_key& key) const {
    if (slots_.empty()) return nullptr;
    std::size_t k = hash(key) & mask_;
    while (slots_[k].used) {
      if (slots_[k].key == key) return &slots_[k].value;
      k = (k + 1) & mask_;
    }
    return nullptr;
  }

  /// Number of entries.
  std::size_t size() const { return size_; }

  /// Slots (layout included) and counters, for restart checkpoints (io/checkpoint.hpp): a
  /// restored table answers every lookup and grows exactly as the original.
  template <class Archive>
  void serialize(Archive& ar) {
    ar.io(slots_);
    ar.io(mask_);
    ar.io(size_);
  }

 private:
  struct slot {
    contact_key key;
    Value value{};
    bool used = false;
  };
  static std::size_t hash(const contact_key& key) {
    std::uint64_t h = key.pair * 0x9E3779B97F4A7C15ull ^ (key.feature + 0x632BE59BD9B4E019ull);
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 32;
    return static_cast<std::size_t>(h);
  }
  std::vector<slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace cdbcm::solver

#pragma once
// Warm start: the impulses of the previous step, looked up by contact identity.
//
// A contact point's identity is its body pair plus the features that touch (edge and vertex
// indices from the narrow phase), never its position, so a point keeps its impulse while it
// slides and loses it when the features change (vertex-side becoming side-side, say).
// The table is an open-addressing hash map rebuilt every step: O(1) per point, no allocation
// once its capacity has grown to the number of contacts, and results independent of the
// table's internal order (it is only queried).

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>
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
/// the warm start. Sized once per step, no allocation once it has grown to the step's entries.
///
/// Layout. The probed slots hold only the key and an index (16 bytes, four to a cache line); the
/// values sit in a dense array in insertion order. A lookup that misses touches one slot line,
/// one that hits touches one value more. With the values in the slots (160 bytes each with a
/// manifold) the table sized for the full-scale mill's cell pairs took megabytes, and every lookup
/// and the clearing of every slot at each step went to memory (docs/performance.md, "Detection and warm
/// start at the cell level"). Lookups do not depend on the capacity, the probing order or the
/// growth history: the table is only queried, so a checkpoint stores the entries and the restored
/// table answers alike.
template <class Value>
class contact_table {
 public:
  /// Empties the table and makes room for n entries at a load factor of at most 1/2; it grows
  /// beyond that by itself (n is a hint: the expected number of entries).
  void reset(std::size_t n) {
    slots_.assign(slot_count_for(n), slot{});
    mask_ = slots_.size() - 1;
    keys_.clear();
    values_.clear();
  }
  /// Inserts or overwrites.
  void insert(const contact_key& key, const Value& value) {
    if (2 * (keys_.size() + 1) > slots_.size()) grow();
    std::size_t k = hash(key) & mask_;
    while (slots_[k].index != empty && !slots_[k].holds(key)) k = (k + 1) & mask_;
    if (slots_[k].index != empty) {
      values_[slots_[k].index] = value;
      return;
    }
    slots_[k] = {key.pair, key.feature, static_cast<std::uint32_t>(keys_.size())};
    keys_.push_back(key);
    values_.push_back(value);
  }
  /// The stored value, or nullptr (valid until the next insert or reset).
  const Value* find(const contact_key& key) const {
    if (slots_.empty()) return nullptr;
    std::size_t k = hash(key) & mask_;
    while (slots_[k].index != empty) {
      if (slots_[k].holds(key)) return &values_[slots_[k].index];
      k = (k + 1) & mask_;
    }
    return nullptr;
  }
  /// Number of entries.
  std::size_t size() const { return keys_.size(); }
  /// The entries in insertion order, for restart checkpoints (io/checkpoint.hpp); a restored
  /// table is rebuilt from them.
  template <class Archive>
  void serialize(Archive& ar) {
    ar.io(keys_);
    ar.io(values_);
    if constexpr (Archive::loading) {
      if (keys_.size() != values_.size())
        throw std::runtime_error("contact_table: keys and values differ in number");
      std::vector<contact_key> keys = std::move(keys_);
      std::vector<Value> values = std::move(values_);
      reset(keys.size());
      for (std::size_t e = 0; e < keys.size(); ++e) insert(keys[e], values[e]);
    }
  }

 private:
  static constexpr std::uint32_t empty = 0xFFFFFFFFu;
  struct slot {
    std::uint64_t pair = 0;
    std::uint32_t feature = 0;
    std::uint32_t index = empty;  // into keys_ and values_
    bool holds(const contact_key& key) const { return pair == key.pair && feature == key.feature; }
  };
  static_assert(sizeof(slot) == 16);

  static std::size_t slot_count_for(std::size_t n) { return std::bit_ceil(std::max<std::size_t>(16, 2 * n)); }

  // Doubles the slots and re-inserts the entries in their order (the values stay where they are).
  void grow() {
    slots_.assign(2 * std::max<std::size_t>(slots_.size(), 8), slot{});
    mask_ = slots_.size() - 1;
    for (std::uint32_t e = 0; e < keys_.size(); ++e) {
      std::size_t k = hash(keys_[e]) & mask_;
      while (slots_[k].index != empty) k = (k + 1) & mask_;
      slots_[k] = {keys_[e].pair, keys_[e].feature, e};
    }
  }

  static std::size_t hash(const contact_key& key) {
    std::uint64_t h = key.pair * 0x9E3779B97F4A7C15ull ^ (key.feature + 0x632BE59BD9B4E019ull);
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 32;
    return static_cast<std::size_t>(h);
  }

  std::vector<slot> slots_;
  std::vector<contact_key> keys_;
  std::vector<Value> values_;
  std::size_t mask_ = 0;
};
}  // namespace cdbcm::solver

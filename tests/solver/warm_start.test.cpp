// The warm-start table (solver/warm_start.hpp): lookups by contact identity that do not depend on
// the table's capacity, its growth or a checkpoint round trip.
#include "cdbcm/solver/warm_start.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

#include "cdbcm/io/checkpoint.hpp"
#include "cdbcm/laws/local_problem.hpp"

using namespace cdbcm;
using namespace cdbcm::solver;

namespace {
// Keys shaped like the simulation's: neighbouring body pairs (consecutive indices, so that their
// hashes are not spread by construction), a few features each, some against walls.
std::vector<contact_key> keys_of(std::uint32_t pairs) {
  std::vector<contact_key> keys;
  for (std::uint32_t p = 0; p < pairs; ++p) {
    const std::uint64_t pair = p % 7 == 0 ? pair_key(p, wall_id_base) : pair_key(p, p + 1);
    for (std::uint32_t f = 0; f < 3; ++f) keys.push_back({pair, (p << 3) ^ f});
  }
  return keys;
}

laws::impulse2 value_of(std::size_t e) {
  return {0.5 * static_cast<double>(e), -1.0 - static_cast<double>(e)};
}
}  // namespace

TEST_SUITE("solver/warm_start") {
  TEST_CASE("every entry is found, absent keys are not, whatever the initial size") {
    const std::vector<contact_key> keys = keys_of(3000);
    for (const std::size_t hint : {std::size_t{0}, std::size_t{10}, keys.size(), 4 * keys.size()}) {
      CAPTURE(hint);
      contact_table<laws::impulse2> table;
      table.reset(hint);
      // Only the even entries go in; the odd ones must stay absent through the growth.
      for (std::size_t e = 0; e < keys.size(); e += 2) table.insert(keys[e], value_of(e));
      CHECK(table.size() == (keys.size() + 1) / 2);
      std::size_t wrong = 0;
      for (std::size_t e = 0; e < keys.size(); ++e) {
        const laws::impulse2* r = table.find(keys[e]);
        if (e % 2 == 1) {
          wrong += r != nullptr;
        } else {
          wrong += r == nullptr || r->t != value_of(e).t || r->n != value_of(e).n;
        }
      }
      CHECK(wrong == 0);
    }
  }

  TEST_CASE("insert overwrites an entry, reset empties the table") {
    contact_table<laws::impulse2> table;
    table.reset(1);
    const contact_key k{pair_key(4, 9), 17};
    table.insert(k, {1, 2});
    table.insert(k, {3, 4});
    CHECK(table.size() == 1);
    REQUIRE(table.find(k) != nullptr);
    CHECK(table.find(k)->t == 3);
    CHECK(table.find(k)->n == 4);
    CHECK(table.find({pair_key(4, 9), 16}) == nullptr);
    CHECK(table.find({pair_key(9, 4), 17}) == nullptr);  // the pair is ordered (candidate, antagonist)
    table.reset(1);
    CHECK(table.size() == 0);
    CHECK(table.find(k) == nullptr);
  }

  TEST_CASE("a checkpoint round trip restores every answer") {
    const std::vector<contact_key> keys = keys_of(500);
    contact_table<laws::impulse2> table;
    table.reset(0);
    for (std::size_t e = 0; e < keys.size(); e += 3) table.insert(keys[e], value_of(e));
    io::checkpoint_writer w("table");
    w.io(table);
    contact_table<laws::impulse2> restored;
    restored.reset(1);
    restored.insert({pair_key(1, 2), 99}, {7, 7});  // stale contents the load must replace
    io::checkpoint_reader r(w.contents(), "memory", "table");
    r.io(restored);
    r.finish();
    CHECK(restored.size() == table.size());
    CHECK(restored.find({pair_key(1, 2), 99}) == nullptr);
    std::size_t differ = 0;
    for (const contact_key& k : keys) {
      const laws::impulse2 *a = table.find(k), *b = restored.find(k);
      differ += (a == nullptr) != (b == nullptr) || (a != nullptr && (a->t != b->t || a->n != b->n));
    }
    CHECK(differ == 0);
  }
}

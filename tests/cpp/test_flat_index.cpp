// Specification of the library's flat index structures (flat_index.hpp), each checked against
// the standard container it replaces over long random operation streams.
#include <becca/core/flat_index.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace {

using becca::detail::U64Map;
using becca::detail::WeightHeap;

std::vector<std::uint64_t> values_of(const U64Map& map, std::uint64_t key) {
  std::vector<std::uint64_t> out;
  map.find_each(key, [&](std::uint64_t v) {
    out.push_back(v);
    return false;
  });
  std::sort(out.begin(), out.end());
  return out;
}

TEST(U64Map, EmptyFindsNothing) {
  U64Map map;
  EXPECT_EQ(map.find(0), U64Map::kEmpty);
  EXPECT_FALSE(map.erase(0, 0));
  EXPECT_FALSE(map.replace(0, 0, 1));
  EXPECT_TRUE(map.empty());
}

TEST(U64Map, KeysZeroAndMaxAreOrdinaryKeys) {
  U64Map map;
  map.insert(0, 7);
  map.insert(~std::uint64_t{0}, 8);
  EXPECT_EQ(map.find(0), 7u);
  EXPECT_EQ(map.find(~std::uint64_t{0}), 8u);
  EXPECT_TRUE(map.erase(0, 7));
  EXPECT_EQ(map.find(0), U64Map::kEmpty);
  EXPECT_EQ(map.find(~std::uint64_t{0}), 8u);
}

TEST(U64Map, RepeatedKeysKeepEveryValue) {
  U64Map map;
  for (std::uint64_t v = 0; v < 5; ++v) map.insert(42, v);
  EXPECT_EQ(values_of(map, 42), (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(map.erase(42, 2));
  EXPECT_FALSE(map.erase(42, 2));
  EXPECT_TRUE(map.replace(42, 4, 9));
  EXPECT_EQ(values_of(map, 42), (std::vector<std::uint64_t>{0, 1, 3, 9}));
  EXPECT_EQ(map.size(), 4u);
}

// Random inserts, erases and replaces over few distinct keys (long probe runs, repeated keys,
// wrap-around at the table's end), compared with std::multimap after every operation.
TEST(U64Map, MatchesAMultimapOverARandomStream) {
  std::mt19937_64 rng(3);
  U64Map map;
  std::multimap<std::uint64_t, std::uint64_t> reference;
  std::uint64_t next_value = 0;
  for (int op = 0; op < 40000; ++op) {
    const std::uint64_t key = rng() % 300;
    const unsigned kind = rng() % 10;
    if (kind < 5 || reference.empty()) {
      map.insert(key, next_value);
      reference.emplace(key, next_value);
      ++next_value;
    } else {
      auto it = reference.begin();
      std::advance(it, static_cast<long>(rng() % std::min<std::size_t>(reference.size(), 64)));
      if (kind < 8) {
        ASSERT_TRUE(map.erase(it->first, it->second));
        reference.erase(it);
      } else {
        ASSERT_TRUE(map.replace(it->first, it->second, next_value));
        it->second = next_value++;
      }
    }
    ASSERT_EQ(map.size(), reference.size());
    if (op % 97 == 0 || op > 39900) {
      for (std::uint64_t k = 0; k < 300; ++k) {
        std::vector<std::uint64_t> expected;
        for (auto [a, b] = reference.equal_range(k); a != b; ++a) expected.push_back(a->second);
        std::sort(expected.begin(), expected.end());
        ASSERT_EQ(values_of(map, k), expected) << "key " << k << " after op " << op;
      }
    }
  }
  map.clear();
  EXPECT_EQ(map.find(1), U64Map::kEmpty);
  map.insert(1, 2);
  EXPECT_EQ(map.find(1), 2u);
}

// Dense slots as the library keeps them: push at the end, erase any slot and move the last
// one into its place, re-weight any; the top must always be the first (weight, id) of a set.
TEST(WeightHeap, TopIsTheLowestWeightThenLowestIdOverARandomStream) {
  std::mt19937_64 rng(5);
  WeightHeap heap;
  std::set<std::pair<double, std::uint64_t>> reference;
  std::vector<std::pair<double, std::uint64_t>> slots;  // slot -> (weight, id)
  std::uint64_t next_id = 0;
  for (int op = 0; op < 30000; ++op) {
    const unsigned kind = rng() % 10;
    // few distinct weights, so ties on the weight are frequent
    const double weight = static_cast<double>(rng() % 8) * 0.5;
    if (kind < 5 || slots.empty()) {
      heap.push(slots.size(), weight, next_id);
      reference.emplace(weight, next_id);
      slots.emplace_back(weight, next_id++);
    } else if (kind < 8) {
      const std::size_t slot = rng() % slots.size();
      heap.erase(slot);
      reference.erase(slots[slot]);
      const std::size_t last = slots.size() - 1;
      if (slot != last) {
        heap.move_slot(last, slot);
        slots[slot] = slots[last];
      }
      slots.pop_back();
    } else {
      const std::size_t slot = rng() % slots.size();
      reference.erase(slots[slot]);
      slots[slot].first = weight;
      reference.insert(slots[slot]);
      heap.update(slot, weight);
    }
    ASSERT_EQ(heap.size(), reference.size());
    if (!slots.empty()) ASSERT_EQ(slots[heap.top_slot()], *reference.begin()) << "after op " << op;
  }
  heap.clear();
  EXPECT_TRUE(heap.empty());
}

}  // namespace

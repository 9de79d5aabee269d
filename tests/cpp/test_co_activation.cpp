// Specification of the co-activation counts and the coarse recording view (docs/algorithm.md,
// "Coarse recording view"): counting, which bits refine a coarser bit, the guards (support,
// always-on bits, excluded bits, thermometer codes), restoring counts.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "becca/core/co_activation.hpp"

#include "test_states.hpp"

namespace {

using becca::CoActivation;
using S = becca::State<64>;
using becca_test::bits;

// A quantity sensed twice: coarse bins 0-1 (bits 0, 1) and fine bins 2-5 (bits 2..5), fine bins
// 2, 3 inside coarse bin 0 and 4, 5 inside coarse bin 1; a second, unrelated one-hot pair (bits
// 6, 7); bit 8 is a command bit. Every fine bin is visited `repeats` times.
CoActivation<64> two_resolutions(int repeats) {
  CoActivation<64> counts(9);
  for (int r = 0; r < repeats; ++r)
    for (int fine = 2; fine < 6; ++fine) {
      const int coarse = fine < 4 ? 0 : 1;
      counts.observe(bits({coarse, fine, 6 + (r + fine) % 2, 8}));
    }
  return counts;
}

S command_bits() { return bits({8}); }

// x in 0..2, 10 times each, as a thermometer code: "x > 0" (bit 0) and "x > 1" (bit 1).
CoActivation<64> thermometer() {
  CoActivation<64> counts(2);
  for (int r = 0; r < 30; ++r) {
    const int x = r % 3;
    S s;
    if (x > 0) s.set(0);
    if (x > 1) s.set(1);
    counts.observe(s);
  }
  return counts;
}

TEST(CoActivation, CountsEachPairOfBitsSetTogether) {
  CoActivation<64> counts(4);
  counts.observe(bits({0, 1}));
  counts.observe(bits({0, 2}));
  counts.observe(bits({0, 1, 2}));
  EXPECT_EQ(counts.states(), 3u);
  EXPECT_EQ(counts.count(0), 3u);
  EXPECT_EQ(counts.count(1), 2u);
  EXPECT_EQ(counts.together(0, 1), 2u);
  EXPECT_EQ(counts.together(1, 0), 2u);
  EXPECT_EQ(counts.together(1, 2), 1u);
  EXPECT_EQ(counts.together(3, 0), 0u);
}

TEST(CoActivation, RejectsBadSizesStatesAndIndices) {
  EXPECT_THROW(CoActivation<64>(0), std::invalid_argument);
  EXPECT_THROW(CoActivation<64>(65), std::invalid_argument);
  CoActivation<64> counts(4);
  EXPECT_THROW(counts.observe(bits({4})), std::invalid_argument);
  EXPECT_THROW(counts.together(4, 0), std::out_of_range);
  EXPECT_THROW(counts.coarse_view({}, 0, 0.8), std::invalid_argument);
  EXPECT_THROW(counts.coarse_view({}, 1, 1.5), std::invalid_argument);
}

TEST(CoActivation, TheCoarseViewLeavesOutTheFinerBinsOfAQuantitySensedTwice) {
  const auto counts = two_resolutions(10);
  // Fine bits 2..5 refine coarse bits 0, 1; the unrelated pair 6, 7 and the coarse bits stay;
  // the command bit is excluded.
  EXPECT_EQ(counts.coarse_view(command_bits(), 10, 0.8), bits({0, 1, 6, 7}));
}

TEST(CoActivation, ARefinementNeedsSupport) {
  const auto counts = two_resolutions(10);  // each fine bit seen 10 times
  EXPECT_EQ(counts.coarse_view(command_bits(), 11, 0.8), bits({0, 1, 2, 3, 4, 5, 6, 7}));
}

TEST(CoActivation, ABitThatIsAlwaysOnIsRefinedByNone) {
  // Bit 0 is always on: every bit implies it, and bits 1, 2 (one-hot) even add up to it. It is set
  // in all states, above max_frequency, so nothing is left out on its account.
  CoActivation<64> counts(3);
  for (int r = 0; r < 20; ++r) counts.observe(bits({0, 1 + r % 2}));
  EXPECT_EQ(counts.coarse_view({}, 5, 0.8), bits({0, 1, 2}));
  // With the guard off (max_frequency 1) bits 1, 2 are refinements of bit 0.
  EXPECT_EQ(counts.coarse_view({}, 5, 1.0), bits({0}));
}

TEST(CoActivation, AThermometerCodeIsNotARefinement) {
  // Bit 1 ("x > 1") implies bit 0 ("x > 0") but does not cover it.
  const auto counts = thermometer();
  EXPECT_EQ(counts.coarse_view({}, 5, 0.8), bits({0, 1}));
}

TEST(CoActivation, WithoutTheCoverConditionEveryImpliedBitGoes) {
  // The thermometer code of the test above: bit 1 implies bit 0 without covering it.
  const auto counts = thermometer();
  EXPECT_EQ(counts.coarse_view({}, 5, 0.8, /*require_cover=*/false), bits({0}));
  // A bin straddling two coarse bins implies neither and stays: bits 0, 1 coarse; 2 inside 0;
  // 3 straddles (on with 0 or with 1); 4 inside 1.
  CoActivation<64> straddle(5);
  for (int r = 0; r < 10; ++r) {
    straddle.observe(bits({0, 2}));
    straddle.observe(bits({0, 3}));
    straddle.observe(bits({1, 3}));
    straddle.observe(bits({1, 4}));
  }
  EXPECT_EQ(straddle.coarse_view({}, 5, 0.8, false), bits({0, 1, 3}));
  EXPECT_EQ(straddle.coarse_view({}, 5, 0.8, true), bits({0, 1, 2, 3, 4}));  // no partition
}

TEST(CoActivation, RefinersMustNeverBeOnTogether) {
  // Bits 1 and 2 are each only on with bit 0 and their counts add up to bit 0's, but they are on
  // together once (and bit 0 is on alone once): not a partition of bit 0, so both stay.
  CoActivation<64> counts(4);
  for (int r = 0; r < 10; ++r) counts.observe(bits({0, 1}));
  for (int r = 0; r < 10; ++r) counts.observe(bits({0, 2}));
  counts.observe(bits({0, 1, 2}));
  counts.observe(bits({0}));
  for (int r = 0; r < 10; ++r) counts.observe(bits({3}));
  ASSERT_EQ(counts.count(1) + counts.count(2), counts.count(0));
  EXPECT_EQ(counts.coarse_view({}, 5, 0.8), bits({0, 1, 2, 3}));
}

TEST(CoActivation, ExcludedBitsAreNeitherKeptNorCoarser) {
  // Bits 0 (coarse) and 1, 2 (fine) as in a refinement, but the coarse bit is excluded: the fine
  // bits refine nothing that counts and stay.
  CoActivation<64> counts(4);
  for (int r = 0; r < 20; ++r) counts.observe(bits({0, 1 + r % 2}));
  for (int r = 0; r < 20; ++r) counts.observe(bits({3}));
  EXPECT_EQ(counts.coarse_view(bits({0}), 5, 0.8), bits({1, 2, 3}));
  EXPECT_EQ(counts.coarse_view({}, 5, 0.8), bits({0, 3}));
}

TEST(CoActivation, BitsNeverSeenStayInTheView) {
  CoActivation<64> counts(4);
  for (int r = 0; r < 10; ++r) counts.observe(bits({0}));
  EXPECT_EQ(counts.coarse_view({}, 1, 0.8), bits({0, 1, 2, 3}));
}

TEST(CoActivation, SetCountsRestoresAndRejectsImpossibleCounts) {
  const auto counts = two_resolutions(3);
  CoActivation<64> restored(9);
  restored.set_counts(counts.states(), counts.pairs());
  EXPECT_EQ(restored.pairs(), counts.pairs());
  EXPECT_EQ(restored.coarse_view(command_bits(), 3, 0.8), counts.coarse_view(command_bits(), 3, 0.8));

  std::vector<std::uint64_t> asymmetric = counts.pairs();
  asymmetric[0 * 9 + 2] += 1;
  EXPECT_THROW(restored.set_counts(counts.states(), asymmetric), std::invalid_argument);
  std::vector<std::uint64_t> above = counts.pairs();
  above[1 * 9 + 1] = counts.states() + 1;
  EXPECT_THROW(restored.set_counts(counts.states(), above), std::invalid_argument);
  EXPECT_THROW(restored.set_counts(counts.states(), std::vector<std::uint64_t>(80, 0)), std::invalid_argument);
  EXPECT_EQ(restored.pairs(), counts.pairs());  // a refused restore leaves the counts as they were
}


// ---- One-hot groups (one_hot_group; docs/algorithm.md, "Goal-group replay") ----

std::vector<std::size_t> group_of(const CoActivation<64>& counts, std::size_t bit, const S& exclude = {},
                                  std::size_t budget = 100000) {
  return counts.one_hot_group(bit, exclude, budget);
}

TEST(OneHotGroup, TheBinsOfEachSensorAreFound) {
  const auto counts = two_resolutions(10);
  // Coarse bins 0, 1 are a group; so is the pair 6, 7.
  EXPECT_EQ(group_of(counts, 0, command_bits()), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(group_of(counts, 7, command_bits()), (std::vector<std::size_t>{6, 7}));
  // A fine bin's answer mixes resolutions: most counted first, coarse bin 0 and the fine bins of
  // coarse bin 1 are also one on in every state, and that set is found before the fine bins alone.
  EXPECT_EQ(group_of(counts, 4, command_bits()), (std::vector<std::size_t>{0, 4, 5}));
  EXPECT_EQ(group_of(counts, 4, command_bits() | bits({0, 1})), (std::vector<std::size_t>{2, 3, 4, 5}));
  // Bit 8 (on in every state) is a group of its own, unless excluded.
  EXPECT_EQ(group_of(counts, 8), (std::vector<std::size_t>{8}));
  EXPECT_TRUE(group_of(counts, 8, command_bits()).empty());
}

// Sensor A: bits 0, 1, 2 (one on in every state). Sensor B: bits 3, 4. Bit 3 is never on with
// bit 0 and is counted more than bits 1, 2.
CoActivation<64> two_sensors() {
  CoActivation<64> counts(5);
  for (int r = 0; r < 10; ++r) counts.observe(bits({0, 4}));
  for (int r = 0; r < 15; ++r) counts.observe(bits({1, 3}));
  for (int r = 0; r < 15; ++r) counts.observe(bits({2, 3}));
  for (int r = 0; r < 5; ++r) counts.observe(bits({1, 4}));
  return counts;
}

TEST(OneHotGroup, ABitOfAnotherSensorNeverSeenWithTheGoalBitDoesNotMisleadTheSearch) {
  // The most counted exclusive bit first would take bit 3 for bit 0's group and then find no
  // group; the exact search backs out of it.
  const auto counts = two_sensors();
  ASSERT_GT(counts.count(3), counts.count(1));
  ASSERT_EQ(counts.together(0, 3), 0u);
  EXPECT_EQ(group_of(counts, 0), (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(group_of(counts, 3), (std::vector<std::size_t>{3, 4}));
}

TEST(OneHotGroup, NoGroupForABitNeverSeenExcludedOrBeyondTheBudget) {
  const auto counts = two_sensors();
  EXPECT_TRUE(CoActivation<64>(4).one_hot_group(0, {}).empty());  // nothing counted
  EXPECT_TRUE(group_of(counts, 0, bits({0})).empty());
  EXPECT_TRUE(group_of(counts, 0, {}, 2).empty());  // the search needs more nodes than 2
  // A bit whose exclusive bits cannot add up to the states: no group.
  CoActivation<64> partial(3);
  for (int r = 0; r < 5; ++r) partial.observe(bits({0}));
  for (int r = 0; r < 5; ++r) partial.observe(bits({1, 2}));
  partial.observe(bits({}));
  EXPECT_TRUE(group_of(partial, 0).empty());
  EXPECT_THROW(counts.one_hot_group(5, {}), std::out_of_range);
}

// On random streams of planted one-hot sensors plus noise bits, every group found is a valid
// one (pairwise never together, counts adding up to the states), and each planted sensor whose
// bins were all seen is found from each of its bins.
TEST(OneHotGroup, RandomPlantedSensorsAreFoundAndEveryAnswerIsAOneHotGroup) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const std::size_t sizes[3] = {2 + rng() % 4, 2 + rng() % 5, 2 + rng() % 3};
    std::vector<std::vector<std::size_t>> sensors;
    std::size_t next = 0;
    for (std::size_t size : sizes) {
      std::vector<std::size_t> g;
      for (std::size_t i = 0; i < size; ++i) g.push_back(next++);
      sensors.push_back(g);
    }
    const std::size_t noise = next, n_bits = next + 4;
    CoActivation<64> counts(n_bits);
    for (int t = 0; t < 200; ++t) {
      S s;
      for (const auto& g : sensors) s.set(g[rng() % g.size()]);
      for (std::size_t b = noise; b < n_bits; ++b)
        if (rng() % 4 == 0) s.set(b);
      counts.observe(s);
    }
    for (std::size_t bit = 0; bit < n_bits; ++bit) {
      const auto group = group_of(counts, bit);
      if (group.empty()) continue;
      std::uint64_t total = 0;
      for (std::size_t a : group) {
        total += counts.count(a);
        for (std::size_t b : group)
          if (a != b) EXPECT_EQ(counts.together(a, b), 0u);
      }
      EXPECT_EQ(total, counts.states()) << "trial " << trial << " bit " << bit;
    }
    for (const auto& g : sensors) {
      bool all_seen = true;
      for (std::size_t b : g) all_seen = all_seen && counts.count(b) > 0;
      if (!all_seen) continue;
      for (std::size_t b : g) EXPECT_EQ(group_of(counts, b), g) << "trial " << trial << " bit " << b;
    }
  }
}

}  // namespace

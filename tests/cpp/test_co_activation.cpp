// Specification of the co-activation counts and the coarse recording view (docs/algorithm.md,
// "Coarse recording view"): counting, which bits refine a coarser bit, the guards (support,
// always-on bits, excluded bits, thermometer codes), restoring counts.
#include <gtest/gtest.h>

#include <cstdint>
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

}  // namespace

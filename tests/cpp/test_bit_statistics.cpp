// Specification of the bit statistics and the learned projection (docs/algorithm.md, "Learned
// projection" and "Loop erasure"): counting, the three projection rules, projected tails and
// their learning rule, loop erasure.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "becca/core/bit_statistics.hpp"
#include "becca/core/sequence_library.hpp"

#include "test_states.hpp"

namespace {

using becca::BitStatistics;
using becca::ProjectionRule;
using S = becca::State<64>;
using becca_test::bits;

ProjectionRule rule(double min_frequency, double min_recurrence, double min_lift, bool by_lift = false) {
  ProjectionRule r;
  r.min_frequency = min_frequency;
  r.min_recurrence = min_recurrence;
  r.min_lift = min_lift;
  r.by_lift = by_lift;
  return r;
}

TEST(BitStatistics, CountsTheFrequencyOfEachBitOverObservedStates) {
  BitStatistics<64> stats(8);
  stats.observe(bits({0, 1}));
  stats.observe(bits({0}));
  stats.observe(bits({0, 2}));
  stats.observe(bits({0, 1}));
  EXPECT_EQ(stats.states(), 4u);
  EXPECT_DOUBLE_EQ(stats.frequency(0), 1.0);
  EXPECT_DOUBLE_EQ(stats.frequency(1), 0.5);
  EXPECT_DOUBLE_EQ(stats.frequency(2), 0.25);
  EXPECT_DOUBLE_EQ(stats.frequency(3), 0.0);
}

TEST(BitStatistics, RejectsAStateWithABitAtOrAboveNBits) {
  BitStatistics<64> stats(4);
  EXPECT_THROW(stats.observe(bits({5})), std::invalid_argument);
  EXPECT_THROW(BitStatistics<64>(0), std::invalid_argument);
  EXPECT_THROW(BitStatistics<64>(65), std::invalid_argument);
}

TEST(BitStatistics, GoalHistoriesCountEveryStateButTheGoalState) {
  BitStatistics<64> stats(8);
  const std::vector<S> history{bits({1}), bits({2}), bits({3})};
  stats.observe_goal_history(history.begin(), history.end());
  EXPECT_EQ(stats.goal_states(), 2u);
  EXPECT_EQ(stats.goal_count(1), 1u);
  EXPECT_EQ(stats.goal_count(2), 1u);
  EXPECT_EQ(stats.goal_count(3), 0u);
}

TEST(BitStatistics, LiftIsAboveOneForABitCommonerBeforeTheGoalThanElsewhere) {
  BitStatistics<64> stats(8);
  for (int i = 0; i < 10; ++i) stats.observe(i < 2 ? bits({1, 5}) : bits({2, 5}));  // bit 1: 0.2, bit 5: 1.0
  const std::vector<S> history{bits({1, 5}), bits({1, 5}), bits({3})};
  stats.observe_goal_history(history.begin(), history.end());
  EXPECT_GT(stats.lift(1), 2.0);           // (2 + 0.2) / 3 / 0.2 = 3.67
  EXPECT_NEAR(stats.lift(5), 1.0, 1e-12);  // always on: no information
  EXPECT_LT(stats.lift(2), 1.0);           // common elsewhere, never before the goal
}

TEST(ProjectionRule, MinFrequencyDropsRareBits) {
  BitStatistics<64> stats(8);
  for (int i = 0; i < 10; ++i) stats.observe(i == 0 ? bits({0, 1}) : bits({0}));
  EXPECT_EQ(stats.project(bits({0, 1}), rule(0.5, 0.0, 0.0)), bits({0}));
  EXPECT_EQ(stats.project(bits({0, 1}), rule(0.0, 0.0, 0.0)), bits({0, 1}));
}

TEST(ProjectionRule, MaxFrequencyDropsBitsThatAreNearlyAlwaysOn) {
  BitStatistics<64> stats(8);
  // Frequencies: bit 0 1.0 (always on), bit 1 0.9, bit 2 0.5.
  for (int i = 0; i < 10; ++i) {
    S s = bits({0});
    if (i != 0) s.set(1);
    if (i % 2 == 0) s.set(2);
    stats.observe(s);
  }
  ProjectionRule r = rule(0.0, 0.0, 0.0);
  EXPECT_EQ(stats.project(bits({0, 1, 2}), r), bits({0, 1, 2}));  // 1 = off
  r.max_frequency = 0.9;  // at the cap is kept, above it dropped
  EXPECT_EQ(stats.project(bits({0, 1, 2}), r), bits({1, 2}));
  r.max_frequency = 0.6;
  EXPECT_EQ(stats.project(bits({0, 1, 2}), r), bits({2}));
  // A dropped bit does not use the recurrence budget: with min_recurrence 0.5, bit 2 is kept.
  r.min_recurrence = 0.5;
  EXPECT_EQ(stats.project(bits({0, 1, 2}), r), bits({2}));
}

TEST(ProjectionRule, MinRecurrenceKeepsTheMostFrequentBitsWhileTheProductStaysAboveTheRate) {
  BitStatistics<64> stats(8);
  // Frequencies: bit 0 1.0, bit 1 0.5, bit 2 0.25, bit 3 0.1.
  for (int i = 0; i < 20; ++i) {
    S s = bits({0});
    if (i % 2 == 0) s.set(1);
    if (i % 4 == 0) s.set(2);
    if (i % 10 == 0) s.set(3);
    stats.observe(s);
  }
  const S all = bits({0, 1, 2, 3});
  // 1.0 * 0.5 = 0.5 >= 0.2; * 0.25 = 0.125 < 0.2: bit 2 skipped; * 0.1 < 0.2: bit 3 skipped.
  EXPECT_EQ(stats.project(all, rule(0.0, 0.2, 0.0)), bits({0, 1}));
  // 0.125 >= 0.1 keeps bit 2; bit 3 would make it 0.0125.
  EXPECT_EQ(stats.project(all, rule(0.0, 0.1, 0.0)), bits({0, 1, 2}));
}

TEST(ProjectionRule, MinLiftDropsBitsAsCommonBeforeTheGoalAsAnywhereAndByLiftOrdersByIt) {
  BitStatistics<64> stats(8);
  // Bit 4 is a distractor (on every other state); bit 1 (rare) comes before the goal.
  for (int i = 0; i < 40; ++i) {
    S s = bits({i % 8 == 0 ? 1 : 2});
    if (i % 2 == 0) s.set(4);
    stats.observe(s);
  }
  const std::vector<S> history{bits({1}), bits({1, 4}), bits({2}), bits({7})};
  stats.observe_goal_history(history.begin(), history.end());
  EXPECT_EQ(stats.project(bits({1, 4}), rule(0.0, 0.0, 1.5)), bits({1}));
  // By lift first: bit 1 (0.125) fits a rate of 0.1, the distractor (0.5) would not.
  EXPECT_EQ(stats.project(bits({1, 4}), rule(0.0, 0.1, 0.5, true)), bits({1}));
  EXPECT_EQ(stats.project(bits({1, 4}), rule(0.0, 0.1, 0.0, true)), bits({1}));
  // By frequency first the distractor would have come first.
  EXPECT_EQ(stats.project(bits({1, 4}), rule(0.0, 0.1, 0.0)), bits({4}));
}

TEST(ProjectionRule, ExcludedBitsAreNeverKept) {
  BitStatistics<64> stats(8);
  stats.observe(bits({0, 6}));
  EXPECT_EQ(stats.project(bits({0, 6}), rule(0.0, 0.0, 0.0), bits({6})), bits({0}));
}

TEST(ProjectionRule, RejectsOutOfRangeValues) {
  EXPECT_THROW(rule(1.5, 0.0, 0.0).validate(), std::invalid_argument);
  EXPECT_THROW(rule(0.0, -0.1, 0.0).validate(), std::invalid_argument);
  EXPECT_THROW(rule(0.0, 0.0, -1.0).validate(), std::invalid_argument);
  ProjectionRule r = rule(0.0, 0.0, 0.0);
  r.max_frequency = 1.5;
  EXPECT_THROW(r.validate(), std::invalid_argument);
  r.max_frequency = -0.1;
  EXPECT_THROW(r.validate(), std::invalid_argument);
}

TEST(ProjectedTails, EveryTailEndsAtTheGoalWithItsFirstElementProjected) {
  BitStatistics<64> stats(8);
  for (int i = 0; i < 10; ++i) stats.observe(bits({0, i % 2 ? 1 : 2}));
  const std::vector<S> history{bits({0, 1, 6}), bits({0, 2, 7}), bits({3, 6})};
  const auto tails = becca::projected_tails<64>(history, stats, rule(0.0, 0.0, 0.0), bits({6, 7}));
  ASSERT_EQ(tails.size(), 2u);
  EXPECT_EQ(tails[0], (std::vector<S>{bits({0, 1}), bits({0, 2, 7}), bits({3, 6})}));
  EXPECT_EQ(tails[1], (std::vector<S>{bits({0, 2}), bits({3, 6})}));
}

TEST(ProjectedTails, ATailWhoseProjectionIsEmptyIsLeftOut) {
  BitStatistics<64> stats(8);
  stats.observe(bits({0}));
  const std::vector<S> history{bits({5}), bits({0}), bits({3})};  // bit 5 never observed: frequency 0
  const auto tails = becca::projected_tails<64>(history, stats, rule(0.5, 0.0, 0.0));
  ASSERT_EQ(tails.size(), 1u);
  EXPECT_EQ(tails[0].front(), bits({0}));
}

TEST(AddProjectedTails, AddsEachTailAndReinforcesARecurringOne) {
  BitStatistics<64> stats(8);
  stats.observe(bits({0, 1}));
  becca::LearningParams params;
  params.max_length = 4;
  becca::SequenceLibrary<64> library(params, 8);
  const std::vector<S> history{bits({0, 1}), bits({0, 6}), bits({3})};
  EXPECT_EQ(becca::add_projected_tails<64>(library, history, stats, rule(0.0, 0.0, 0.0)), 2u);
  EXPECT_EQ(library.size(), 2u);
  becca::add_projected_tails<64>(library, history, stats, rule(0.0, 0.0, 0.0));
  EXPECT_EQ(library.size(), 2u);  // the same tails again: reinforced, not added
  for (const auto id : library.ids()) EXPECT_DOUBLE_EQ(library.weight(id), 2.0);
}

TEST(LearnFromGoalHistory, CountsErasesAndAddsTheTailsAsTheSeparateSteps) {
  // Cells as bits 0..3, commands bits 10 and 11; the history returns to cell 0 once.
  const S right = bits({10}), left = bits({11}), exclude = right | left;
  const std::vector<S> history{bits({0}), bits({1}) | right, bits({0}) | left, bits({1}) | right,
                               bits({2}) | right, bits({3}) | right};
  BitStatistics<64> stats(16), expected_stats(16);
  for (const S& s : history) {
    stats.observe(s);
    expected_stats.observe(s);
  }
  becca::LearningParams params;
  params.max_length = 8;
  becca::SequenceLibrary<64> library(params, 16), expected(params, 16);
  const ProjectionRule r = rule(0.0, 0.0, 0.0);
  EXPECT_EQ(becca::learn_from_goal_history(library, history.begin(), history.end(), stats, r, exclude, true, true), 3u);
  expected_stats.observe_goal_history(history.begin(), history.end());
  const auto kept = becca::erase_loops<64>(history, expected_stats, r, exclude);
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_EQ(becca::add_projected_tails<64>(expected, kept, expected_stats, r, exclude), 3u);
  EXPECT_EQ(stats.goal_states(), expected_stats.goal_states());
  ASSERT_EQ(library.ids(), expected.ids());
  for (const auto id : library.ids()) EXPECT_EQ(library.sequence(id), expected.sequence(id));
}

TEST(LearnFromGoalHistory, WithoutTailsOnlyCountsAndAShortHistoryIsIgnored) {
  BitStatistics<64> stats(8);
  becca::SequenceLibrary<64> library({}, 8);
  const std::vector<S> history{bits({0}), bits({1}), bits({2})};
  EXPECT_EQ(becca::learn_from_goal_history(library, history.begin(), history.end(), stats, {}, S{}, false, false), 0u);
  EXPECT_EQ(stats.goal_states(), 2u);
  EXPECT_EQ(library.size(), 0u);
  EXPECT_EQ(becca::learn_from_goal_history(library, history.begin(), history.begin() + 1, stats, {}, S{}, true, false),
            0u);
  EXPECT_EQ(stats.goal_states(), 2u);  // one state: not counted
}

TEST(LearnFromGoalHistory, StatisticsWiderThanTheLibraryGiveTheSameTails) {
  // The Python bindings keep their statistics at the widest width; the library is narrower.
  const std::vector<S> history{bits({0, 5}), bits({1, 6}), bits({2, 7})};
  BitStatistics<64> narrow(8);
  BitStatistics<1024> wide(8);
  for (const S& s : history) {
    narrow.observe(s);
    wide.observe(becca::resize_state<1024>(s));
  }
  becca::SequenceLibrary<64> a({}, 8), b({}, 8);
  const ProjectionRule r = rule(0.0, 0.0, 0.0);
  becca::learn_from_goal_history(a, history.begin(), history.end(), narrow, r, bits({5, 6, 7}), true, false);
  becca::learn_from_goal_history(b, history.begin(), history.end(), wide, r,
                                 becca::resize_state<1024>(bits({5, 6, 7})), true, false);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(a.ids(), b.ids());
  for (const auto id : a.ids()) EXPECT_EQ(a.sequence(id), b.sequence(id));
  EXPECT_EQ(wide.goal_states(), narrow.goal_states());
}

TEST(EraseLoops, CutsTheDetourBackToAStateAlreadyVisited) {
  BitStatistics<64> stats(16);
  // Cells 0..3 as bits 0..3, commands as bits 10 (right) and 11 (left).
  const S right = bits({10}), left = bits({11});
  const std::vector<S> history{bits({0}), bits({1}) | right, bits({0}) | left, bits({1}) | right,
                               bits({2}) | right, bits({3}) | right};
  for (const S& s : history) stats.observe(s);
  const auto kept = becca::erase_loops<64>(history, stats, rule(0.0, 0.0, 0.0), right | left);
  // 0 -> 1 -> 0 -> 1: from the first visit of cell 0 straight on to what followed its last.
  EXPECT_EQ(kept, (std::vector<S>{bits({0}), bits({1}) | right, bits({2}) | right, bits({3}) | right}));
}

TEST(EraseLoops, LeavesAHistoryWithoutReturnsUnchangedAndNeverCutsTheGoal) {
  BitStatistics<64> stats(8);
  const std::vector<S> straight{bits({0}), bits({1}), bits({2})};
  EXPECT_EQ(becca::erase_loops<64>(straight, stats, rule(0.0, 0.0, 0.0)), straight);
  // The goal state equals the first state's projection: it is kept, not cut to.
  const std::vector<S> ring{bits({0}), bits({1}), bits({0})};
  EXPECT_EQ(becca::erase_loops<64>(ring, stats, rule(0.0, 0.0, 0.0)), ring);
}

TEST(EraseLoops, StatesWithAnEmptyProjectionNeverCountAsReturns) {
  BitStatistics<64> stats(8);
  stats.observe(bits({1}));
  // Bits 4 never observed: with min_frequency 0.5 the first and third states project to nothing.
  const std::vector<S> history{bits({4}), bits({1}), bits({4}), bits({2})};
  EXPECT_EQ(becca::erase_loops<64>(history, stats, rule(0.5, 0.0, 0.0)), history);
}

TEST(BitStatistics, SetCountsRestoresAndRejectsInconsistentCounts) {
  BitStatistics<64> stats(2);
  stats.set_counts(4, {4, 1}, 2, {1, 0});
  EXPECT_DOUBLE_EQ(stats.frequency(1), 0.25);
  EXPECT_THROW(stats.set_counts(1, {2, 0}, 0, {0, 0}), std::invalid_argument);
  EXPECT_THROW(stats.set_counts(1, {1}, 0, {0, 0}), std::invalid_argument);
}

TEST(BitStatistics, GoalIntervalsCountBitsSetInAnyAndInEveryState) {
  BitStatistics<64> stats(8);
  stats.observe(bits({1, 2}));
  stats.observe(bits({1, 3}));
  stats.end_interval();
  stats.end_interval();  // no state since the last: not counted
  stats.observe(bits({1}));
  stats.end_interval();
  EXPECT_EQ(stats.intervals(), 2u);
  EXPECT_EQ(stats.interval_count(1), 2u);
  EXPECT_EQ(stats.throughout_count(1), 2u);
  EXPECT_EQ(stats.interval_count(2), 1u);
  EXPECT_EQ(stats.throughout_count(2), 0u);
  EXPECT_EQ(stats.body_states(), 0u);
}

TEST(BitStatistics, SlowBitsAreSetThroughoutMostOfTheirIntervals) {
  BitStatistics<64> stats(8);
  for (int i = 0; i < 20; ++i) {
    stats.observe(bits({1, 2}));
    stats.observe(i == 0 ? bits({1, 2}) : bits({1, 3}));
    stats.end_interval();
  }
  EXPECT_EQ(stats.slow_bits(20, 0.95), bits({1}));
  EXPECT_EQ(stats.slow_bits(21, 0.95), S{});
  EXPECT_EQ(stats.slow_bits(1, 0.05), bits({1, 2}));
  EXPECT_THROW(stats.slow_bits(1, 1.5), std::invalid_argument);
}

TEST(BitStatistics, LearnFromGoalHistoryEndsTheGoalInterval) {
  becca::SequenceLibrary<64> library(becca::LearningParams{}, 8);
  BitStatistics<64> stats(8);
  const std::vector<S> history{bits({2}), bits({2, 7})};
  for (const S& s : history) stats.observe(s);
  becca::learn_from_goal_history(library, history.begin(), history.end(), stats, ProjectionRule{}, S{}, true, false);
  EXPECT_EQ(stats.intervals(), 1u);
  EXPECT_EQ(stats.throughout_count(2), 1u);
  EXPECT_EQ(stats.throughout_count(7), 0u);
}

TEST(BitStatistics, SetIntervalsRefusesInconsistentCounts) {
  BitStatistics<64> stats(2);
  EXPECT_THROW(stats.set_intervals(1, {2, 0}, {0, 0}, 0, S{}, S{}), std::invalid_argument);  // above the total
  EXPECT_THROW(stats.set_intervals(1, {1, 0}, {0, 1}, 0, S{}, S{}), std::invalid_argument);  // throughout > count
  EXPECT_THROW(stats.set_intervals(1, {1}, {0, 0}, 0, S{}, S{}), std::invalid_argument);     // sizes
  EXPECT_THROW(stats.set_intervals(0, {0, 0}, {0, 0}, 1, bits({0}), bits({1})), std::invalid_argument);
  EXPECT_THROW(stats.set_intervals(0, {0, 0}, {0, 0}, 0, bits({0}), S{}), std::invalid_argument);
  EXPECT_THROW(stats.set_intervals(0, {0, 0}, {0, 0}, 1, bits({5}), S{}), std::invalid_argument);
  stats.set_intervals(3, {2, 1}, {1, 0}, 2, bits({0, 1}), bits({0}));
  EXPECT_EQ(stats.intervals(), 3u);
  EXPECT_EQ(stats.slow_bits(1, 0.5), bits({0}));
}

}  // namespace

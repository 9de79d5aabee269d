// Specification of the sequence library (docs/algorithm.md, "The sequence library"), of goals
// and of the index the library matches with.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <random>
#include <stdexcept>
#include <vector>

#include "becca/core/goal.hpp"
#include "becca/core/persistence.hpp"
#include "becca/core/sequence_library.hpp"
#include "becca/core/state.hpp"

#include "test_states.hpp"

namespace {

using becca::Goal;
using becca::LearningParams;
using becca::SequenceLibrary;
using S = becca::State<64>;
using Library = SequenceLibrary<64>;

using becca_test::bits;

LearningParams with_capacity(std::size_t capacity) {
  LearningParams p;
  p.capacity = capacity;
  return p;
}

// --- Parameters ---------------------------------------------------------------------------

TEST(LearningParams, DefaultsAreTheDocumentedOnes) {
  const LearningParams p;
  EXPECT_EQ(p.max_length, 5u);
  EXPECT_DOUBLE_EQ(p.initial_weight, 1.0);
  EXPECT_DOUBLE_EQ(p.reinforce_amount, 1.0);
  EXPECT_DOUBLE_EQ(p.weaken_factor, 0.5);
  EXPECT_DOUBLE_EQ(p.drop_threshold, 0.2);
  EXPECT_EQ(p.capacity, 0u);
  EXPECT_NO_THROW(p.validate());
}

TEST(LearningParams, MaxLengthOutside2To16IsRejected) {
  for (std::size_t n : {0u, 1u, 17u}) {
    LearningParams p;
    p.max_length = n;
    EXPECT_THROW(p.validate(), std::invalid_argument) << n;
  }
  LearningParams p;
  p.max_length = 16;
  EXPECT_NO_THROW(p.validate());
}

TEST(LearningParams, NonPositiveInitialWeightIsRejected) {
  LearningParams p;
  p.initial_weight = 0.0;
  p.drop_threshold = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(LearningParams, NegativeReinforceAmountIsRejected) {
  LearningParams p;
  p.reinforce_amount = -0.1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(LearningParams, WeakenFactorOutsideOpenUnitIntervalIsRejected) {
  for (double f : {0.0, 1.0, 1.5, -0.5}) {
    LearningParams p;
    p.weaken_factor = f;
    EXPECT_THROW(p.validate(), std::invalid_argument) << f;
  }
}

TEST(LearningParams, DropThresholdMustBeBelowInitialWeight) {
  LearningParams p;
  p.drop_threshold = 1.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.drop_threshold = -0.1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(LearningParams, ErrorMessageNamesTheParameter) {
  LearningParams p;
  p.weaken_factor = 2.0;
  try {
    p.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("weaken_factor"), std::string::npos) << e.what();
  }
}

TEST(SequenceLibrary, NBitsOutsideOneToWidthIsRejected) {
  EXPECT_THROW(Library(LearningParams{}, 0), std::invalid_argument);
  EXPECT_THROW(Library(LearningParams{}, 65), std::invalid_argument);
  EXPECT_NO_THROW(Library(LearningParams{}, 1));
}

// --- Goals --------------------------------------------------------------------------------

TEST(Goal, EmptyGoalIsRejected) { EXPECT_THROW(Goal<64>(std::vector<S>{}), std::invalid_argument); }

TEST(Goal, AllZeroMaskIsRejected) {
  EXPECT_THROW(Goal<64>(std::vector<S>{bits({1}), S{}}), std::invalid_argument);
}

TEST(Goal, SatisfiedWhenMaskIsSubsetOfState) {
  const Goal<64> goal(bits({3, 5}));
  EXPECT_TRUE(goal.satisfied(bits({3, 5})));
  EXPECT_TRUE(goal.satisfied(bits({1, 3, 5, 9})));
  EXPECT_FALSE(goal.satisfied(bits({3})));
  EXPECT_FALSE(goal.satisfied(S{}));
}

TEST(Goal, WithSeveralMasksAnyOneSuffices) {
  const Goal<64> goal(std::vector<S>{bits({1, 2}), bits({7})});
  EXPECT_TRUE(goal.satisfied(bits({1, 2})));
  EXPECT_TRUE(goal.satisfied(bits({7, 40})));
  EXPECT_FALSE(goal.satisfied(bits({1, 40})));
}

TEST(Goal, WorksAcrossWordsOfWideStates) {
  becca::State<1024> mask;
  mask.set(3);
  mask.set(1000);
  const Goal<1024> goal(mask);
  becca::State<1024> state = mask;
  state.set(500);
  EXPECT_TRUE(goal.satisfied(state));
  state.reset(1000);
  EXPECT_FALSE(goal.satisfied(state));
}

// --- add ----------------------------------------------------------------------------------

TEST(SequenceLibrary, NewSequenceGetsInitialWeightAndZeroCounters) {
  LearningParams p;
  p.initial_weight = 3.0;
  Library lib(p);
  const auto id = lib.add({bits({1}), bits({2})});
  const auto info = lib.info(id);
  EXPECT_EQ(info.id, id);
  EXPECT_EQ(info.length, 2u);
  EXPECT_DOUBLE_EQ(info.weight, 3.0);
  EXPECT_EQ(info.uses, 0u);
  EXPECT_EQ(info.successes, 0u);
  EXPECT_EQ(info.failures, 0u);
}

TEST(SequenceLibrary, IdsStartAtZeroAndCountUp) {
  Library lib;
  EXPECT_EQ(lib.add({bits({1}), bits({2})}), 0u);
  EXPECT_EQ(lib.add({bits({1}), bits({3})}), 1u);
  EXPECT_EQ(lib.add({bits({2}), bits({3})}), 2u);
  EXPECT_EQ(lib.size(), 3u);
}

TEST(SequenceLibrary, SequenceReturnsTheStatesAdded) {
  Library lib;
  const std::vector<S> states{bits({0, 63}), bits({}), bits({5, 6, 7})};
  const auto id = lib.add(states);
  EXPECT_EQ(lib.sequence(id), states);
}

TEST(SequenceLibrary, SequenceShorterThanTwoIsRejected) {
  Library lib;
  EXPECT_THROW(lib.add({bits({1})}), std::invalid_argument);
  EXPECT_THROW(lib.add(std::vector<S>{}), std::invalid_argument);
  EXPECT_EQ(lib.size(), 0u);
}

TEST(SequenceLibrary, SequenceLongerThanMaxLengthIsRejected) {
  Library lib;  // max_length 5
  EXPECT_THROW(lib.add(std::vector<S>(6, bits({1}))), std::invalid_argument);
  EXPECT_NO_THROW(lib.add(std::vector<S>(5, bits({1}))));
}

TEST(SequenceLibrary, StateWithBitsAboveNBitsIsRejected) {
  Library lib(LearningParams{}, 10);
  EXPECT_THROW(lib.add({bits({1}), bits({10})}), std::invalid_argument);
  EXPECT_NO_THROW(lib.add({bits({1}), bits({9})}));
}

TEST(SequenceLibrary, IdenticalSequenceIsReinforcedInsteadOfDuplicated) {
  LearningParams p;
  p.reinforce_amount = 0.75;
  Library lib(p);
  const auto first = lib.add({bits({1}), bits({2}), bits({3})});
  const auto again = lib.add({bits({1}), bits({2}), bits({3})});
  EXPECT_EQ(again, first);
  EXPECT_EQ(lib.size(), 1u);
  EXPECT_DOUBLE_EQ(lib.weight(first), 1.75);
  EXPECT_EQ(lib.info(first).successes, 0u);  // a duplicate is not a success
}

TEST(SequenceLibrary, PrefixOfAStoredSequenceIsADifferentSequence) {
  Library lib;
  const auto a = lib.add({bits({1}), bits({2}), bits({3})});
  const auto b = lib.add({bits({1}), bits({2})});
  EXPECT_NE(a, b);
  EXPECT_EQ(lib.size(), 2u);
}

TEST(SequenceLibrary, SequencesDifferingInALaterElementAreDistinct) {
  Library lib;
  const auto a = lib.add({bits({1}), bits({2}), bits({3})});
  const auto b = lib.add({bits({1}), bits({2}), bits({4})});
  EXPECT_NE(a, b);
  EXPECT_DOUBLE_EQ(lib.weight(a), 1.0);
}

// --- matching -----------------------------------------------------------------------------

TEST(SequenceLibrary, MatchingTakesSequencesWhoseFirstElementIsASubsetOfTheState) {
  Library lib;
  const auto exact = lib.add({bits({1, 2}), bits({9})});
  const auto subset = lib.add({bits({1}), bits({9})});
  lib.add({bits({1, 3}), bits({9})});  // bit 3 not in the state
  lib.add({bits({4}), bits({9})});
  EXPECT_EQ(lib.matching(bits({1, 2})), (std::vector<std::uint64_t>{exact, subset}));
}

TEST(SequenceLibrary, EmptyFirstElementMatchesEveryState) {
  Library lib;
  const auto id = lib.add({S{}, bits({9})});
  EXPECT_EQ(lib.matching(S{}), std::vector<std::uint64_t>{id});
  EXPECT_EQ(lib.matching(bits({1, 40})), std::vector<std::uint64_t>{id});
}

TEST(SequenceLibrary, MatchingIsInAscendingIdOrderAfterRemovals) {
  Library lib;
  std::vector<std::uint64_t> ids;
  for (int i = 0; i < 10; ++i) ids.push_back(lib.add({bits({1}), bits({i + 10})}));
  lib.remove(ids[0]);  // moves the last slot to the front
  lib.remove(ids[4]);
  const std::vector<std::uint64_t> expected{ids[1], ids[2], ids[3], ids[5], ids[6], ids[7], ids[8], ids[9]};
  EXPECT_EQ(lib.matching(bits({1})), expected);
  EXPECT_EQ(lib.matching_scan(bits({1})), expected);
  EXPECT_EQ(lib.matching_indexed(bits({1})), expected);
}

TEST(SequenceLibrary, MatchingOnlyLooksAtTheFirstElement) {
  Library lib;
  lib.add({bits({5}), bits({1})});
  EXPECT_TRUE(lib.matching(bits({1})).empty());
}

// The index must give exactly what the reference scan gives, for every width, density and
// history of additions and removals.
template <std::size_t W>
void check_index_against_scan(double density, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution bit(density);
  LearningParams p;
  p.capacity = 400;  // exercises eviction too
  SequenceLibrary<W> lib(p);
  auto random_state = [&] {
    becca::State<W> s;
    for (std::size_t b = 0; b < W; ++b)
      if (bit(rng)) s.set(b);
    return s;
  };
  std::vector<std::uint64_t> live;
  for (int step = 0; step < 1500; ++step) {
    const int action = static_cast<int>(rng() % 10);
    if (action < 6 || live.empty()) {
      live.push_back(lib.add({random_state(), random_state()}));
    } else if (action < 8) {
      const auto id = live[rng() % live.size()];
      if (lib.contains(id)) lib.remove(id);
    } else {
      const auto state = random_state() | random_state() | random_state();
      const auto scan = lib.matching_scan(state);
      ASSERT_EQ(lib.matching_indexed(state), scan) << "step " << step;
      ASSERT_EQ(lib.matching(state), scan) << "step " << step;
    }
  }
}

TEST(SequenceLibrary, IndexAgreesWithScanForSparseStates) {
  check_index_against_scan<64>(0.05, 1);
  check_index_against_scan<256>(0.02, 2);
  check_index_against_scan<1024>(0.005, 3);
}

TEST(SequenceLibrary, IndexAgreesWithScanForDenseStates) {
  check_index_against_scan<64>(0.4, 4);
  check_index_against_scan<256>(0.3, 5);
}

TEST(SequenceLibrary, IndexAgreesWithScanWithManyEmptyFirstElements) {
  check_index_against_scan<64>(0.01, 6);  // 1 - 0.99^64 ~ half the first elements are empty
}

// --- plans --------------------------------------------------------------------------------

TEST(SequenceLibrary, PlanStepsToGoalIsTheFirstGoalElement) {
  Library lib;
  const auto id = lib.add({bits({1}), bits({2}), bits({7}), bits({7, 8})});
  const auto plans = lib.plans(bits({1}), Goal<64>(bits({7})));
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].id, id);
  EXPECT_EQ(plans[0].steps_to_goal, 2u);
  EXPECT_TRUE(plans[0].reaches_goal);
}

TEST(SequenceLibrary, GoalInTheFirstElementDoesNotMakeAPlan) {
  Library lib;
  lib.add({bits({1, 7}), bits({2})});
  EXPECT_TRUE(lib.plans(bits({1, 7}), Goal<64>(bits({7}))).empty());
}

TEST(SequenceLibrary, PlansOnlyFromMatchingSequences) {
  Library lib;
  lib.add({bits({3}), bits({7})});
  EXPECT_TRUE(lib.plans(bits({1}), Goal<64>(bits({7}))).empty());
}

TEST(SequenceLibrary, SequencesWithoutGoalAreNotPlansByDefault) {
  Library lib;
  lib.add({bits({1}), bits({2}), bits({3})});
  EXPECT_TRUE(lib.plans(bits({1}), Goal<64>(bits({7}))).empty());
}

TEST(SequenceLibrary, IncludeFailuresAddsNonReachingWithHorizonLengthMinusOne) {
  Library lib;
  const auto miss = lib.add({bits({1}), bits({2}), bits({3})});
  const auto hit = lib.add({bits({1}), bits({7})});
  const auto plans = lib.plans(bits({1}), Goal<64>(bits({7})), true);
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_EQ(plans[0].id, miss);
  EXPECT_FALSE(plans[0].reaches_goal);
  EXPECT_EQ(plans[0].steps_to_goal, 2u);
  EXPECT_EQ(plans[1].id, hit);
  EXPECT_TRUE(plans[1].reaches_goal);
  EXPECT_EQ(plans[1].steps_to_goal, 1u);
}

TEST(SequenceLibrary, PlanCarriesNextStateWeightAndCounters) {
  Library lib;
  const auto id = lib.add({bits({1}), bits({2, 3}), bits({7})});
  lib.reinforce(id);
  lib.record_use(id);
  lib.record_use(id);
  const auto plans = lib.plans(bits({1}), Goal<64>(bits({7})));
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].next_state, bits({2, 3}));
  EXPECT_EQ(plans[0].length, 3u);
  EXPECT_DOUBLE_EQ(plans[0].weight, 2.0);
  EXPECT_EQ(plans[0].uses, 2u);
  EXPECT_EQ(plans[0].successes, 1u);
  EXPECT_EQ(plans[0].failures, 0u);
}

TEST(SequenceLibrary, PlansUseAnyMaskOfTheGoal) {
  Library lib;
  const auto to_a = lib.add({bits({1}), bits({20})});
  const auto to_b = lib.add({bits({1}), bits({2}), bits({30})});
  lib.add({bits({1}), bits({40})});
  const auto plans = lib.plans(bits({1}), Goal<64>(std::vector<S>{bits({20}), bits({30})}));
  ASSERT_EQ(plans.size(), 2u);
  EXPECT_EQ(plans[0].id, to_a);
  EXPECT_EQ(plans[1].id, to_b);
  EXPECT_EQ(plans[1].steps_to_goal, 2u);
}

TEST(SequenceLibrary, PlansAreInAscendingIdOrder) {
  Library lib;
  std::vector<std::uint64_t> ids;
  for (int i = 0; i < 6; ++i) ids.push_back(lib.add({bits({1}), bits({i + 10}), bits({7})}));
  lib.remove(ids[1]);
  const auto plans = lib.plans(bits({1}), Goal<64>(bits({7})));
  std::vector<std::uint64_t> got;
  for (const auto& plan : plans) got.push_back(plan.id);
  EXPECT_EQ(got, (std::vector<std::uint64_t>{ids[0], ids[2], ids[3], ids[4], ids[5]}));
}

// --- reinforce / weaken / drop ------------------------------------------------------------

TEST(SequenceLibrary, ReinforceAddsReinforceAmountAndCountsASuccess) {
  LearningParams p;
  p.reinforce_amount = 0.5;
  Library lib(p);
  const auto id = lib.add({bits({1}), bits({2})});
  lib.reinforce(id);
  EXPECT_DOUBLE_EQ(lib.weight(id), 1.5);
  EXPECT_EQ(lib.info(id).successes, 1u);
}

TEST(SequenceLibrary, WeakenMultipliesByWeakenFactorAndCountsAFailure) {
  Library lib;
  const auto id = lib.add({bits({1}), bits({2})});
  EXPECT_TRUE(lib.weaken(id));
  EXPECT_DOUBLE_EQ(lib.weight(id), 0.5);
  EXPECT_EQ(lib.info(id).failures, 1u);
}

TEST(SequenceLibrary, DefaultsDropANewSequenceOnItsThirdFailure) {
  Library lib;
  const auto id = lib.add({bits({1}), bits({2})});
  EXPECT_TRUE(lib.weaken(id));   // 0.5
  EXPECT_TRUE(lib.weaken(id));   // 0.25
  EXPECT_FALSE(lib.weaken(id));  // 0.125 < 0.2
  EXPECT_FALSE(lib.contains(id));
  EXPECT_EQ(lib.size(), 0u);
}

TEST(SequenceLibrary, WeightEqualToDropThresholdIsKept) {
  LearningParams p;
  p.drop_threshold = 0.25;
  Library lib(p);
  const auto id = lib.add({bits({1}), bits({2})});
  lib.weaken(id);
  EXPECT_TRUE(lib.weaken(id));  // exactly 0.25: not below the threshold
  EXPECT_TRUE(lib.contains(id));
}

TEST(SequenceLibrary, ReinforcedSequenceSurvivesMoreFailures) {
  Library lib;
  const auto id = lib.add({bits({1}), bits({2})});
  lib.reinforce(id);  // 2
  EXPECT_TRUE(lib.weaken(id));   // 1
  EXPECT_TRUE(lib.weaken(id));   // 0.5
  EXPECT_TRUE(lib.weaken(id));   // 0.25
  EXPECT_FALSE(lib.weaken(id));  // 0.125
}

TEST(SequenceLibrary, UnknownIdThrowsOutOfRange) {
  Library lib;
  const auto id = lib.add({bits({1}), bits({2})});
  const auto unknown = id + 1;
  EXPECT_THROW(lib.reinforce(unknown), std::out_of_range);
  EXPECT_THROW(lib.weaken(unknown), std::out_of_range);
  EXPECT_THROW(lib.remove(unknown), std::out_of_range);
  EXPECT_THROW(lib.sequence(unknown), std::out_of_range);
  EXPECT_THROW(lib.info(unknown), std::out_of_range);
  EXPECT_THROW(lib.weight(unknown), std::out_of_range);
  EXPECT_THROW(lib.record_use(unknown), std::out_of_range);
  EXPECT_FALSE(lib.contains(unknown));
}

// --- remove / clear / ids -----------------------------------------------------------------

TEST(SequenceLibrary, RemovedIdIsUnknownAndOthersKeepTheirContent) {
  Library lib;
  const auto a = lib.add({bits({1}), bits({2})});
  const auto b = lib.add({bits({3}), bits({4}), bits({5})});
  lib.remove(a);
  EXPECT_FALSE(lib.contains(a));
  EXPECT_THROW(lib.remove(a), std::out_of_range);
  EXPECT_EQ(lib.sequence(b), (std::vector<S>{bits({3}), bits({4}), bits({5})}));
}

TEST(SequenceLibrary, IdsAreNeverReused) {
  Library lib;
  const auto a = lib.add({bits({1}), bits({2})});
  lib.remove(a);
  const auto b = lib.add({bits({1}), bits({2})});
  EXPECT_GT(b, a);
  lib.clear();
  EXPECT_GT(lib.add({bits({1}), bits({2})}), b);
}

TEST(SequenceLibrary, ClearRemovesEverything) {
  Library lib;
  lib.add({bits({1}), bits({2})});
  lib.add({S{}, bits({2})});
  lib.clear();
  EXPECT_EQ(lib.size(), 0u);
  EXPECT_TRUE(lib.ids().empty());
  EXPECT_TRUE(lib.matching(bits({1})).empty());
}

TEST(SequenceLibrary, IdsAreAscending) {
  Library lib;
  for (int i = 0; i < 5; ++i) lib.add({bits({i}), bits({2})});
  lib.remove(0);
  EXPECT_EQ(lib.ids(), (std::vector<std::uint64_t>{1, 2, 3, 4}));
}

TEST(SequenceLibrary, ContentSurvivesManyRemovalsAndArenaCompaction) {
  SequenceLibrary<256> lib;
  std::mt19937 rng(7);
  std::map<std::uint64_t, std::vector<becca::State<256>>> expected;
  for (int i = 0; i < 6000; ++i) {
    std::vector<becca::State<256>> states(2 + rng() % 4);
    for (auto& s : states)
      for (int k = 0; k < 5; ++k) s.set(rng() % 256);
    expected[lib.add(states)] = states;
    if (i % 3 != 0) {  // two removals per three additions: holes pass half the arena
      auto it = expected.begin();
      std::advance(it, static_cast<long>(rng() % expected.size()));
      lib.remove(it->first);
      expected.erase(it);
    }
  }
  ASSERT_EQ(lib.size(), expected.size());
  for (const auto& [id, states] : expected) ASSERT_EQ(lib.sequence(id), states) << id;
}

// --- capacity -----------------------------------------------------------------------------

TEST(SequenceLibrary, MayReachIsFalseOnlyWhenNoElementAfterAFirstCanHoldTheGoal) {
  Library lib;
  const Goal<64> goal(bits({5}));
  EXPECT_FALSE(lib.may_reach(goal));  // empty library
  lib.add({bits({5}), bits({1})});    // the goal bit in a first element does not count
  EXPECT_FALSE(lib.may_reach(goal));
  const auto reaching = lib.add({bits({1}), bits({2}), bits({5, 6})});
  EXPECT_TRUE(lib.may_reach(goal));
  lib.remove(reaching);
  EXPECT_FALSE(lib.may_reach(goal));
  // A two-bit mask whose bits are in different sequences: "maybe" (true) though none holds both.
  lib.add({bits({1}), bits({7})});
  lib.add({bits({1}), bits({8})});
  EXPECT_TRUE(lib.may_reach(Goal<64>(bits({7, 8}))));
  EXPECT_FALSE(lib.may_reach(Goal<64>(bits({7, 9}))));
  // Any mask of the goal suffices.
  EXPECT_TRUE(lib.may_reach(Goal<64>(std::vector<S>{bits({9}), bits({8})})));
  lib.clear();
  EXPECT_FALSE(lib.may_reach(Goal<64>(bits({7}))));
}

TEST(SequenceLibrary, MayReachFollowsEvictionAndSlotMoves) {
  Library lib(with_capacity(2));
  lib.add({bits({1}), bits({3})});         // id 0, evicted below
  const auto kept = lib.add({bits({1}), bits({4})});
  lib.reinforce(kept);
  lib.add({bits({1}), bits({2})});         // evicts id 0 (lowest weight)
  EXPECT_FALSE(lib.may_reach(Goal<64>(bits({3}))));
  EXPECT_TRUE(lib.may_reach(Goal<64>(bits({4}))));
  EXPECT_TRUE(lib.may_reach(Goal<64>(bits({2}))));
}

// may_reach against a brute-force answer while sequences come and go (eviction at capacity,
// drops on weakening, saving and loading), at every width: one rare bit is held after a first
// element only now and then, so its answer keeps changing in both directions.
template <std::size_t W>
void may_reach_under_random_operations(std::uint64_t seed) {
  using State = becca::State<W>;
  std::mt19937_64 rng(seed);
  LearningParams p;
  p.max_length = 6;
  p.capacity = 60;
  SequenceLibrary<W> lib(p, W);
  const std::size_t rare = W - 1;
  int rare_true = 0, rare_false = 0;
  auto held_later = [&](const State& mask) {
    for (const auto id : lib.ids()) {
      const auto states = lib.sequence(id);
      for (std::size_t e = 1; e < states.size(); ++e)
        if ((mask & ~states[e]).none()) return true;
    }
    return false;
  };
  for (int step = 0; step < 1500; ++step) {
    std::vector<State> states(2 + rng() % 5);
    for (auto& state : states)
      for (int k = static_cast<int>(rng() % 3); k > 0; --k) state.set(rng() % (W - 1));
    if (rng() % 40 == 0) states[1 + rng() % (states.size() - 1)].set(rare);
    if (rng() % 10 == 0) states[0].set(rare);  // in a first element it does not count
    const auto added = lib.add(states);
    if (rng() % 3 == 0) lib.weaken(added.id);
    if (step % 97 == 0) {
      const auto bytes = becca::serialize<W>(lib);
      lib = becca::deserialize_library<W>(bytes.data(), bytes.size());
    }
    State rare_mask, other, pair;
    rare_mask.set(rare);
    other.set(rng() % W);
    pair.set(rng() % W);
    pair.set(rng() % W);
    const bool rare_held = held_later(rare_mask);
    ASSERT_EQ(lib.may_reach(Goal<W>(rare_mask)), rare_held) << "step " << step;
    ASSERT_EQ(lib.may_reach(Goal<W>(other)), held_later(other)) << "step " << step;
    if (held_later(pair)) ASSERT_TRUE(lib.may_reach(Goal<W>(pair))) << "step " << step;  // never a false "no"
    (rare_held ? rare_true : rare_false) += 1;
  }
  EXPECT_GT(rare_true, 50);
  EXPECT_GT(rare_false, 50);
}

TEST(SequenceLibrary, MayReachMatchesABruteForceAnswerUnderRandomOperations) {
  may_reach_under_random_operations<64>(1);
  may_reach_under_random_operations<256>(2);
  may_reach_under_random_operations<1024>(3);
}

TEST(SequenceLibrary, AtCapacityANewSequenceEvictsTheLowestWeight) {
  Library lib(with_capacity(3));
  const auto a = lib.add({bits({1}), bits({2})});
  const auto b = lib.add({bits({1}), bits({3})});
  const auto c = lib.add({bits({1}), bits({4})});
  lib.reinforce(a);
  lib.weaken(c);  // lowest
  const auto d = lib.add({bits({1}), bits({5})});
  EXPECT_EQ(lib.size(), 3u);
  EXPECT_FALSE(lib.contains(c));
  EXPECT_TRUE(lib.contains(a));
  EXPECT_TRUE(lib.contains(b));
  EXPECT_TRUE(lib.contains(d));
}

TEST(SequenceLibrary, EvictionTieGoesToTheLowestId) {
  Library lib(with_capacity(2));
  const auto a = lib.add({bits({1}), bits({2})});
  const auto b = lib.add({bits({1}), bits({3})});
  lib.add({bits({1}), bits({4})});
  EXPECT_FALSE(lib.contains(a));
  EXPECT_TRUE(lib.contains(b));
}

TEST(SequenceLibrary, DuplicateAtCapacityEvictsNothing) {
  Library lib(with_capacity(2));
  const auto a = lib.add({bits({1}), bits({2})});
  const auto b = lib.add({bits({1}), bits({3})});
  EXPECT_EQ(lib.add({bits({1}), bits({3})}), b);
  EXPECT_TRUE(lib.contains(a));
  EXPECT_EQ(lib.size(), 2u);
}

TEST(SequenceLibrary, ZeroCapacityIsUnlimited) {
  Library lib;
  for (int i = 0; i < 2000; ++i) lib.add({bits({i % 64}), bits({(i / 64) % 64}), bits({i % 7})});
  EXPECT_EQ(lib.size(), 2000u);
}

// --- Against a small model ------------------------------------------------------------------

// A deliberately naive model of the library rules: a map from id to record.
struct ModelLibrary {
  struct Record {
    std::vector<S> states;
    double weight;
    std::uint64_t successes = 0, failures = 0;
  };
  LearningParams p;
  std::map<std::uint64_t, Record> records;
  std::uint64_t next = 0;

  std::uint64_t add(const std::vector<S>& states) {
    for (auto& [id, r] : records)
      if (r.states == states) {
        r.weight += p.reinforce_amount;
        return id;
      }
    if (p.capacity && records.size() >= p.capacity) {
      auto weakest = records.begin();  // map order = ascending id, so ties keep the lowest
      for (auto it = records.begin(); it != records.end(); ++it)
        if (it->second.weight < weakest->second.weight) weakest = it;
      records.erase(weakest);
    }
    records[next] = Record{states, p.initial_weight};
    return next++;
  }
  bool weaken(std::uint64_t id) {
    auto& r = records.at(id);
    r.weight *= p.weaken_factor;
    ++r.failures;
    if (r.weight < p.drop_threshold) {
      records.erase(id);
      return false;
    }
    return true;
  }
  std::vector<std::uint64_t> matching(const S& state) const {
    std::vector<std::uint64_t> out;
    for (const auto& [id, r] : records)
      if ((r.states[0] & ~state).none()) out.push_back(id);
    return out;
  }
};

TEST(SequenceLibrary, BehavesLikeTheNaiveModelUnderRandomOperations) {
  LearningParams p;
  p.capacity = 40;
  p.max_length = 4;
  Library lib(p);
  ModelLibrary model;
  model.p = p;
  std::mt19937 rng(11);
  // Few bits so duplicates, matches and goal hits are frequent.
  auto random_state = [&] {
    S s;
    for (int b = 0; b < 6; ++b)
      if (rng() % 3 == 0) s.set(b);
    return s;
  };
  for (int step = 0; step < 5000; ++step) {
    const int action = static_cast<int>(rng() % 6);
    if (action <= 1) {
      std::vector<S> states(2 + rng() % 3);
      for (auto& s : states) s = random_state();
      ASSERT_EQ(lib.add(states), model.add(states));
    } else if (action == 2 && !model.records.empty()) {
      auto it = model.records.begin();
      std::advance(it, static_cast<long>(rng() % model.records.size()));
      const auto id = it->first;
      ASSERT_EQ(lib.weaken(id), model.weaken(id));
    } else if (action == 3 && !model.records.empty()) {
      auto it = model.records.begin();
      std::advance(it, static_cast<long>(rng() % model.records.size()));
      lib.reinforce(it->first);
      it->second.weight += p.reinforce_amount;
      ++it->second.successes;
    } else if (action == 4) {
      const S state = random_state();
      ASSERT_EQ(lib.matching(state), model.matching(state));
      const S goal_mask = bits({static_cast<int>(rng() % 6)});
      const auto plans = lib.plans(state, Goal<64>(goal_mask), true);
      const auto ids = model.matching(state);
      ASSERT_EQ(plans.size(), ids.size());
      for (std::size_t i = 0; i < ids.size(); ++i) {
        const auto& r = model.records.at(ids[i]);
        std::size_t k = 0;
        for (std::size_t e = 1; e < r.states.size() && !k; ++e)
          if ((goal_mask & ~r.states[e]).none()) k = e;
        ASSERT_EQ(plans[i].id, ids[i]);
        ASSERT_EQ(plans[i].reaches_goal, k != 0);
        ASSERT_EQ(plans[i].steps_to_goal, k ? k : r.states.size() - 1);
      }
      // For a one-bit mask may_reach is exact: some stored sequence has the bit after its first.
      bool reached = false;
      for (const auto& [id, r] : model.records)
        for (std::size_t e = 1; e < r.states.size(); ++e) reached = reached || (goal_mask & ~r.states[e]).none();
      ASSERT_EQ(lib.may_reach(Goal<64>(goal_mask)), reached);
    } else {
      ASSERT_EQ(lib.size(), model.records.size());
      for (const auto& [id, r] : model.records) {
        ASSERT_EQ(lib.sequence(id), r.states);
        ASSERT_DOUBLE_EQ(lib.weight(id), r.weight);
        ASSERT_EQ(lib.info(id).failures, r.failures);
        ASSERT_EQ(lib.info(id).successes, r.successes);
      }
    }
  }
}


// --- Removing the windows of a view (remove_within; docs/algorithm.md, "Goal-group replay") ---

TEST(SequenceLibrary, RemoveWithinDropsExactlyTheSequencesInsideTheView) {
  Library lib(LearningParams{}, 64);
  const S first = bits({0, 1}), rest = bits({0, 1, 8});
  const auto inside1 = lib.add({bits({0}), bits({1, 8})}).id;
  const auto inside2 = lib.add({bits({1}), bits({0, 8}), bits({1})}).id;
  const auto first_outside = lib.add({bits({0, 5}), bits({1, 8})}).id;  // first element leaves the view
  const auto later_outside = lib.add({bits({0}), bits({1, 9})}).id;     // a later element does
  const auto later_outside2 = lib.add({bits({1}), bits({0}), bits({2})}).id;
  EXPECT_EQ(lib.remove_within(first, rest), 2u);
  EXPECT_FALSE(lib.contains(inside1));
  EXPECT_FALSE(lib.contains(inside2));
  for (auto id : {first_outside, later_outside, later_outside2}) EXPECT_TRUE(lib.contains(id));
  // The index agrees with a scan after the removals.
  for (const S& s : {bits({0}), bits({0, 5}), bits({1}), bits({0, 1, 5})})
    EXPECT_EQ(lib.matching(s), lib.matching_scan(s));
  EXPECT_EQ(lib.remove_within(first, rest), 0u);
}

}  // namespace

TEST(SequenceLibrary, AddSaysWhetherItInsertedANewSequence) {
  Library lib;
  const auto first = lib.add({bits({1}), bits({2})});
  EXPECT_TRUE(first.inserted);
  const auto again = lib.add({bits({1}), bits({2})});  // identical: reinforced, not inserted
  EXPECT_FALSE(again.inserted);
  EXPECT_EQ(again.id, first.id);
  EXPECT_DOUBLE_EQ(lib.weight(first.id), lib.params().initial_weight + lib.params().reinforce_amount);
  const auto other = lib.add({bits({1}), bits({3})});
  EXPECT_TRUE(other.inserted);
  EXPECT_NE(other.id, first.id);
}

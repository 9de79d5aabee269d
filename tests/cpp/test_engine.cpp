// Specification of the S-Learning Engine (docs/algorithm.md, "The engine"): what observe()
// stores, how followed plans succeed and fail, and what follow() accepts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <vector>

#include "becca/core/engine.hpp"

#include "test_states.hpp"

namespace {

using becca::Engine;
using becca::Event;
using becca::Goal;
using becca::LearningParams;
using S = becca::State<64>;

using becca_test::bits;

const int kGoalBit = 60;
const Goal<64> kGoal(bits({kGoalBit}));

// An engine whose library holds exactly `plan`, with `plan[0]` observed as the current state.
struct Following {
  Engine<64> engine;
  std::uint64_t plan_id;
  explicit Following(const std::vector<S>& plan, const S& current, LearningParams p = {}) : engine(p) {
    plan_id = engine.library().add(plan);
    engine.observe(current, kGoal);
  }
};

// --- Storing goal-reaching histories --------------------------------------------------------

TEST(Engine, ObservingWithoutReachingTheGoalStoresNothing) {
  Engine<64> engine;
  EXPECT_EQ(engine.observe(bits({1}), kGoal), Event::none);
  EXPECT_EQ(engine.observe(bits({2}), kGoal), Event::none);
  EXPECT_EQ(engine.library().size(), 0u);
}

TEST(Engine, ReachingTheGoalStoresTheHistory) {
  Engine<64> engine;
  engine.observe(bits({1}), kGoal);
  engine.observe(bits({2}), kGoal);
  EXPECT_EQ(engine.observe(bits({3, kGoalBit}), kGoal), Event::stored);
  ASSERT_EQ(engine.library().size(), 1u);
  EXPECT_EQ(engine.library().sequence(0), (std::vector<S>{bits({1}), bits({2}), bits({3, kGoalBit})}));
}

TEST(Engine, GoalOnTheFirstObservationStoresNothing) {
  Engine<64> engine;
  EXPECT_EQ(engine.observe(bits({kGoalBit}), kGoal), Event::none);
  EXPECT_EQ(engine.library().size(), 0u);
}

TEST(Engine, HistoryKeepsTheLastMaxLengthStates) {
  LearningParams p;
  p.max_length = 3;
  Engine<64> engine(p);
  for (int i = 0; i < 6; ++i) engine.observe(bits({i}), kGoal);
  EXPECT_EQ(engine.history().size(), 3u);
  EXPECT_EQ(engine.history().front(), bits({3}));
  engine.observe(bits({kGoalBit}), kGoal);
  EXPECT_EQ(engine.library().sequence(0), (std::vector<S>{bits({4}), bits({5}), bits({kGoalBit})}));
}

TEST(Engine, ReachingTheGoalTheSameWayAgainReinforcesTheStoredSequence) {
  Engine<64> engine;
  for (int round = 0; round < 2; ++round) {
    engine.reset_history();
    engine.observe(bits({1}), kGoal);
    engine.observe(bits({kGoalBit}), kGoal);
  }
  ASSERT_EQ(engine.library().size(), 1u);
  EXPECT_DOUBLE_EQ(engine.library().weight(0), 2.0);
}

TEST(Engine, ObservingWithNoGoalNeverStores) {
  Engine<64> engine;
  engine.observe(bits({1}));
  EXPECT_EQ(engine.observe(bits({kGoalBit})), Event::none);
  EXPECT_EQ(engine.library().size(), 0u);
}

TEST(Engine, StateWithBitsAboveNBitsIsRejected) {
  Engine<64> engine(LearningParams{}, 8);
  EXPECT_THROW(engine.observe(bits({8}), kGoal), std::invalid_argument);
  EXPECT_TRUE(engine.history().empty());
}

// --- plans and follow ---------------------------------------------------------------------

TEST(Engine, PlansBeforeAnyObservationIsAnError) {
  Engine<64> engine;
  EXPECT_THROW(engine.plans(kGoal), std::logic_error);
}

TEST(Engine, PlansComeFromTheLastObservedState) {
  Engine<64> engine;
  const auto from_1 = engine.library().add({bits({1}), bits({kGoalBit})});
  engine.library().add({bits({2}), bits({kGoalBit})});
  engine.observe(bits({2}), kGoal);
  engine.observe(bits({1, 5}), kGoal);
  const auto plans = engine.plans(kGoal);
  ASSERT_EQ(plans.size(), 1u);
  EXPECT_EQ(plans[0].id, from_1);
}

TEST(Engine, FollowingAnUnknownPlanThrowsOutOfRange) {
  Engine<64> engine;
  engine.observe(bits({1}), kGoal);
  EXPECT_THROW(engine.follow(42, 1), std::out_of_range);
}

TEST(Engine, FollowingBeforeAnyObservationIsAnError) {
  Engine<64> engine;
  const auto id = engine.library().add({bits({1}), bits({kGoalBit})});
  EXPECT_THROW(engine.follow(id, 1), std::logic_error);
}

TEST(Engine, FollowingAPlanThatDoesNotStartHereIsRejected) {
  Following f({bits({1, 2}), bits({kGoalBit})}, bits({1}));
  EXPECT_THROW(f.engine.follow(f.plan_id, 1), std::invalid_argument);
  EXPECT_FALSE(f.engine.following());
}

TEST(Engine, FollowingWithStepsOutsideOneToLengthMinusOneIsRejected) {
  Following f({bits({1}), bits({2}), bits({kGoalBit})}, bits({1}));
  EXPECT_THROW(f.engine.follow(f.plan_id, 0), std::invalid_argument);
  EXPECT_THROW(f.engine.follow(f.plan_id, 3), std::invalid_argument);
  EXPECT_NO_THROW(f.engine.follow(f.plan_id, 2));
}

TEST(Engine, FollowCountsAUse) {
  Following f({bits({1}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 1);
  EXPECT_EQ(f.engine.library().info(f.plan_id).uses, 1u);
  EXPECT_EQ(f.engine.following(), f.plan_id);
  EXPECT_EQ(f.engine.steps_followed(), 0u);
}

TEST(Engine, FollowingReportsFollowingUntilTheGoalIsDue) {
  Following f({bits({1}), bits({2}), bits({3}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 3);
  EXPECT_EQ(f.engine.observe(bits({2}), kGoal), Event::following);
  EXPECT_EQ(f.engine.steps_followed(), 1u);
  EXPECT_EQ(f.engine.observe(bits({3}), kGoal), Event::following);
  EXPECT_EQ(f.engine.steps_followed(), 2u);
}

// --- Success ------------------------------------------------------------------------------

TEST(Engine, ReachingTheGoalWhenExpectedIsASuccessThatReinforcesThePlan) {
  Following f({bits({1}), bits({2}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 2);
  f.engine.observe(bits({2}), kGoal);
  EXPECT_EQ(f.engine.observe(bits({kGoalBit}), kGoal), Event::success);
  EXPECT_DOUBLE_EQ(f.engine.library().weight(f.plan_id), 2.0);  // not also reinforced as a duplicate
  EXPECT_EQ(f.engine.library().info(f.plan_id).successes, 1u);
  EXPECT_FALSE(f.engine.following());
  EXPECT_EQ(f.engine.library().size(), 1u);  // the intersection equals the plan: not added
}

TEST(Engine, SuccessStoresTheIntersectionOfPlanAndObservation) {
  Following f({bits({1, 10}), bits({2, 11}), bits({kGoalBit, 12})}, bits({1, 10, 20}));
  f.engine.follow(f.plan_id, 2);
  f.engine.observe(bits({2, 21}), kGoal);
  EXPECT_EQ(f.engine.observe(bits({kGoalBit, 12, 22}), kGoal), Event::success);
  ASSERT_EQ(f.engine.library().size(), 2u);
  const auto intersection_id = f.engine.library().ids().back();
  EXPECT_EQ(f.engine.library().sequence(intersection_id),
            (std::vector<S>{bits({1, 10}), bits({2}), bits({kGoalBit, 12})}));
  EXPECT_DOUBLE_EQ(f.engine.library().weight(intersection_id), 1.0);
}

TEST(Engine, EarlySuccessStoresAnIntersectionAsLongAsWhatWasObserved) {
  Following f({bits({1}), bits({2, 5}), bits({3}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 3);
  EXPECT_EQ(f.engine.observe(bits({2, 5, kGoalBit}), kGoal), Event::success);
  ASSERT_EQ(f.engine.library().size(), 2u);
  EXPECT_EQ(f.engine.library().sequence(f.engine.library().ids().back()), (std::vector<S>{bits({1}), bits({2, 5})}));
  EXPECT_EQ(f.engine.library().info(f.plan_id).successes, 1u);
}

TEST(Engine, IntersectionWithAnEmptyFirstElementIsNotStored) {
  // A plan with an empty first element matches everywhere; its intersections would too.
  Following f({S{}, bits({2}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 2);
  f.engine.observe(bits({2, 3}), kGoal);
  EXPECT_EQ(f.engine.observe(bits({kGoalBit}), kGoal), Event::success);
  EXPECT_EQ(f.engine.library().size(), 1u);
}

TEST(Engine, IntersectionIdenticalToAnotherSequenceReinforcesIt) {
  Engine<64> engine;
  const auto plan = engine.library().add({bits({1}), bits({2, 9}), bits({kGoalBit})});
  const auto other = engine.library().add({bits({1}), bits({2}), bits({kGoalBit})});
  engine.observe(bits({1}), kGoal);
  engine.follow(plan, 2);
  engine.observe(bits({2}), kGoal);
  EXPECT_EQ(engine.observe(bits({kGoalBit}), kGoal), Event::success);
  EXPECT_EQ(engine.library().size(), 2u);
  EXPECT_DOUBLE_EQ(engine.library().weight(other), 2.0);
}

TEST(Engine, SuccessAfterThePlanWasRemovedStillStoresTheIntersection) {
  Following f({bits({1}), bits({2, 9}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 2);
  f.engine.library().remove(f.plan_id);
  f.engine.observe(bits({2}), kGoal);
  EXPECT_EQ(f.engine.observe(bits({kGoalBit}), kGoal), Event::success);
  ASSERT_EQ(f.engine.library().size(), 1u);
  EXPECT_EQ(f.engine.library().sequence(f.engine.library().ids()[0]),
            (std::vector<S>{bits({1}), bits({2}), bits({kGoalBit})}));
}

TEST(Engine, SuccessDoesNotAlsoStoreTheHistory) {
  Following f({bits({1}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 1);
  EXPECT_EQ(f.engine.observe(bits({kGoalBit}), kGoal), Event::success);
  EXPECT_EQ(f.engine.library().size(), 1u);
}

// --- Failure ------------------------------------------------------------------------------

TEST(Engine, MissingTheGoalWhenDueIsAFailureThatWeakensThePlan) {
  Following f({bits({1}), bits({2}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 2);
  EXPECT_EQ(f.engine.observe(bits({2}), kGoal), Event::following);
  EXPECT_EQ(f.engine.observe(bits({4}), kGoal), Event::failure);
  EXPECT_DOUBLE_EQ(f.engine.library().weight(f.plan_id), 0.5);
  EXPECT_EQ(f.engine.library().info(f.plan_id).failures, 1u);
  EXPECT_FALSE(f.engine.following());
}

TEST(Engine, FailureStoresTheObservedSequence) {
  Following f({bits({1}), bits({2}), bits({kGoalBit})}, bits({1, 7}));
  f.engine.follow(f.plan_id, 2);
  f.engine.observe(bits({3}), kGoal);
  f.engine.observe(bits({4}), kGoal);
  ASSERT_EQ(f.engine.library().size(), 2u);
  EXPECT_EQ(f.engine.library().sequence(f.engine.library().ids().back()),
            (std::vector<S>{bits({1, 7}), bits({3}), bits({4})}));
}

TEST(Engine, FailureIsJudgedAfterStepsToGoalNotThePlanLength) {
  Following f({bits({1}), bits({2}), bits({3}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 1);
  EXPECT_EQ(f.engine.observe(bits({2}), kGoal), Event::failure);
  EXPECT_EQ(f.engine.library().sequence(f.engine.library().ids().back()), (std::vector<S>{bits({1}), bits({2})}));
}

TEST(Engine, GoalReachedOnTheLastAllowedStepIsASuccess) {
  Following f({bits({1}), bits({2}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 2);
  f.engine.observe(bits({5}), kGoal);
  EXPECT_EQ(f.engine.observe(bits({kGoalBit, 5}), kGoal), Event::success);
}

TEST(Engine, RepeatedFailuresDropThePlan) {
  Engine<64> engine;
  const auto plan = engine.library().add({bits({1}), bits({kGoalBit})});
  for (int attempt = 0; attempt < 3; ++attempt) {
    engine.observe(bits({1}), kGoal);
    engine.follow(plan, 1);
    EXPECT_EQ(engine.observe(bits({2}), kGoal), Event::failure);
  }
  EXPECT_FALSE(engine.library().contains(plan));
  ASSERT_EQ(engine.library().size(), 1u);  // the failure sequence, seen three times
  EXPECT_DOUBLE_EQ(engine.library().weight(engine.library().ids()[0]), 3.0);
}

TEST(Engine, FailureAfterThePlanWasRemovedStillStoresTheObservedSequence) {
  Following f({bits({1}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 1);
  f.engine.library().remove(f.plan_id);
  EXPECT_EQ(f.engine.observe(bits({2}), kGoal), Event::failure);
  EXPECT_EQ(f.engine.library().size(), 1u);
}

TEST(Engine, WithNoGoalAFollowedPlanFailsWhenDue) {
  Following f({bits({1}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 1);
  EXPECT_EQ(f.engine.observe(bits({kGoalBit})), Event::failure);
}

// --- Abandoning ---------------------------------------------------------------------------

TEST(Engine, FollowingAnotherPlanAbandonsTheFirstUnchanged) {
  Engine<64> engine;
  const auto first = engine.library().add({bits({1}), bits({2}), bits({kGoalBit})});
  const auto second = engine.library().add({bits({1}), bits({kGoalBit})});
  engine.observe(bits({1}), kGoal);
  engine.follow(first, 2);
  engine.follow(second, 1);
  EXPECT_EQ(engine.following(), second);
  EXPECT_EQ(engine.observe(bits({kGoalBit}), kGoal), Event::success);
  EXPECT_DOUBLE_EQ(engine.library().weight(first), 1.0);
  EXPECT_EQ(engine.library().info(first).failures, 0u);
  EXPECT_EQ(engine.library().info(first).successes, 0u);
}

TEST(Engine, CancelDropsThePlanWithoutJudgingIt) {
  Following f({bits({1}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 1);
  f.engine.cancel();
  EXPECT_FALSE(f.engine.following());
  EXPECT_EQ(f.engine.observe(bits({2}), kGoal), Event::none);
  EXPECT_DOUBLE_EQ(f.engine.library().weight(f.plan_id), 1.0);
}

TEST(Engine, ResetHistoryForgetsHistoryAndPlanButKeepsTheLibrary) {
  Following f({bits({1}), bits({kGoalBit})}, bits({1}));
  f.engine.follow(f.plan_id, 1);
  f.engine.reset_history();
  EXPECT_TRUE(f.engine.history().empty());
  EXPECT_FALSE(f.engine.following());
  EXPECT_EQ(f.engine.library().size(), 1u);
  EXPECT_THROW(f.engine.plans(kGoal), std::logic_error);
}

// --- The Planner's choice (plan_choice.hpp) -------------------------------------------------

// Sequences from state {0}; command bits 10, 11, 12; element 1 holds the command issued.
struct Choosing {
  Engine<64> engine;
  std::uint64_t a, b, c, d;
  const S mask = bits({10, 11, 12});
  becca::PlanWeighing weighing;
  Choosing() {
    auto& lib = engine.library();
    a = lib.add(std::vector<S>{bits({0}), bits({1, 10}), bits({kGoalBit})}).id;  // 10, goal in 2
    b = lib.add(std::vector<S>{bits({0}), bits({kGoalBit, 11})}).id;             // 11, goal in 1
    c = lib.add(std::vector<S>{bits({0}), bits({2, 10}), bits({kGoalBit})}).id;  // 10, goal in 2
    d = lib.add(std::vector<S>{bits({0}), bits({1, 11}), bits({2})}).id;         // 11, no goal
    engine.observe(bits({0}), kGoal);
    for (int k = 0; k <= 16; ++k) weighing.discount_power.push_back(std::pow(0.8, k - 1));
  }
};

TEST(PlanChoice, CommandsScoreTheSumOfTheirSequencesValues) {
  Choosing t;
  const auto choice = t.engine.plan_choice(kGoal, t.mask, t.weighing);
  EXPECT_EQ(choice.matches, 4u);
  EXPECT_EQ(choice.reaching, 3u);
  EXPECT_EQ(choice.eligible, 3u);
  EXPECT_EQ(choice.commands, 2u);
  ASSERT_TRUE(choice.chosen);
  // command 10: 0.8 + 0.8; command 11: 1 - 1 (the failure counts against it)
  EXPECT_EQ(choice.command, bits({10}));
  EXPECT_EQ(choice.score, 0.0 + 0.8 + 0.8);
  EXPECT_EQ(choice.id, t.a);  // a and c are worth the same: the lowest id
  EXPECT_EQ(choice.steps_to_goal, 2u);
  EXPECT_EQ(choice.value, 0.8);
}

TEST(PlanChoice, TheFailureWeightScalesTheEvidenceAgainst) {
  Choosing t;
  t.weighing.failure_weight = 0.0;  // command 11 now scores 1 - 0 < 1.6: still 10
  EXPECT_EQ(t.engine.plan_choice(kGoal, t.mask, t.weighing).score, 1.6);
  t.engine.library().reinforce(t.b);  // b weighs 2: command 11 scores 2 > 1.6
  const auto choice = t.engine.plan_choice(kGoal, t.mask, t.weighing);
  EXPECT_EQ(choice.command, bits({11}));
  EXPECT_EQ(choice.id, t.b);
  EXPECT_EQ(choice.score, 2.0);
}

TEST(PlanChoice, TiedCommandsGoToTheFirstEligiblePlan) {
  Choosing t;
  t.engine.library().remove(t.c);
  t.engine.library().remove(t.d);
  t.weighing.discount_power.assign(17, 1.0);  // a and b both worth 1
  const auto choice = t.engine.plan_choice(kGoal, t.mask, t.weighing);
  EXPECT_EQ(choice.command, bits({10}));
  EXPECT_EQ(choice.id, t.a);
}

TEST(PlanChoice, MaxStepsRestrictsThePlansButNotTheScores) {
  Choosing t;
  t.weighing.max_steps = 2;  // only b (1 step) is eligible; command 11 still counts d
  const auto choice = t.engine.plan_choice(kGoal, t.mask, t.weighing);
  EXPECT_EQ(choice.eligible, 1u);
  ASSERT_TRUE(choice.chosen);
  EXPECT_EQ(choice.command, bits({11}));
  EXPECT_EQ(choice.id, t.b);
  EXPECT_EQ(choice.score, 0.0);
  t.weighing.max_steps = 1;
  EXPECT_FALSE(t.engine.plan_choice(kGoal, t.mask, t.weighing).chosen);
}

TEST(PlanChoice, NoPlanReachingTheGoalOrNoMatchChoosesNothing) {
  Choosing t;
  const auto failures = t.engine.plan_choice(Goal<64>(bits({61})), t.mask, t.weighing);
  EXPECT_EQ(failures.matches, 4u);
  EXPECT_EQ(failures.reaching, 0u);
  EXPECT_FALSE(failures.chosen);
  t.engine.observe(bits({5}), kGoal);
  const auto none = t.engine.plan_choice(kGoal, t.mask, t.weighing);
  EXPECT_EQ(none.matches, 0u);
  EXPECT_EQ(none.commands, 0u);
  EXPECT_FALSE(none.chosen);
}

TEST(PlanChoice, BadInputThrows) {
  Choosing t;
  t.weighing.discount_power.resize(2);  // a and c need index 2
  EXPECT_THROW(t.engine.plan_choice(kGoal, t.mask, t.weighing), std::invalid_argument);
  Engine<64> fresh;
  EXPECT_THROW(fresh.plan_choice(kGoal, t.mask, t.weighing), std::logic_error);
}

TEST(PlanChoice, ArgmaxRuleIsNumpys) {
  const double nan = std::nan("");
  EXPECT_TRUE(becca::detail::argmax_replaces(2.0, 1.0));
  EXPECT_FALSE(becca::detail::argmax_replaces(1.0, 1.0));  // ties: the first
  EXPECT_FALSE(becca::detail::argmax_replaces(-0.0, 0.0));
  EXPECT_TRUE(becca::detail::argmax_replaces(nan, 1.0));   // a NaN wins ...
  EXPECT_FALSE(becca::detail::argmax_replaces(5.0, nan));  // ... and stays
}

TEST(Engine, EventNamesAreTheContractStrings) {
  EXPECT_STREQ(becca::event_name(Event::none), "none");
  EXPECT_STREQ(becca::event_name(Event::stored), "stored");
  EXPECT_STREQ(becca::event_name(Event::following), "following");
  EXPECT_STREQ(becca::event_name(Event::success), "success");
  EXPECT_STREQ(becca::event_name(Event::failure), "failure");
}

}  // namespace

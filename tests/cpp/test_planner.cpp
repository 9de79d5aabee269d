// becca::agent::Planner: each rule of the built-in Planner on a small engine (8 bits: 0-5
// observation, 6-7 command). The bit-for-bit agreement with the Python rule over whole runs
// is the goldens' (tests/python/test_goldens.py); here each rule is checked on its own,
// including which random draws it makes (a copy of the generator replays them).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/agent/planner.hpp"
#include "becca/agent/random.hpp"
#include "test_states.hpp"

namespace {

using becca::Engine;
using becca::Goal;
using becca::LearningParams;
using becca::State;
using becca::agent::DecisionKind;
using becca::agent::ExplorationSchedule;
using becca::agent::PCG64;
using becca::agent::Planner;
using becca::agent::PlannerConfig;
using becca::agent::PlannerState;
using becca_test::bits;

using S = State<64>;

const std::vector<S> kCommands = {S(), bits({6}), bits({7})};
const Goal<64> kGoal(bits({5}));

PlannerConfig no_exploration() {
  PlannerConfig c;
  c.exploration = ExplorationSchedule::constant(0.0);
  return c;
}

Engine<64> engine_at(const S& state, LearningParams p = {}) {
  Engine<64> engine(p, 8);
  engine.observe(state);
  return engine;
}

std::string invalid_message(const PlannerConfig& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PlannerConfig, EachBadParameterIsNamed) {
  PlannerConfig c;
  EXPECT_EQ(invalid_message(c), "");
  c.discount = 0.0;
  EXPECT_NE(invalid_message(c).find("Planner.discount"), std::string::npos);
  c = {};
  c.failure_weight = -1.0;
  EXPECT_NE(invalid_message(c).find("Planner.failure_weight"), std::string::npos);
  c = {};
  c.min_score = std::nan("");
  EXPECT_NE(invalid_message(c).find("Planner.min_score"), std::string::npos);
  c = {};
  c.max_hops = 0;
  EXPECT_NE(invalid_message(c).find("Planner.max_hops"), std::string::npos);
  c = {};
  c.exploration.half_life = 0.0;
  EXPECT_NE(invalid_message(c).find("ExplorationSchedule.half_life"), std::string::npos);
  EXPECT_THROW(Planner<64>{c}, std::invalid_argument);
}

TEST(PlannerConfig, DecisionNamesArePythons) {
  EXPECT_STREQ(becca::agent::decision_name(DecisionKind::continue_plan), "continue");
  EXPECT_EQ(becca::agent::decision_kind("explore_epsilon"), DecisionKind::explore_epsilon);
  EXPECT_THROW(becca::agent::decision_kind("wander"), std::invalid_argument);
}

TEST(Planner, AnUnfamiliarStateExploresWithOneDraw) {
  Engine<64> engine = engine_at(bits({0}));
  Planner<64> planner(no_exploration());
  PCG64 rng(3), replay(3);
  const auto d = planner.choose(engine, bits({0}), kGoal, kCommands, rng);
  EXPECT_EQ(d.kind, DecisionKind::explore_unfamiliar);
  const auto index = static_cast<std::size_t>(replay.random() * 3.0);
  EXPECT_EQ(*d.action_index, index);
  EXPECT_EQ(d.command, kCommands[index]);
  EXPECT_EQ(rng.state(), replay.state());  // exactly one draw
  EXPECT_FALSE(d.plan);
  EXPECT_EQ(planner.state().steps, 1U);
  EXPECT_EQ(planner.state().last_decision, DecisionKind::explore_unfamiliar);
}

TEST(Planner, FollowsTheBestPlanAndThenContinuesIt) {
  Engine<64> engine = engine_at(bits({0}));
  // 0 -(cmd 6)-> 1 -(cmd 7)-> 5: reaches the goal in 2 steps.
  const auto id = engine.library().add({bits({0}), bits({1, 6}), bits({5, 7})}).id;
  Planner<64> planner(no_exploration());
  PCG64 rng(1), replay(1);
  auto d = planner.choose(engine, bits({0}), kGoal, kCommands, rng);
  ASSERT_EQ(d.kind, DecisionKind::follow);
  EXPECT_EQ(*d.plan, id);
  EXPECT_EQ(*d.steps_to_goal, 2U);
  EXPECT_EQ(d.command, bits({6}));
  EXPECT_EQ(rng.state(), replay.state());  // a schedule of 0 draws nothing
  EXPECT_EQ(planner.state().follow_steps, 2U);
  engine.follow(id, 2);
  engine.observe(bits({1, 6}), kGoal);
  d = planner.choose(engine, bits({1, 6}), kGoal, kCommands, rng);
  EXPECT_EQ(d.kind, DecisionKind::continue_plan);
  EXPECT_EQ(d.command, bits({7}));
  EXPECT_EQ(*planner.state().last_plan_id, id);
  EXPECT_EQ(planner.cached_sequences(), 1U);
}

TEST(Planner, TheScheduleDrawsTheCoinThenTheCommand) {
  Engine<64> engine = engine_at(bits({0}));
  engine.library().add({bits({0}), bits({5, 6})});
  PlannerConfig c;
  c.exploration = ExplorationSchedule::constant(1.0);
  Planner<64> planner(c);
  PCG64 rng(7), replay(7);
  const auto d = planner.choose(engine, bits({0}), kGoal, kCommands, rng);
  EXPECT_EQ(d.kind, DecisionKind::explore_epsilon);
  replay.random();  // the coin (always < 1)
  EXPECT_EQ(*d.action_index, static_cast<std::size_t>(replay.random() * 3.0));
  EXPECT_EQ(rng.state(), replay.state());
}

TEST(Planner, AFailurePredictionOutweighsAWeakPlan) {
  Engine<64> engine = engine_at(bits({0}));
  engine.library().add({bits({0}), bits({5, 6})});  // command 6 reaches the goal (value 1)
  engine.library().add({bits({0}), bits({2, 6})});  // command 6 also fails (value -1)
  engine.library().add({bits({0}), bits({3, 6}), bits({4})});  // and again
  Planner<64> planner(no_exploration());
  PCG64 rng(2);
  EXPECT_EQ(planner.choose(engine, bits({0}), kGoal, kCommands, rng).kind, DecisionKind::explore_no_plan);
}

TEST(Planner, AnEvictedFollowedPlanIsCancelled) {
  Engine<64> engine = engine_at(bits({0}));
  const auto id = engine.library().add({bits({0}), bits({1, 6}), bits({5, 7})}).id;
  engine.follow(id, 2);
  engine.library().clear();  // the plan is gone before the Planner cached it
  Planner<64> planner(no_exploration());
  PCG64 rng(5);
  const auto d = planner.choose(engine, bits({0}), kGoal, kCommands, rng);
  EXPECT_TRUE(d.cancel);
  EXPECT_EQ(d.kind, DecisionKind::explore_unfamiliar);
}

TEST(Planner, ReplanningSwitchesToAShorterPlan) {
  Engine<64> engine = engine_at(bits({0}));
  const auto slow = engine.library().add({bits({0}), bits({1, 6}), bits({2, 6}), bits({5, 6})}).id;
  PlannerConfig c = no_exploration();
  c.replan = true;
  Planner<64> planner(c);
  PCG64 rng(4);
  auto d = planner.choose(engine, bits({0}), kGoal, kCommands, rng);
  ASSERT_EQ(*d.plan, slow);
  engine.follow(slow, 3);
  engine.observe(bits({1, 6}), kGoal);
  const auto fast = engine.library().add({bits({1}), bits({5, 7})}).id;  // one step from here
  d = planner.choose(engine, bits({1, 6}), kGoal, kCommands, rng);
  EXPECT_EQ(d.kind, DecisionKind::follow);
  EXPECT_EQ(*d.plan, fast);
  EXPECT_TRUE(d.cancel);
  EXPECT_EQ(planner.state().replans, 1U);
}

TEST(Planner, FollowsAChainSegmentToItsJunctionThenTheRest) {
  Engine<64> engine = engine_at(bits({0}));
  const auto first = engine.library().add({bits({0}), bits({1, 6}), bits({2, 6})}).id;  // 0 -> 2
  const auto second = engine.library().add({bits({2}), bits({5, 7})}).id;                 // 2 -> goal
  PlannerConfig c = no_exploration();
  c.chains = true;
  Planner<64> planner(c);
  PCG64 rng(6);
  auto d = planner.choose(engine, bits({0}), kGoal, kCommands, rng);
  ASSERT_EQ(d.kind, DecisionKind::follow_chain);
  EXPECT_EQ(*d.plan, first);
  EXPECT_EQ(*d.steps_to_goal, 2U);
  ASSERT_TRUE(d.subgoal);
  EXPECT_EQ(d.subgoal->masks().front(), bits({2}));
  EXPECT_EQ(d.chain, std::vector<std::uint64_t>{second});
  EXPECT_EQ(planner.state().chains_started, 1U);
  // The Agent follows the segment against the sub-goal; the junction comes.
  engine.follow(first, 2);
  engine.observe(bits({1, 6}), *planner.subgoal());
  EXPECT_EQ(planner.choose(engine, bits({1, 6}), kGoal, kCommands, rng).kind, DecisionKind::continue_plan);
  engine.observe(bits({2, 6}), *planner.subgoal());  // success: judged against the junction
  // At the junction a direct plan exists (second): it beats the rest of the chain.
  d = planner.choose(engine, bits({2, 6}), kGoal, kCommands, rng);
  EXPECT_EQ(d.kind, DecisionKind::follow);
  EXPECT_EQ(*d.plan, second);
  EXPECT_EQ(planner.state().junctions_reached, 1U);
  EXPECT_TRUE(planner.state().chain_rest.empty());
  EXPECT_FALSE(planner.subgoal());
}

TEST(Planner, EmptyChainSearchesBackOff) {
  Engine<64> engine = engine_at(bits({0}));
  engine.library().add({bits({0}), bits({3, 6})});  // matches, reaches nothing
  PlannerConfig c = no_exploration();
  c.chains = true;
  c.chain_backoff = 2;
  Planner<64> planner(c);
  PCG64 rng(8);
  std::vector<std::uint64_t> skips;
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(planner.choose(engine, bits({0}), kGoal, kCommands, rng).kind, DecisionKind::explore_no_plan);
    skips.push_back(planner.state().skip_searches);
  }
  // search (skip 1), skip, search (skip 2), skip, skip, search (skip 2, capped)
  EXPECT_EQ(skips, (std::vector<std::uint64_t>{1, 0, 2, 1, 0, 2}));
  EXPECT_EQ(planner.state().empty_searches, 3U);
  planner.drop_chain();
  EXPECT_EQ(planner.state().skip_searches, 0U);
  EXPECT_EQ(planner.state().empty_searches, 0U);
}

TEST(Planner, SetStateChecksEveryBoundAndChangesNothingOnAnError) {
  PlannerConfig c;
  c.chain_backoff = 4;
  c.chain_interval = 10;
  Planner<64> planner(c);
  PlannerState s;
  s.steps = 5;
  s.next_search = 15;
  s.skip_searches = 4;
  s.chain_rest = {1, 2};
  planner.set_state(s, Goal<64>(bits({2})));
  EXPECT_EQ(planner.state().next_search, 15U);
  ASSERT_TRUE(planner.subgoal());
  auto bad = s;
  bad.next_search = 16;
  EXPECT_THROW(planner.set_state(bad, std::nullopt), std::invalid_argument);
  bad = s;
  bad.skip_searches = 5;
  EXPECT_THROW(planner.set_state(bad, std::nullopt), std::invalid_argument);
  bad = s;
  bad.chain_rest = {1, 2, 3};  // max_hops - 1 = 2
  EXPECT_THROW(planner.set_state(bad, std::nullopt), std::invalid_argument);
  bad = s;
  bad.follow_steps = 17;
  EXPECT_THROW(planner.set_state(bad, std::nullopt), std::invalid_argument);
  bad = s;
  bad.steps = (std::uint64_t{1} << 62) + 1;
  EXPECT_THROW(planner.set_state(bad, std::nullopt), std::invalid_argument);
  EXPECT_TRUE(planner.subgoal());  // unchanged by the refused states
  planner.reset();
  EXPECT_FALSE(planner.subgoal());
  EXPECT_TRUE(planner.state().chain_rest.empty());
  EXPECT_FALSE(planner.state().last_decision);
}

TEST(Planner, TheDiscountTableIsPowOfTheDiscount) {
  PlannerConfig c;
  c.discount = 0.8;
  Planner<64> planner(c);
  ASSERT_EQ(planner.discount_power().size(), 17U);
  EXPECT_DOUBLE_EQ(planner.discount_power()[0], 1.0 / 0.8);
  EXPECT_EQ(planner.discount_power()[1], 1.0);
  EXPECT_EQ(planner.discount_power()[4], std::pow(0.8, 3.0));
}

}  // namespace

namespace {

TEST(PlannerConfig, AGivenDiscountTableReplacesPow) {
  PlannerConfig c;
  c.discount_power = std::vector<double>(17, 0.5);
  Planner<64> planner(c);
  EXPECT_EQ(planner.discount_power(), c.discount_power);
  c.discount_power.resize(16);
  EXPECT_NE(invalid_message(c).find("Planner.discount_power"), std::string::npos);
  c.discount_power = std::vector<double>(17, std::nan(""));
  EXPECT_NE(invalid_message(c).find("Planner.discount_power"), std::string::npos);
}

// The width is a template parameter: the same rule at 256 bits (state bits beyond 64).
TEST(Planner, TheRuleIsTheSameAtAWiderWidth) {
  Engine<256> engine(LearningParams{}, 200);
  const auto at = [](std::initializer_list<int> b) { return becca_test::bits<256>(b); };
  engine.observe(at({100}));
  const auto id = engine.library().add({at({100}), at({150, 199})}).id;
  Planner<256> planner(no_exploration());
  PCG64 rng(9);
  const auto d = planner.choose(engine, at({100}), Goal<256>(at({150})), {State<256>(), at({198}), at({199})}, rng);
  EXPECT_EQ(d.kind, DecisionKind::follow);
  EXPECT_EQ(*d.plan, id);
  EXPECT_EQ(d.command, at({199}));
}

}  // namespace

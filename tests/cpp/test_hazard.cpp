// Hazards (beyond the paper; docs/algorithm.md, "Hazards"): the Engine's storage of the
// history's tails on reaching a hazard, the failure of a followed plan at a hazard, the known
// danger of each command, and the Planner's use of it (scores lowered, exploration among the
// least dangerous commands). 8 bits: 0-4 observation, 5 hazard, 6-7 command.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/agent/planner.hpp"
#include "becca/agent/random.hpp"
#include "test_states.hpp"

namespace {

using becca::Engine;
using becca::Event;
using becca::Goal;
using becca::Hazard;
using becca::State;
using becca::agent::DecisionKind;
using becca::agent::ExplorationSchedule;
using becca::agent::PCG64;
using becca::agent::Planner;
using becca::agent::PlannerConfig;
using becca_test::bits;

using S = State<64>;

const S kCommandMask = bits({6, 7});
const std::vector<S> kCommands = {bits({6}), bits({7})};
const Goal<64> kGoal(bits({4}));
const Hazard<64> kHazard{Goal<64>(bits({5})), bits({0, 1, 2, 3, 4, 5})};  // all but the command bits

std::vector<double> powers(double discount) {
  std::vector<double> out(17);
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = std::pow(discount, static_cast<double>(k) - 1.0);
  return out;
}

PlannerConfig no_exploration() {
  PlannerConfig c;
  c.exploration = ExplorationSchedule::constant(0.0);
  return c;
}

TEST(EngineHazard, ReachingAHazardStoresEveryTailWithoutTheFirstCommand) {
  Engine<64> engine({}, 8);
  EXPECT_EQ(engine.observe(bits({0, 6}), nullptr, kHazard), Event::none);
  EXPECT_EQ(engine.observe(bits({1, 7}), nullptr, kHazard), Event::none);
  EXPECT_EQ(engine.observe(bits({2, 6}), nullptr, kHazard), Event::none);
  EXPECT_EQ(engine.library().size(), 0u);
  EXPECT_EQ(engine.observe(bits({5, 7}), nullptr, kHazard), Event::hazard);
  // Tails from {0}, {1}, {2}: 4, 3 and 2 states, first elements without their command bit.
  ASSERT_EQ(engine.library().size(), 3u);
  for (const auto id : engine.library().ids()) {
    const auto seq = engine.library().sequence(id);
    EXPECT_FALSE((seq.front() & kCommandMask).any());
    EXPECT_EQ(seq.back(), bits({5, 7}));
  }
  // From {2} (reached by another command): command 7 reaches the hazard in 1 step; danger
  // 1 * 0.8^0 = 1.
  engine.reset_history();
  EXPECT_EQ(engine.observe(bits({2, 7}), nullptr, kHazard), Event::none);
  const auto danger = engine.hazard_danger(kHazard.states, kCommandMask, powers(0.8));
  ASSERT_EQ(danger.commands.size(), 1u);
  EXPECT_EQ(danger.commands[0], bits({7}));
  EXPECT_DOUBLE_EQ(danger.danger[0], 1.0);
}

TEST(EngineHazard, AGoalStateIsNeverAHazard) {
  Engine<64> engine({}, 8);
  engine.observe(bits({0}), &kGoal, kHazard);
  EXPECT_EQ(engine.observe(bits({4, 5, 6}), &kGoal, kHazard), Event::stored);  // the goal's rule
  EXPECT_EQ(engine.library().size(), 1u);
}

TEST(EngineHazard, AFollowedPlanFailsAtOnceAtAHazard) {
  Engine<64> engine({}, 8);
  // A 4-step plan from {0} to the goal.
  engine.observe(bits({0}), &kGoal, kHazard);
  engine.observe(bits({1, 6}), &kGoal, kHazard);
  engine.observe(bits({2, 6}), &kGoal, kHazard);
  engine.observe(bits({3, 6}), &kGoal, kHazard);
  EXPECT_EQ(engine.observe(bits({4, 6}), &kGoal, kHazard), Event::stored);
  const auto plan = engine.library().ids().front();
  engine.reset_history();
  engine.observe(bits({0}), &kGoal, kHazard);
  engine.follow(plan, 4);
  EXPECT_EQ(engine.observe(bits({1, 6}), &kGoal, kHazard), Event::following);
  EXPECT_EQ(engine.observe(bits({5, 6}), &kGoal, kHazard), Event::failure);  // step 2 of 4: at once
  EXPECT_FALSE(engine.following());
  ASSERT_TRUE(engine.last_judgement());
  EXPECT_FALSE(engine.last_judgement()->success);
  EXPECT_DOUBLE_EQ(engine.library().info(plan).weight, 0.5);  // weakened
  // Stored: the observed sequence {0},{1,6},{5,6} and the tails {0},{1,6},{5,6} (a duplicate of
  // it, reinforced) and {1},{5,6}.
  EXPECT_EQ(engine.library().size(), 3u);
}

TEST(EngineHazard, WithoutAHazardObserveIsUnchanged) {
  Engine<64> a({}, 8), b({}, 8);
  const std::vector<S> stream = {bits({0}), bits({1, 6}), bits({5, 7}), bits({2, 6}), bits({4, 7})};
  const Hazard<64> never{Goal<64>(bits({3})), bits({0, 1, 2, 3, 4, 5})};  // bit 3 is never set
  for (const S& s : stream) EXPECT_EQ(a.observe(s, kGoal), b.observe(s, &kGoal, never));
  EXPECT_EQ(a.library().ids(), b.library().ids());
}

TEST(EngineHazard, ABadViewIsRefused) {
  Engine<64> engine({}, 8);
  const Hazard<64> wide{Goal<64>(bits({5})), bits({9})};
  EXPECT_THROW(engine.observe(bits({0}), nullptr, wide), std::invalid_argument);
}

// A library where, from {0}, command 6 reached the hazard and command 7 did not.
Engine<64> dangerous_engine() {
  Engine<64> engine({}, 8);
  engine.observe(bits({0}), nullptr, kHazard);
  engine.observe(bits({5, 6}), nullptr, kHazard);
  engine.reset_history();
  engine.observe(bits({0}), nullptr, kHazard);
  return engine;
}

TEST(PlannerHazard, ExplorationAvoidsTheKnownPrecursorOfAHazard) {
  Engine<64> engine = dangerous_engine();
  Planner<64> planner(no_exploration());
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    PCG64 rng(seed), replay(seed);
    const auto d = planner.choose(engine, bits({0}), nullptr, &kHazard.states, kCommands, rng);
    EXPECT_EQ(d.command, bits({7}));
    EXPECT_EQ(d.kind, DecisionKind::explore_no_plan);
    replay.random();
    EXPECT_EQ(rng.state(), replay.state());  // one draw, as an exploration without hazards
  }
  // Without the hazard, both commands are drawn.
  bool six = false, seven = false;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    PCG64 rng(seed);
    const Goal<64> goal(bits({4}));
    const auto d = planner.choose(engine, bits({0}), goal, kCommands, rng);
    six = six || d.command == bits({6});
    seven = seven || d.command == bits({7});
  }
  EXPECT_TRUE(six && seven);
}

TEST(PlannerHazard, WithAGoalExplorationMayStayUniform) {
  Engine<64> engine = dangerous_engine();
  PlannerConfig c = no_exploration();
  c.hazard_explore_with_goal = false;
  Planner<64> planner(c);
  bool six = false, seven = false;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    PCG64 rng(seed);
    const auto d = planner.choose(engine, bits({0}), &kGoal, &kHazard.states, kCommands, rng);
    six = six || d.command == bits({6});
    seven = seven || d.command == bits({7});
    // with no goal the danger is still avoided
    PCG64 again(seed);
    EXPECT_EQ(planner.choose(engine, bits({0}), nullptr, &kHazard.states, kCommands, again).command, bits({7}));
  }
  EXPECT_TRUE(six && seven);
}

TEST(PlannerHazard, NoGoalAndNoHazardIsRefused) {
  Engine<64> engine = dangerous_engine();
  Planner<64> planner(no_exploration());
  PCG64 rng(0);
  EXPECT_THROW(planner.choose(engine, bits({0}), nullptr, nullptr, kCommands, rng), std::invalid_argument);
}

TEST(PlannerHazard, ScoresAreLoweredByTheDanger) {
  // From {0}: command 6 reaches the goal in 1 step (weight 1) and, in another sequence, the
  // hazard in 1 step (weight 2); command 7 reaches the goal in 2 steps (value 0.8).
  Engine<64> engine({}, 8);
  auto& lib = engine.library();
  lib.add({bits({0}), bits({4, 6})});
  lib.add({bits({0}), bits({5, 6})});
  lib.add({bits({0}), bits({5, 6})});  // a duplicate: weight 2
  lib.add({bits({0}), bits({1, 7}), bits({4, 6})});
  engine.observe(bits({0}), nullptr, kHazard);
  PlannerConfig c = no_exploration();
  c.failure_weight = 0.0;  // (so that only the danger counts against command 6)
  Planner<64> planner(c);
  PCG64 rng(0);
  const auto plain = planner.choose(engine, bits({0}), kGoal, kCommands, rng);
  EXPECT_EQ(plain.kind, DecisionKind::follow);
  EXPECT_EQ(plain.command, bits({6}));  // 1 > 0.8
  const auto hazardous = planner.choose(engine, bits({0}), &kGoal, &kHazard.states, kCommands, rng);
  EXPECT_EQ(hazardous.kind, DecisionKind::follow);
  EXPECT_EQ(hazardous.command, bits({7}));  // 6: 1 - 1.0 * 2 (its danger) < 7: 0.8
  c.hazard_weight = 0.0;
  Planner<64> blind(c);
  const auto ignored = blind.choose(engine, bits({0}), &kGoal, &kHazard.states, kCommands, rng);
  EXPECT_EQ(ignored.command, plain.command);
}

TEST(PlannerHazard, HazardWeightIsValidated) {
  PlannerConfig c;
  c.hazard_weight = -1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.hazard_weight = std::numeric_limits<double>::infinity();
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

// From {0}: command 6 reached the hazard in 2 steps three times (danger 3 * 0.8 = 2.4), command
// 7 in 1 step once (danger 1); nothing reaches the goal.
Engine<64> near_and_far_engine() {
  Engine<64> engine({}, 8);
  auto& lib = engine.library();
  for (int i = 0; i < 3; ++i) lib.add({bits({0}), bits({1, 6}), bits({5, 7})});
  lib.add({bits({0}), bits({5, 7})});
  engine.observe(bits({0}), nullptr, kHazard);
  return engine;
}

TEST(PlannerHazard, AHorizonLimitsTheDangerAnExplorationWithAGoalDrawsBy) {
  Engine<64> engine = near_and_far_engine();
  PlannerConfig c = no_exploration();
  Planner<64> full(c);
  c.hazard_goal_explore_horizon = 1;
  Planner<64> near(c);
  c.hazard_goal_explore_horizon = 2;
  Planner<64> two(c);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    PCG64 a(seed), b(seed), d(seed), e(seed), replay(seed);
    // every known danger: 6 (2.4) is avoided for 7 (1.0)
    const auto all = full.choose(engine, bits({0}), &kGoal, &kHazard.states, kCommands, a);
    EXPECT_EQ(all.kind, DecisionKind::explore_no_plan);
    EXPECT_EQ(all.command, bits({7}));
    // within 1 step only 7 is dangerous
    const auto one = near.choose(engine, bits({0}), &kGoal, &kHazard.states, kCommands, b);
    EXPECT_EQ(one.kind, DecisionKind::explore_no_plan);
    EXPECT_EQ(one.command, bits({6}));
    replay.random();
    EXPECT_EQ(b.state(), replay.state());  // still the one draw
    // within 2 steps both count, as with no limit
    EXPECT_EQ(two.choose(engine, bits({0}), &kGoal, &kHazard.states, kCommands, d).command, bits({7}));
    // with no goal the horizon is not used
    EXPECT_EQ(near.choose(engine, bits({0}), nullptr, &kHazard.states, kCommands, e).command, bits({7}));
  }
}

TEST(PlannerHazard, HazardGoalExploreHorizonIsValidated) {
  PlannerConfig c;
  c.hazard_goal_explore_horizon = becca::kMaxSequenceLength;
  EXPECT_NO_THROW(c.validate());
  c.hazard_goal_explore_horizon = becca::kMaxSequenceLength + 1;
  try {
    c.validate();
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("hazard_goal_explore_horizon"), std::string::npos);
  }
  EXPECT_THROW(Planner<64>{c}, std::invalid_argument);
}

}  // namespace

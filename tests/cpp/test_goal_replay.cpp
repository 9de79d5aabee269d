// Specification of becca::agent::GoalReplay (the Agent's goal_replay; docs/algorithm.md,
// "Goal-group replay"): the kept states, the goal's groups, what a goal change replays and sets,
// scoped leaving and reached goals, and the rule's checks.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/agent/goal_replay.hpp"
#include "becca/core/engine.hpp"

#include "test_states.hpp"

namespace {

using becca::CoActivation;
using becca::Engine;
using becca::agent::GoalReplay;
using becca::agent::GoalReplayConfig;
using S = becca::State<64>;
using becca_test::bits;

// Bits 0..2: one sensor (one-hot), bits 3..4 another; bit 5 the command bit.
const S kCommands = bits({5});

GoalReplayConfig rule(std::int64_t history, bool scoped = true) {
  GoalReplayConfig c;
  c.history = history;
  c.scoped = scoped;
  return c;
}

Engine<64> recording_engine() {
  becca::LearningParams p;
  p.max_length = 4;
  becca::RecordingParams r;
  r.enabled = true;
  return Engine<64>(p, 6, r);
}

// A walk over sensor one (0, 1, 2, 1, 0, ...) with sensor two alternating.
std::vector<S> walk(int n) {
  std::vector<S> out;
  const int cycle[] = {0, 1, 2, 1};
  for (int t = 0; t < n; ++t) out.push_back(bits({cycle[t % 4], 3 + t % 2, 5}));
  return out;
}

TEST(GoalReplay, KeepsTheLastHistoryStatesOldestFirst) {
  CoActivation<64> counts(6);
  GoalReplay<64> replay(rule(3), 6, kCommands, true);
  const auto states = walk(5);
  for (const S& s : states) replay.before_observe(counts, s);
  replay.reset();
  replay.before_observe(counts, states[0]);
  const auto [kept, starts] = replay.recent();
  EXPECT_EQ(kept, (std::vector<S>{states[3], states[4], states[0]}));
  EXPECT_EQ(starts, (std::vector<bool>{false, false, true}));
  EXPECT_EQ(counts.states(), 6u);  // own counts: every state counted
}

TEST(GoalReplay, AGoalChangeReplaysOverTheGoalBitsGroupsAndSetsTheView) {
  Engine<64> engine = recording_engine();
  CoActivation<64> counts(6);
  GoalReplay<64> replay(rule(64), 6, kCommands, true);
  for (const S& s : walk(40)) replay.before_observe(counts, s);
  EXPECT_EQ(replay.groups(counts, {bits({2})}), bits({0, 1, 2}));
  const std::size_t added = replay.on_goal(counts, {bits({2})}, engine, nullptr);
  EXPECT_GT(added, 0u);
  ASSERT_TRUE(replay.view().has_value());
  EXPECT_EQ(*replay.view(), bits({0, 1, 2}));
  ASSERT_NE(engine.recording_view(), nullptr);
  EXPECT_EQ(engine.recording_view()->first, bits({0, 1, 2}));
  EXPECT_EQ(engine.recording_view()->rest, bits({0, 1, 2, 5}));
  for (std::size_t id : engine.library().ids())
    EXPECT_EQ(engine.library().sequence(id)[0] & ~bits({0, 1, 2}), S{});  // first elements within G
  // Scoped: the next goal change drops those windows and records whole states again.
  replay.on_goal(counts, {bits({4})}, engine, nullptr);
  EXPECT_EQ(*replay.view(), bits({3, 4}));
}

TEST(GoalReplay, AGoalReachedBeforeReplaysNothing) {
  Engine<64> engine = recording_engine();
  CoActivation<64> counts(6);
  GoalReplay<64> replay(rule(64), 6, kCommands, true);
  for (const S& s : walk(40)) {
    replay.before_observe(counts, s);
    replay.after_observe(s, {bits({2})});
  }
  EXPECT_TRUE(replay.was_reached({bits({2})}));
  EXPECT_FALSE(replay.was_reached({bits({1})}));
  EXPECT_EQ(replay.on_goal(counts, {bits({2})}, engine, nullptr), 0u);
  EXPECT_FALSE(replay.view().has_value());
}

TEST(GoalReplay, RestoresASavedStateAndRefusesOneThatDoesNotFit) {
  GoalReplay<64> replay(rule(4), 6, kCommands, true);
  replay.set_state({bits({0}), bits({1}), bits({2}), bits({1})}, {true, false, false, false}, 6, false, bits({0, 1, 2}),
                   {{bits({2})}}, true);
  const auto [kept, starts] = replay.recent();
  EXPECT_EQ(kept, (std::vector<S>{bits({0}), bits({1}), bits({2}), bits({1})}));  // oldest first, as given
  EXPECT_EQ(starts, (std::vector<bool>{true, false, false, false}));
  EXPECT_EQ(replay.seen(), 6u);
  EXPECT_TRUE(replay.was_reached({bits({2})}));
  EXPECT_THROW(replay.set_state({bits({0})}, {true}, 6, false, std::nullopt, {}, std::nullopt),
               std::invalid_argument);  // 6 seen: 4 kept states expected
  EXPECT_THROW(replay.set_state({bits({7})}, {true}, 1, false, std::nullopt, {}, std::nullopt),
               std::invalid_argument);  // a bit at or above n_bits
  EXPECT_EQ(replay.seen(), 6u);
}

TEST(GoalReplay, TheRuleIsCheckedNamingTheKey) {
  for (const std::string key : {"history", "node_budget"}) {
    GoalReplayConfig c;
    if (key == "history") c.history = GoalReplayConfig::kMaxHistory + 1;
    if (key == "node_budget") c.node_budget = 0;
    try {
      c.validate();
      ADD_FAILURE() << key << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("goal_replay['" + key + "']"), std::string::npos) << e.what();
    }
  }
}

}  // namespace

// Specification of becca::agent::LearnedProjection (the Agent's learned_context; docs/agent.md,
// "The default agent"): which events add tails, the per-goal switch of the goal-history
// counts and its bound, restoring a saved state, and the rule's checks.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/agent/learned_projection.hpp"
#include "becca/core/engine.hpp"

#include "test_states.hpp"

namespace {

using becca::BitStatistics;
using becca::Engine;
using becca::Event;
using becca::Goal;
using becca::agent::LearnedContextConfig;
using becca::agent::LearnedProjection;
using S = becca::State<64>;
using becca_test::bits;

const S kCommands = bits({7});

LearnedContextConfig keep_all(bool tails_on_success = false) {
  LearnedContextConfig c;  // every bit kept: no threshold
  c.tails_on_success = tails_on_success;
  c.per_goal = true;
  return c;
}

// Observes `states` (counting them first, as the Agent does) against the goal bit 6.
Event run(LearnedProjection<64>& p, BitStatistics<64>& stats, Engine<64>& engine, const std::vector<S>& states) {
  Event last = Event::none;
  for (const S& s : states) {
    p.before_observe(stats, s);
    last = engine.observe(s, Goal<64>(bits({6})));
  }
  return last;
}

TEST(LearnedProjection, AStoredHistoryAddsProjectedTailsWithoutTheCommandBits) {
  Engine<64> engine({}, 8);
  BitStatistics<64> stats(8);
  LearnedProjection<64> p(keep_all(), 8, kCommands);
  ASSERT_EQ(run(p, stats, engine, {bits({0, 7}), bits({1, 7}), bits({6})}), Event::stored);
  EXPECT_EQ(p.after_observe(stats, engine, Event::stored), 2u);
  EXPECT_EQ(stats.goal_states(), 2u);  // all but the goal state
  // The tails' first elements lost the command bit 7.
  EXPECT_EQ(engine.library().sequence(1), (std::vector<S>{bits({0}), bits({1, 7}), bits({6})}));
  EXPECT_EQ(engine.library().sequence(2), (std::vector<S>{bits({1}), bits({6})}));
  EXPECT_EQ(p.after_observe(stats, engine, Event::following), 0u);
}

TEST(LearnedProjection, ASuccessCountsTheHistoryAndAddsTailsOnlyWithTailsOnSuccess) {
  for (bool tails : {false, true}) {
    Engine<64> engine({}, 8);
    BitStatistics<64> stats(8);
    LearnedProjection<64> p(keep_all(tails), 8, kCommands);
    run(p, stats, engine, {bits({0, 7}), bits({1, 7}), bits({6})});  // the command bit: tails differ
    const std::size_t before = engine.library().size();
    EXPECT_EQ(p.after_observe(stats, engine, Event::success), tails ? 2u : 0u);
    EXPECT_EQ(engine.library().size(), before + (tails ? 2u : 0u));
    EXPECT_EQ(stats.goal_states(), 2u);
  }
}

TEST(LearnedProjection, PerGoalCountsSwitchWithTheGoalAndComeBack) {
  Engine<64> engine({}, 8);
  BitStatistics<64> stats(8);
  LearnedProjection<64> p(keep_all(), 8, kCommands);
  run(p, stats, engine, {bits({0}), bits({1}), bits({6})});
  p.after_observe(stats, engine, Event::stored);
  const auto counts_a = stats.goal_counts();
  const std::vector<S> a{bits({6})}, b{bits({5})};
  p.on_goal(stats, a, b);
  EXPECT_EQ(stats.goal_states(), 0u);  // a goal never set before: no counts
  ASSERT_EQ(p.set_aside().size(), 1u);
  EXPECT_EQ(p.set_aside()[0].goal_states, 2u);
  EXPECT_EQ(p.set_aside()[0].masks, (std::vector<std::vector<std::uint8_t>>{{0x02}}));  // bit 6, as packbits
  p.on_goal(stats, b, std::vector<S>{bits({6}), bits({6})});  // the same goal, a mask repeated
  EXPECT_EQ(stats.goal_states(), 2u);
  EXPECT_EQ(stats.goal_counts(), counts_a);
  p.on_goal(stats, a, a);  // no change
  EXPECT_EQ(stats.goal_states(), 2u);
}

TEST(LearnedProjection, KeepsAtMostMaxGoalsSetAsideTheOldestForgotten) {
  BitStatistics<64> stats(8);
  LearnedProjection<64> p(keep_all(), 8, kCommands);
  p.set_max_goals(2);
  for (int g = 0; g < 4; ++g) p.on_goal(stats, {bits({g})}, {bits({g + 1})});
  ASSERT_EQ(p.set_aside().size(), 2u);
  EXPECT_EQ(p.set_aside()[0].masks, (std::vector<std::vector<std::uint8_t>>{{0x20}}));  // bit 2
  EXPECT_EQ(p.set_aside()[1].masks, (std::vector<std::vector<std::uint8_t>>{{0x10}}));  // bit 3
  EXPECT_THROW(p.set_max_goals(0), std::invalid_argument);
}

TEST(LearnedProjection, RestoresASavedStateAndRefusesOneThatDoesNotFit) {
  LearnedContextConfig c = keep_all();
  LearnedProjection<64> p(c, 8, kCommands);
  using Aside = LearnedProjection<64>::SetAside;
  p.set_state({Aside{{{0x02}}, 3, std::vector<std::uint64_t>(8, 1)}}, std::nullopt);
  ASSERT_EQ(p.set_aside().size(), 1u);
  EXPECT_THROW(p.set_state({Aside{{{0x02}}, 0, std::vector<std::uint64_t>(8, 1)}}, std::nullopt),
               std::invalid_argument);                                                        // count above its total
  EXPECT_THROW(p.set_state({Aside{{}, 3, std::vector<std::uint64_t>(8, 0)}}, std::nullopt), std::invalid_argument);
  EXPECT_THROW(p.set_state({Aside{{{0x02, 0}}, 3, std::vector<std::uint64_t>(8, 0)}}, std::nullopt),
               std::invalid_argument);  // a row of 2 bytes for 8 bits
  // A narrowing for a rule without narrow_after.
  std::unordered_map<std::uint64_t, becca::PlanNarrowing<64>::Record> records{{4, {1, bits({0})}}};
  EXPECT_THROW(p.set_state({}, std::make_tuple(records, std::nullopt, std::uint64_t{0})), std::invalid_argument);
  EXPECT_EQ(p.set_aside().size(), 1u);  // refused states changed nothing
}

TEST(LearnedProjection, TheRuleIsCheckedNamingTheKey) {
  const auto names = [](LearnedContextConfig c) -> std::string {
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  LearnedContextConfig c;
  c.min_recurrence = 1.5;
  EXPECT_NE(names(c).find("learned_context['min_recurrence']"), std::string::npos);
  c = {};
  c.min_lift = -1;
  EXPECT_NE(names(c).find("learned_context['min_lift']"), std::string::npos);
  c = {};
  c.narrow_after = -1;
  EXPECT_NE(names(c).find("learned_context['narrow_after']"), std::string::npos);
  EXPECT_EQ(names(LearnedContextConfig::learned()), "");
  EXPECT_THROW(LearnedProjection<64>(keep_all(), 8, kCommands, S{}), std::invalid_argument);  // empty within
}

}  // namespace

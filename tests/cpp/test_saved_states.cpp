// Specification of the parts' saved states (what an agent file or a pickle holds) and of the
// choices the bindings leave to C++: the state width (width.hpp), the bit statistics' and
// co-activation counts' saved() / restore(), the narrowing's step and state
// (narrowing_trigger.hpp) and the arm world's saved layout (arm_world_state.hpp). A saved
// state is hostile input: every refusal is a std::invalid_argument naming the field, and a
// refused state changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/agent/goal_replay.hpp"
#include "becca/agent/learned_projection.hpp"
#include "becca/agent/narrowing_trigger.hpp"
#include "becca/arm/arm_world_state.hpp"
#include "becca/core/bit_statistics.hpp"
#include "becca/core/co_activation.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/engine_setup.hpp"
#include "becca/core/width.hpp"

#include "test_states.hpp"

namespace {

using becca::BitStatistics;
using becca::BitStatisticsState;
using becca::CoActivation;
using becca::CoActivationState;
using becca::SavedArray;
using S = becca::State<64>;
using becca_test::bits;

// The message of the std::invalid_argument `f` throws ("" if it throws none).
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Width, TheSmallestInstantiatedWidthThatHoldsNBits) {
  EXPECT_EQ(becca::width_for(1), 64u);
  EXPECT_EQ(becca::width_for(64), 64u);
  EXPECT_EQ(becca::width_for(65), 256u);
  EXPECT_EQ(becca::width_for(256), 256u);
  EXPECT_EQ(becca::width_for(257), 1024u);
  EXPECT_EQ(becca::width_for(1024), 1024u);
  EXPECT_TRUE(contains(refusal([] { becca::width_for(0); }), "n_bits must be between 1 and 1024, got 0"));
  EXPECT_TRUE(contains(refusal([] { becca::width_for(1025); }), "got 1025"));
  EXPECT_TRUE(contains(refusal([] { becca::checked_n_bits(-3); }), "got -3"));
  for (std::size_t n : {1u, 64u, 65u, 246u, 300u, 1024u})
    EXPECT_EQ(becca::at_width(n, [](auto w) { return decltype(w)::value; }), becca::width_for(n));
}

BitStatistics<64> some_statistics() {
  BitStatistics<64> stats(10);
  const std::vector<S> history{bits({0, 3}), bits({3, 4}), bits({3, 9})};
  for (const S& s : history) stats.observe(s);
  stats.observe_goal_history(history.begin(), history.end());
  stats.end_interval();
  stats.observe(bits({1, 3}));
  stats.observe(bits({3}));  // an unfinished interval: bit 3 throughout, bit 1 in one state
  return stats;
}

TEST(BitStatisticsState, RestoreGivesBackWhatSavedHeld) {
  const BitStatistics<64> stats = some_statistics();
  BitStatistics<64> copy(10);
  copy.restore(stats.saved());
  EXPECT_EQ(copy.states(), stats.states());
  EXPECT_EQ(copy.goal_states(), stats.goal_states());
  EXPECT_EQ(copy.counts(), stats.counts());
  EXPECT_EQ(copy.goal_counts(), stats.goal_counts());
  EXPECT_EQ(copy.intervals(), 1u);
  EXPECT_EQ(copy.interval_counts(), stats.interval_counts());
  EXPECT_EQ(copy.throughout_counts(), stats.throughout_counts());
  EXPECT_EQ(copy.body_states(), 2u);
  EXPECT_EQ(copy.body_any(), bits({1, 3}));
  EXPECT_EQ(copy.body_all(), bits({3}));
  EXPECT_EQ(copy.slow_bits(1, 0.5), stats.slow_bits(1, 0.5));
}

TEST(BitStatisticsState, AStateWithoutTheGoalIntervalsRestoresWithNone) {
  BitStatisticsState s = some_statistics().saved();
  s.intervals.reset();
  s.interval_counts.reset();
  s.throughout_counts.reset();
  s.interval_states.reset();
  s.interval_any.reset();
  s.interval_all.reset();
  BitStatistics<64> copy(10);
  copy.restore(s);
  EXPECT_EQ(copy.states(), 5u);
  EXPECT_EQ(copy.intervals(), 0u);
  EXPECT_EQ(copy.body_states(), 0u);
}

TEST(BitStatisticsState, AHostileStateIsRefusedNamingTheFieldAndChangesNothing) {
  const BitStatisticsState good = some_statistics().saved();
  const auto refused = [&](auto change) {
    BitStatisticsState s = good;
    change(s);
    BitStatistics<64> target = some_statistics();
    target.observe(bits({5}));
    const auto before = target.saved().counts.values;
    const std::string message = refusal([&] { target.restore(s); });
    if (!message.empty()) {
      EXPECT_EQ(target.saved().counts.values, before) << message;
    }
    return message;
  };
  EXPECT_TRUE(contains(refused([](auto& s) { s.n_bits = 11; }), "n_bits 11 differs from this object's 10"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.states = -1; }), "negative total"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.counts.values.pop_back(); }), "'counts' must be 10 counts"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.goal_counts.shape = {2, 5}; }), "'goal_counts' must be 10 counts"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.counts.values[2] = -4; }), "negative count in 'counts'"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.counts.values[3] = 99; }), "count of bit 3 exceeds its total"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.interval_all.reset(); }), "need all of intervals"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.interval_states = -2; }), "negative total"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.interval_any->push_back(true); }),
                       "'interval_any' must be a bool array of 10"));
  EXPECT_TRUE(contains(refused([](auto& s) { (*s.throughout_counts).values[3] = 5; }), "interval count of bit 3"));
  EXPECT_TRUE(contains(refused([](auto& s) { (*s.interval_all)[7] = true; }), "set throughout but never set"));
  EXPECT_EQ(refused([](auto&) {}), "");  // the unchanged state is accepted
}

TEST(CoActivationState, RestoreGivesBackWhatSavedHeldAndRefusesAHostileState) {
  CoActivation<64> counts(4);
  for (const S& s : {bits({0, 1}), bits({1}), bits({2, 3}), bits({0, 1, 3})}) counts.observe(s);
  const CoActivationState good = counts.saved();
  EXPECT_EQ(good.pairs.shape, (std::vector<std::size_t>{4, 4}));
  CoActivation<64> copy(4);
  copy.restore(good);
  EXPECT_EQ(copy.states(), 4u);
  EXPECT_EQ(copy.pairs(), counts.pairs());

  const auto refused = [&](auto change) {
    CoActivationState s = good;
    change(s);
    CoActivation<64> target(4);
    const std::string message = refusal([&] { target.restore(s); });
    EXPECT_EQ(target.states(), 0u) << message;
    return message;
  };
  EXPECT_TRUE(contains(refused([](auto& s) { s.n_bits = 3; }), "CoActivation.set_state: n_bits 3 differs"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.states = -1; }), "negative total"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.pairs.shape = {16}; }), "'pairs' must be a 4 x 4 array of counts"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.pairs.values[5] = -1; }), "negative count in 'pairs'"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.pairs.values[1] += 1; }), "inconsistent"));
}

using becca::agent::NarrowingTrigger;
using becca::agent::NarrowingTriggerConfig;

NarrowingTriggerConfig after(std::int64_t n) {
  NarrowingTriggerConfig c;
  c.after = n;
  return c;
}

TEST(NarrowingTrigger, ItsConfigIsCheckedNamingTheField) {
  NarrowingTriggerConfig c;
  c.after = 0;
  EXPECT_TRUE(contains(refusal([&] { c.validate(); }), "after must be an int >= 1, got 0"));
  c.after = 1;
  c.min_intervals = -1;
  EXPECT_TRUE(contains(refusal([&] { c.validate(); }), "min_intervals must be an int >= 0, got -1"));
  c.min_intervals = 0;
  c.min_share = 1.5;
  EXPECT_TRUE(contains(refusal([&] { c.validate(); }), "min_share must be in [0, 1]"));
  EXPECT_TRUE(contains(refusal([] { NarrowingTrigger<64>(65, after(1)); }), "n_bits"));
  EXPECT_TRUE(contains(refusal([] { NarrowingTrigger<64>(8, after(1), bits({9})); }), "command_mask"));
}

// A plan {2} -> {7} succeeds twice from states with bit 4 and then fails from one without:
// with after = 2 the failure adds the copy {2, 4} -> {7} (bit 0, a command bit, is never
// required).
TEST(NarrowingTrigger, OneCallAStepNarrowsAPlanThatFailsWithoutItsCommonBits) {
  becca::Engine<64> engine({}, 8);
  const becca::Goal<64> goal(bits({7}));
  const std::uint64_t plan = engine.library().add(std::vector<S>{bits({2}), bits({7})}).id;
  NarrowingTrigger<64> trigger(8, after(2), bits({0}));
  const auto episode = [&](const S& start, const S& end) {
    engine.observe(start, goal);
    trigger.after_step(engine, nullptr, std::nullopt, false);
    engine.follow(plan, 1);
    trigger.after_step(engine, nullptr, static_cast<std::int64_t>(plan), false);
    EXPECT_TRUE(trigger.tracking());
    engine.observe(end, goal);
    return trigger.after_step(engine, nullptr, std::nullopt, false);
  };
  EXPECT_FALSE(episode(bits({0, 2, 4, 5}), bits({7})));
  EXPECT_FALSE(episode(bits({0, 2, 4}), bits({7})));
  const std::size_t before = engine.library().size();
  EXPECT_TRUE(episode(bits({2}), bits({5})));
  EXPECT_EQ(trigger.narrowed(), 1u);
  EXPECT_FALSE(trigger.tracking());
  EXPECT_GT(engine.library().size(), before);
  bool found = false;
  for (std::uint64_t id = 0; id < 64; ++id)
    if (engine.library().contains(id) && engine.library().sequence(id) == std::vector<S>{bits({2, 4}), bits({7})})
      found = true;
  EXPECT_TRUE(found);

  // Its bookkeeping survives saved() / restore().
  NarrowingTrigger<64> copy(8, after(2), bits({0}));
  copy.restore(trigger.saved());
  EXPECT_EQ(copy.narrowed(), 1u);
  EXPECT_EQ(copy.saved().plans.values, trigger.saved().plans.values);
  EXPECT_EQ(copy.saved().starts.values, trigger.saved().starts.values);
}

TEST(NarrowingTrigger, ABadStepIsRefusedBeforeAnythingChanges) {
  becca::Engine<64> engine({}, 8);
  engine.observe(bits({2}));
  NarrowingTrigger<64> trigger(8, after(1));
  becca::Engine<64> wide({}, 9);
  EXPECT_TRUE(contains(refusal([&] { trigger.after_step(wide, nullptr, std::nullopt, false); }),
                       "the engine has n_bits = 9, this narrowing 8"));
  EXPECT_TRUE(contains(refusal([&] { trigger.after_step(engine, nullptr, -1, false); }), "follow must be a plan id >= 0"));
  try {
    trigger.after_step(engine, nullptr, 12345, false);
    ADD_FAILURE() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_TRUE(contains(e.what(), "after_step: no plan 12345"));
  }
  NarrowingTriggerConfig slow = after(1);
  slow.slow = true;
  NarrowingTrigger<64> slow_trigger(8, slow);
  EXPECT_TRUE(contains(refusal([&] { slow_trigger.after_step(engine, nullptr, std::nullopt, false); }),
                       "needs the bit statistics"));
  BitStatistics<64> other(7);
  EXPECT_TRUE(contains(refusal([&] { slow_trigger.after_step(engine, &other, std::nullopt, false); }),
                       "the bit statistics have n_bits = 7"));
  EXPECT_FALSE(trigger.tracking());
}

TEST(NarrowingTrigger, AHostileStateIsRefusedNamingTheField) {
  using Saved = NarrowingTrigger<64>::Saved;
  Saved good;
  good.plans = SavedArray<std::int64_t>({3, 5});
  good.successes = SavedArray<std::int64_t>({1, 4});
  good.starts = SavedArray<bool>({2, 4}, {true, false, false, true, false, true, true, false});
  good.followed = Saved::Followed{5, 2.5, bits({1})};
  good.narrowed = 2;
  NarrowingTrigger<64> trigger(4, after(1));
  trigger.restore(good);
  EXPECT_TRUE(trigger.tracking());
  EXPECT_EQ(trigger.narrowed(), 2u);
  EXPECT_EQ(trigger.saved().starts.values, good.starts.values);

  const auto refused = [&](auto change) {
    Saved s = good;
    change(s);
    NarrowingTrigger<64> target(4, after(1));
    const std::string message = refusal([&] { target.restore(s); });
    EXPECT_FALSE(target.tracking()) << message;
    return message;
  };
  EXPECT_TRUE(contains(refused([](Saved& s) { s.starts.shape = {2, 3}; }), "do not fit"));
  EXPECT_TRUE(contains(refused([](Saved& s) { s.successes.values.pop_back(); }), "do not fit"));
  EXPECT_TRUE(contains(refused([](Saved& s) { s.narrowed = -1; }), "narrowed must be >= 0"));
  EXPECT_TRUE(contains(refused([](Saved& s) { s.plans.values[1] = 3; }), "distinct"));
  EXPECT_TRUE(contains(refused([](Saved& s) { s.successes.values[0] = 0; }), "successes >= 1"));
  EXPECT_TRUE(contains(refused([](Saved& s) { s.followed->plan = -7; }), "followed plan needs an id >= 0"));
  EXPECT_TRUE(contains(refused([](Saved& s) { s.followed->weight = std::nan(""); }), "finite weight"));
  EXPECT_TRUE(contains(refused([](Saved& s) { s.followed->state = bits({6}); }), "at or above n_bits = 4"));
}

using namespace becca::arm;

TEST(ArmWorldState, CommandsAreTwoLittleEndianBytesAStep) {
  const std::vector<std::uint16_t> commands{0x0000, 0x0102, 0xFFFF, 0x8001};
  const std::string bytes = encode_commands(commands);
  EXPECT_EQ(bytes, std::string("\x00\x00\x02\x01\xFF\xFF\x01\x80", 8));
  EXPECT_EQ(decode_commands(bytes), commands);
  EXPECT_TRUE(contains(refusal([] { decode_commands(std::string(3, '\0')); }), "odd number of bytes"));
}

TEST(ArmWorldState, EventKindsHaveTheirSavedNames) {
  for (ArmEvent::Kind k : {ArmEvent::Kind::set_task, ArmEvent::Kind::set_joint_state, ArmEvent::Kind::simulate_steps})
    EXPECT_EQ(event_kind(event_kind_name(k)), k);
  EXPECT_STREQ(event_kind_name(ArmEvent::Kind::simulate_steps), "simulate_steps");
  EXPECT_TRUE(contains(refusal([] { event_kind("teleport"); }), "unknown kind 'teleport'"));
  ArmEvent e;
  set_joint_state_values(e, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(joint_state_values(e), (std::array<double, 6>{1, 2, 3, 4, 5, 6}));
}

TEST(ArmWorldState, ALoadedWorldContinuesBitForBitLikeTheSavedOne) {
  ArmParams params;
  params.physics = Physics::eigen;
  ArmWorld world(7, params);
  CommandBits command;
  command[1] = command[6] = true;
  for (int i = 0; i < 5; ++i) world.step(command);
  world.set_joint_state({0.6, 1.2}, {0.0, 0.1}, {0.6, 1.2});
  world.step(CommandBits{});
  const ArmWorldState saved = save_state(world);
  EXPECT_EQ(saved.version, 1);
  EXPECT_EQ(saved.history.commands.size(), 6u);
  ArmWorld loaded = load_state(saved);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(loaded.step(command), world.step(command));
  EXPECT_EQ(loaded.joint_angles(), world.joint_angles());
}

TEST(ArmWorldState, AHostileStateIsRefused) {
  ArmParams params;
  params.physics = Physics::eigen;
  const ArmWorldState good = save_state(ArmWorld(1, params));
  ArmWorldState s = good;
  s.version = 2;
  EXPECT_TRUE(contains(refusal([&] { load_state(s); }), "ArmWorld state: unknown version 2"));
  s = good;
  s.params.time_step = -1.0;
  EXPECT_NE(refusal([&] { load_state(s); }), "");
  s = good;
  ArmEvent e;
  e.kind = ArmEvent::Kind::simulate_steps;
  e.steps = ArmWorld::kMaxSimulateSteps + 1;
  s.history.events.push_back(e);
  EXPECT_TRUE(contains(refusal([&] { load_state(s); }), "above the limit"));
  s = good;
  e.steps = 1;
  e.at = 3;  // after the (no) steps
  s.history.events.push_back(e);
  EXPECT_NE(refusal([&] { load_state(s); }), "");
  s = good;
  ArmEvent blow;
  blow.kind = ArmEvent::Kind::set_joint_state;
  set_joint_state_values(blow, {0.5, 1.3, 1e6, 0.0, 0.5, 1.3});
  e.at = 0;
  s.history.events = {blow, e};
  EXPECT_TRUE(contains(refusal([&] { load_state(s); }), "does not replay"));
}

using becca::agent::LearnedProjection;
using becca::agent::LearnedProjectionState;

LearnedProjection<64> projection(std::int64_t narrow_after) {
  becca::agent::LearnedContextConfig c;
  c.per_goal = true;
  c.narrow_after = narrow_after;
  return LearnedProjection<64>(c, 10, S{});
}

// A state with one goal set aside (masks {3} and {5, 9}: packed 0x10 0x00 and 0x04 0x40) and a
// narrowing record.
LearnedProjectionState some_projection_state() {
  LearnedProjectionState s;
  LearnedProjectionState::Goal goal;
  goal.masks = SavedArray<std::uint8_t>({2, 2}, {0x10, 0x00, 0x04, 0x40});
  goal.goal_states = 3;
  goal.goal_counts = SavedArray<std::uint64_t>(std::vector<std::uint64_t>{0, 0, 0, 3, 1, 0, 0, 0, 0, 2});
  s.goals.push_back(goal);
  LearnedProjectionState::Narrowing n;
  n.plans = SavedArray<std::int64_t>({3, 5});
  n.successes = SavedArray<std::int64_t>({1, 4});
  n.starts = SavedArray<std::uint8_t>({2, 2}, {0x90, 0x00, 0x40, 0x40});
  n.followed = LearnedProjectionState::Followed{5, 2.5, SavedArray<std::uint8_t>({0x10, 0x00})};
  n.narrowed = 2;
  s.narrowing = n;
  return s;
}

TEST(LearnedProjectionState, RestoreGivesBackWhatSavedHeld) {
  LearnedProjection<64> p = projection(2);
  p.restore(some_projection_state());
  const LearnedProjectionState s = p.saved();
  ASSERT_EQ(s.goals.size(), 1u);
  EXPECT_EQ(s.goals[0].masks.values, (std::vector<std::uint8_t>{0x04, 0x40, 0x10, 0x00}));  // sorted rows
  EXPECT_EQ(s.goals[0].goal_states, 3);
  ASSERT_TRUE(s.narrowing.has_value());
  EXPECT_EQ(s.narrowing->plans.values, (std::vector<std::int64_t>{3, 5}));
  EXPECT_EQ(s.narrowing->starts.values, (std::vector<std::uint8_t>{0x90, 0x00, 0x40, 0x40}));
  ASSERT_TRUE(s.narrowing->followed.has_value());
  EXPECT_EQ(s.narrowing->followed->plan, 5);
  EXPECT_EQ(p.narrowed(), 2u);
  LearnedProjection<64> copy = projection(2);
  copy.restore(s);
  EXPECT_EQ(copy.saved().goals[0].masks.values, s.goals[0].masks.values);
}

TEST(LearnedProjectionState, AHostileStateIsRefusedNamingTheFieldAndChangesNothing) {
  const LearnedProjectionState good = some_projection_state();
  const auto refused = [&](auto change, std::int64_t narrow_after = 2) {
    LearnedProjectionState s = good;
    change(s);
    LearnedProjection<64> target = projection(narrow_after);
    const std::string message = refusal([&] { target.restore(s); });
    EXPECT_TRUE(target.set_aside().empty()) << message;
    EXPECT_EQ(target.narrowed(), 0u) << message;
    return message;
  };
  using St = LearnedProjectionState;
  EXPECT_TRUE(contains(refused([](St& s) { s.goals.assign(300, s.goals[0]); }), "at most 256 goals"));
  EXPECT_TRUE(contains(refused([](St& s) { s.goals[0].masks.shape = {1, 4}; }), "masks must be a uint8 array (k >= 1, 2)"));
  EXPECT_TRUE(contains(refused([](St& s) { s.goals[0].masks = SavedArray<std::uint8_t>({0, 2}, {}); }), "k >= 1"));
  EXPECT_TRUE(contains(refused([](St& s) { s.goals[0].masks.values[1] = 0x01; }), "a goal mask has a bit at or above"));
  EXPECT_TRUE(contains(refused([](St& s) { s.goals[0].goal_states = -1; }), "'goal_states' must be an int from 0 to"));
  EXPECT_TRUE(contains(refused([](St& s) { s.goals[0].goal_counts.values.pop_back(); }), "'goal_counts' must be"));
  EXPECT_TRUE(contains(refused([](St& s) { s.goals[0].goal_counts.values[3] = 4; }), "exceeds its goal_states"));
  EXPECT_TRUE(contains(refused([](St& s) { s.narrowing->starts.shape = {1, 4}; }), "'narrowing' needs plans"));
  EXPECT_TRUE(contains(refused([](St& s) { s.narrowing->plans.values[1] = 3; }), "distinct"));
  EXPECT_TRUE(contains(refused([](St& s) { s.narrowing->successes.values[0] = 0; }), "successes from 1"));
  EXPECT_TRUE(contains(refused([](St& s) { s.narrowing->starts.values[3] = 0x01; }), "start state has a bit"));
  EXPECT_TRUE(contains(refused([](St& s) { s.narrowing->followed->plan = -1; }), "'followed' must be None"));
  EXPECT_TRUE(contains(refused([](St& s) { s.narrowing->followed->weight = INFINITY; }), "'followed' must be None"));
  EXPECT_TRUE(contains(refused([](St& s) { s.narrowing->followed->state.values = {0x10}; }), "'followed' must be None"));
  EXPECT_TRUE(contains(refused([](St& s) { s.narrowing->narrowed = -1; }), "'narrowed' must be an int"));
  EXPECT_TRUE(contains(refused([](St&) {}, 0), "this agent's rule has no narrow_after"));
  EXPECT_EQ(refused([](St& s) { s.narrowing.reset(); s.goals.clear(); }, 0), "");
}

using becca::agent::GoalReplay;
using becca::agent::GoalReplayState;

GoalReplay<64> replay() {
  becca::agent::GoalReplayConfig c;
  c.history = 4;
  return GoalReplay<64>(c, 10, S{}, true);
}

TEST(GoalReplayState, RestoreGivesBackWhatSavedHeldAndRefusesAHostileState) {
  GoalReplay<64> r = replay();
  CoActivation<64> counts(10);
  for (const S& s : {bits({0, 3}), bits({3, 4}), bits({9})}) r.before_observe(counts, s);
  r.reset();
  for (const S& s : {bits({1}), bits({2, 5}), bits({7})}) r.before_observe(counts, s);
  const GoalReplayState good = r.saved(false);
  EXPECT_EQ(good.seen, 6);
  EXPECT_EQ(good.states.shape, (std::vector<std::size_t>{4, 2}));
  GoalReplay<64> copy = replay();
  copy.restore(good, false);
  EXPECT_EQ(copy.recent(), r.recent());
  EXPECT_EQ(copy.seen(), 6u);

  const auto refused = [&](auto change, bool has_coarse = false) {
    GoalReplayState s = good;
    change(s);
    GoalReplay<64> target = replay();
    const std::string message = refusal([&] { target.check(s, has_coarse); });
    EXPECT_EQ(refusal([&] { target.restore(s, has_coarse); }), message);
    if (!message.empty()) {
      EXPECT_EQ(target.seen(), 0u) << message;
    }
    return message;
  };
  EXPECT_TRUE(contains(refused([](auto& s) { s.seen = -1; }), "'seen' must be an int from 0 to"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.seen = 3; }),
                       "expected 3 kept states (3 x 2 uint8, bits packed) and 3 flags, got arrays of shape (4,2) and (4,)"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.states_typed = false; }), "got arrays of shape (4,2)"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.starts.shape = {GoalReplayState::kNoArray}; }), "and ?"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.states.values[1] = 0x01; }), "a kept state has a bit set at or above"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.view = std::vector<bool>(9); }), "'view' must be None or a bool array of 10"));
  EXPECT_TRUE(contains(refused([](auto& s) { s.coarse_held = true; }), "True only with a coarse recording view"));
  EXPECT_EQ(refused([](auto& s) { s.coarse_held = true; }, true), "");
  EXPECT_TRUE(contains(refused([](auto& s) { s.reached.push_back(SavedArray<bool>({1, 9}, std::vector<bool>(9))); }),
                       "'reached' must be a list of (masks, 10) bool arrays"));
}

TEST(EngineSetup, TheRecordingViewOptionsAreChecked) {
  becca::RecordingParams on;
  on.enabled = true;
  const std::optional<S> view = bits({0, 2}), none = S{};
  EXPECT_TRUE(contains(refusal([&] { becca::make_engine<64>({}, 8, {}, view); }), "record_view is given but record is False"));
  EXPECT_TRUE(contains(refusal([&] { becca::make_engine<64>({}, 8, on, std::nullopt, view); }), "needs record_view"));
  EXPECT_TRUE(contains(refusal([&] { becca::make_engine<64>({}, 8, on, none); }), "no bit set"));
  EXPECT_TRUE(contains(refusal([&] { becca::make_engine<64>({}, 8, on, view, none); }), "no bit set"));
  const becca::Engine<64> e = becca::make_engine<64>({}, 8, on, none, view);
  ASSERT_NE(e.recording_view(), nullptr);
  EXPECT_EQ(e.recording_view()->first, *view);
  EXPECT_EQ(e.recording_view()->rest, S{});
  becca::Engine<64> off({}, 8);
  EXPECT_TRUE(contains(refusal([&] { becca::set_recording_view(off, *view); }), "recording is off"));
}

}  // namespace

// becca::agent::Agent and AgentConfig: the config's checks and presets, and the step, goal and
// reset on a small corridor world (8 bits: 0-1 commands left / right, 2-6 the position one-hot,
// goal at position 4). The bit-for-bit agreement with the Python Agent over whole runs is
// tests/python/agent/test_native_agent.py's; here each piece is checked on its own, the paper
// agent's step against the pipeline written out (Engine, Planner, PCG64).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/agent/agent.hpp"
#include "test_states.hpp"

namespace {

using becca::Engine;
using becca::Event;
using becca::Goal;
using becca::State;
using becca::agent::Agent;
using becca::agent::AgentConfig;
using becca::agent::Bits;
using becca::agent::Decision;
using becca::agent::DecisionKind;
using becca::agent::PCG64;
using becca::agent::Planner;
using becca_test::bits;

using S = State<64>;
constexpr std::size_t kBits = 7;
const S kCommandMask = bits({0, 1});
const Goal<64> kGoal(bits({5}));     // position 3
const Goal<64> kOtherGoal(bits({2}));  // position 0

// A corridor of 5 cells; command bit 0 moves left, bit 1 right (both or none: stay). The state
// holds the position and the command that produced it.
struct Corridor {
  int position = 0;
  S state() const {
    S s;
    s.set(static_cast<std::size_t>(2 + position));
    return s;
  }
  S step(const S& command) {
    if (command[0] && !command[1] && position > 0) --position;
    if (command[1] && !command[0] && position < 4) ++position;
    return state() | (command & kCommandMask);
  }
};

std::string invalid_message(const AgentConfig& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

template <class F>
std::string construction_message(F&& make) {
  try {
    make();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(AgentConfig, PresetsAreValid) {
  EXPECT_NO_THROW(AgentConfig::paper().validate());
  EXPECT_NO_THROW(AgentConfig::learned().validate());
  EXPECT_NO_THROW(AgentConfig{}.validate());
}

TEST(AgentConfig, PaperIsEveryDefault) {
  const AgentConfig paper = AgentConfig::paper();
  const AgentConfig defaults;
  EXPECT_EQ(paper.engine, defaults.engine);
  EXPECT_EQ(paper.recording, defaults.recording);
  EXPECT_FALSE(paper.recording.enabled);
  EXPECT_FALSE(paper.planner.chains);
  EXPECT_FALSE(paper.planner.replan);
  EXPECT_EQ(paper.planner.exploration.start, 0.3);
  EXPECT_EQ(paper.planner.exploration.end, 0.05);
  EXPECT_EQ(paper.engine.max_length, 5u);
  EXPECT_EQ(paper.engine.capacity, 0u);
  EXPECT_FALSE(paper.learned_context || paper.coarse_record_view || paper.goal_replay || paper.context_mask ||
               paper.record_view || paper.observation_mask);
  EXPECT_EQ(paper.planner.discount_power, becca::agent::numpy_discount_power_0_8());
}

TEST(AgentConfig, LearnedIsPythonsLearnedPreset) {
  // PRESETS["learned"] of python/becca_cpp/agent.py, entry by entry.
  const AgentConfig c = AgentConfig::learned();
  ASSERT_TRUE(c.learned_context.has_value());
  const auto expected = becca::agent::LearnedContextConfig::learned();
  EXPECT_EQ(c.learned_context->min_recurrence, expected.min_recurrence);
  EXPECT_EQ(c.learned_context->per_goal, expected.per_goal);
  EXPECT_EQ(c.learned_context->narrow_after, expected.narrow_after);
  EXPECT_EQ(c.engine.max_length, 16u);
  EXPECT_TRUE(c.planner.replan);
  EXPECT_EQ(c.engine.capacity, 50000u);
  EXPECT_TRUE(c.recording.enabled);
  EXPECT_EQ(c.recording.max_window, 5u);
  EXPECT_TRUE(c.planner.chains);
  EXPECT_TRUE(c.planner.chain_cache);
  EXPECT_EQ(c.planner.chain_backoff, 16u);
  EXPECT_EQ(c.planner.work_budget, 20000u);
  EXPECT_EQ(c.planner.exploration.start, 0.3);
  EXPECT_EQ(c.planner.exploration.end, 0.0);
  EXPECT_EQ(c.planner.exploration.half_life, 2000.0);
  EXPECT_EQ(c.engine.weaken_factor, 0.1);
  ASSERT_TRUE(c.coarse_record_view.has_value());
  EXPECT_EQ(c.coarse_record_view->min_support, 30);
  EXPECT_EQ(c.coarse_record_view->first_update, 1000);
  ASSERT_TRUE(c.goal_replay.has_value());
  EXPECT_EQ(c.goal_replay->history, 8192);
  EXPECT_TRUE(c.goal_replay->scoped);
  // everything else stays at its default
  EXPECT_EQ(c.engine.initial_weight, 1.0);
  EXPECT_EQ(c.planner.discount, 0.8);
  EXPECT_EQ(c.planner.max_hops, 3u);
  EXPECT_FALSE(c.context_mask || c.record_view || c.observation_mask || c.learned_within);
}

TEST(AgentConfig, PresetByName) {
  EXPECT_TRUE(AgentConfig::preset("default").planner.chains);
  EXPECT_TRUE(AgentConfig::preset("auto").planner.chains);
  EXPECT_TRUE(AgentConfig::preset("learned").planner.chains);
  EXPECT_FALSE(AgentConfig::preset("paper").planner.chains);
  EXPECT_THROW(AgentConfig::preset("best"), std::invalid_argument);
  EXPECT_NE(construction_message([] { AgentConfig::preset("nope"); }).find("preset"), std::string::npos);
}

TEST(AgentConfig, NumpyTableIsPowExceptTwoEntries) {
  const auto& table = becca::agent::numpy_discount_power_0_8();
  ASSERT_EQ(table.size(), 17u);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const double pow = std::pow(0.8, static_cast<double>(k) - 1.0);
    if (k == 3 || k == 9)
      EXPECT_EQ(table[k], std::nextafter(pow, 0.0)) << k;
    else
      EXPECT_EQ(table[k], pow) << k;
  }
}

TEST(AgentConfig, InvalidOptionsNameTheParameter) {
  AgentConfig c = AgentConfig::learned();
  c.engine.max_length = 1;
  EXPECT_NE(invalid_message(c).find("max_length"), std::string::npos);
  c = AgentConfig::learned();
  c.engine.weaken_factor = 1.5;
  EXPECT_NE(invalid_message(c).find("weaken_factor"), std::string::npos);
  c = AgentConfig::learned();
  c.recording.max_window = 1;
  EXPECT_NE(invalid_message(c).find("max_window"), std::string::npos);
  c = AgentConfig::learned();
  c.planner.discount = 0.0;
  EXPECT_NE(invalid_message(c).find("Planner.discount"), std::string::npos);
  c = AgentConfig::learned();
  c.planner.discount = 0.5;  // the preset's table is 0.8's
  EXPECT_NE(invalid_message(c).find("discount_power"), std::string::npos);
  c.planner.discount_power.clear();  // std::pow's table for 0.5
  EXPECT_EQ(invalid_message(c), "");
  c = AgentConfig::learned();
  c.learned_context->min_lift = -1.0;
  EXPECT_NE(invalid_message(c).find("min_lift"), std::string::npos);
  c = AgentConfig::learned();
  c.coarse_record_view->min_support = 0;
  EXPECT_NE(invalid_message(c).find("min_support"), std::string::npos);
  c = AgentConfig::learned();
  c.goal_replay->history = 0;
  EXPECT_NE(invalid_message(c).find("history"), std::string::npos);
  c = AgentConfig::learned();
  c.recording.enabled = false;
  EXPECT_NE(invalid_message(c).find("coarse_record_view"), std::string::npos);
  c.coarse_record_view.reset();
  EXPECT_NE(invalid_message(c).find("goal_replay"), std::string::npos);
  c = AgentConfig::learned();
  c.record_view = Bits(kBits, true);
  EXPECT_NE(invalid_message(c).find("record_view"), std::string::npos);
  c = AgentConfig::paper();
  c.record_view = Bits(kBits, true);
  EXPECT_NE(invalid_message(c).find("record_view"), std::string::npos);
  c = AgentConfig::paper();
  c.learned_within = Bits(kBits, true);
  EXPECT_NE(invalid_message(c).find("within"), std::string::npos);
}

TEST(Agent, ConstructorChecksItsArguments) {
  EXPECT_NE(construction_message([] { Agent<64> a(0, kCommandMask, kGoal, 1); }).find("n_bits"), std::string::npos);
  EXPECT_NE(construction_message([] { Agent<64> a(65, kCommandMask, kGoal, 1); }).find("n_bits"), std::string::npos);
  EXPECT_NE(construction_message([] { Agent<64> a(kBits, S(), kGoal, 1); }).find("command_mask"), std::string::npos);
  EXPECT_NE(construction_message([] { Agent<64> a(kBits, bits({9}), kGoal, 1); }).find("command_mask"),
            std::string::npos);
  EXPECT_NE(construction_message([] { Agent<64> a(kBits, kCommandMask, Goal<64>(bits({9})), 1); }).find("goal"),
            std::string::npos);
  AgentConfig c = AgentConfig::paper();
  c.context_mask = Bits(3, true);
  EXPECT_NE(construction_message([&] { Agent<64> a(kBits, kCommandMask, kGoal, 1, c); }).find("context_mask"),
            std::string::npos);
  c = AgentConfig::paper();
  c.commands = {Bits(kBits, true)};
  EXPECT_NE(construction_message([&] { Agent<64> a(kBits, kCommandMask, kGoal, 1, c); }).find("commands"),
            std::string::npos);
  c = AgentConfig::paper();
  c.planner.discount = 2.0;
  EXPECT_NE(construction_message([&] { Agent<64> a(kBits, kCommandMask, kGoal, 1, c); }).find("Planner.discount"),
            std::string::npos);
}

TEST(Agent, DefaultActionSetIsNoOpThenEachCommandBit) {
  Agent<64> agent(kBits, kCommandMask, kGoal, 1, AgentConfig::paper());
  ASSERT_EQ(agent.commands().size(), 3u);
  EXPECT_EQ(agent.commands()[0], S());
  EXPECT_EQ(agent.commands()[1], bits({0}));
  EXPECT_EQ(agent.commands()[2], bits({1}));
}

TEST(Agent, PaperStepIsThePipelineWrittenOut) {
  // The paper's agent: observe against the goal, the Planner's choice with the agent's stream,
  // carry it out. The same loop by hand must give the same commands, events and decisions.
  const AgentConfig config = AgentConfig::paper();
  Agent<64> agent(kBits, kCommandMask, kGoal, 7, config);
  Engine<64> engine(config.engine, kBits, config.recording);
  Planner<64> planner(config.planner);
  PCG64 rng(7);
  const std::vector<S> commands = becca::agent::single_bit_commands<64>(kCommandMask, kBits);
  Corridor world_a, world_b;
  S state_a = world_a.state(), state_b = world_b.state();
  int follows = 0;
  for (int t = 0; t < 600; ++t) {
    const S command_a = agent.step(state_a);
    const Event event = engine.observe(state_b, kGoal);
    const Decision<64> decision = planner.choose(engine, state_b, kGoal, commands, rng);
    Agent<64>::carry_out(engine, decision);
    ASSERT_EQ(command_a, decision.command) << "step " << t;
    ASSERT_EQ(agent.last_event(), event) << "step " << t;
    ASSERT_EQ(agent.last_decision(), decision.kind) << "step " << t;
    follows += decision.kind == DecisionKind::follow;
    EXPECT_TRUE((command_a & ~kCommandMask).none());
    state_a = world_a.step(command_a);
    state_b = world_b.step(decision.command);
  }
  EXPECT_EQ(agent.steps(), 600u);
  EXPECT_GT(follows, 0);  // the corridor's goal is learnt: plans are followed
  EXPECT_EQ(agent.engine().library().size(), engine.library().size());
  EXPECT_EQ(agent.rng().state(), rng.state());
}

TEST(Agent, SameSeedSameRun) {
  for (const char* preset : {"paper", "learned"}) {
    Agent<64> a(kBits, kCommandMask, kGoal, 3, AgentConfig::preset(preset));
    Agent<64> b(kBits, kCommandMask, kGoal, 3, AgentConfig::preset(preset));
    Corridor wa, wb;
    S sa = wa.state(), sb = wb.state();
    for (int t = 0; t < 1500; ++t) {
      const S ca = a.step(sa), cb = b.step(sb);
      ASSERT_EQ(ca, cb) << preset << " step " << t;
      sa = wa.step(ca);
      sb = wb.step(cb);
    }
    EXPECT_EQ(a.engine().library().size(), b.engine().library().size());
  }
}

TEST(Agent, LearnedAgentLearnsTheCorridor) {
  Agent<64> agent(kBits, kCommandMask, kGoal, 5, AgentConfig::learned());
  Corridor world;
  S state = world.state();
  int reached_late = 0;
  for (int t = 0; t < 3000; ++t) {
    state = world.step(agent.step(state));
    if (t >= 2000) reached_late += kGoal.satisfied(state);
  }
  EXPECT_GT(agent.projections_added(), 0u);  // the learned projection added tails
  ASSERT_NE(agent.bit_statistics(), nullptr);
  EXPECT_EQ(agent.bit_statistics()->states(), 3000u);
  ASSERT_NE(agent.goal_replay(), nullptr);
  EXPECT_EQ(agent.goal_replay()->seen(), 3000u);
  // a random walk stays at the goal about one step in five; the agent's plans reach it far more
  // often (it walks there and stays or returns)
  EXPECT_GT(reached_late, 400);
}

TEST(Agent, NewGoalCancelsThePlanAndAKeptGoalDoesNot) {
  Agent<64> agent(kBits, kCommandMask, kGoal, 2, AgentConfig::paper());
  Corridor world;
  S state = world.state();
  int t = 0;
  for (; t < 5000 && !agent.engine().following(); ++t) state = world.step(agent.step(state));
  ASSERT_TRUE(agent.engine().following().has_value()) << "no plan followed in 5000 steps";
  agent.set_goal(Goal<64>(bits({5})));  // the same masks: nothing happens
  EXPECT_TRUE(agent.engine().following().has_value());
  agent.set_goal(kOtherGoal);
  EXPECT_FALSE(agent.engine().following().has_value());
  EXPECT_FALSE(agent.planner().subgoal().has_value());
  EXPECT_EQ(agent.goal()->masks(), kOtherGoal.masks());
  EXPECT_THROW(agent.set_goal(Goal<64>(bits({9}))), std::invalid_argument);
}

TEST(Agent, HazardAloneOrBesideTheGoal) {
  const Goal<64> hazard(bits({2}));  // position 0
  // an agent needs a goal, a hazard or both; masks within n_bits
  EXPECT_THROW(Agent<64>(kBits, kCommandMask, std::nullopt, std::nullopt, 1, AgentConfig::paper()),
               std::invalid_argument);
  EXPECT_THROW(Agent<64>(kBits, kCommandMask, std::nullopt, Goal<64>(bits({9})), 1, AgentConfig::paper()),
               std::invalid_argument);
  for (const AgentConfig& config : {AgentConfig::paper(), AgentConfig::learned()}) {
    Agent<64> agent(kBits, kCommandMask, std::nullopt, hazard, 3, config);
    EXPECT_FALSE(agent.goal().has_value());
    Corridor world;
    S state = world.state();
    int hazards = 0;
    for (int t = 0; t < 2000; ++t) {
      const S command = agent.step(state);
      EXPECT_FALSE((command & ~kCommandMask).any());
      hazards += agent.last_event() == Event::hazard;
      // no goal: no plan is weighed, every decision explores
      EXPECT_TRUE(agent.last_decision() == DecisionKind::explore_unfamiliar ||
                  agent.last_decision() == DecisionKind::explore_no_plan);
      state = world.step(command);
    }
    EXPECT_GT(hazards, 0);
    EXPECT_GT(agent.engine().library().size(), 0u);  // the tails ending in the hazard
    EXPECT_THROW(agent.set_hazard(std::nullopt), std::invalid_argument);  // neither goal nor hazard
    EXPECT_NO_THROW(agent.set_goal(std::nullopt));  // no goal still: the hazard alone
    agent.set_goal(kGoal);
    agent.set_hazard(std::nullopt);  // the goal alone now
    EXPECT_FALSE(agent.hazard().has_value());
    EXPECT_THROW(agent.set_goal(std::nullopt), std::invalid_argument);
    for (int t = 0; t < 200; ++t) {
      state = world.step(agent.step(state));
      EXPECT_NE(agent.last_event(), Event::hazard);
    }
    agent.set_hazard(Goal<64>(bits({6})));
    EXPECT_THROW(agent.set_hazard(Goal<64>(bits({9}))), std::invalid_argument);
    EXPECT_EQ(agent.hazard()->masks(), Goal<64>(bits({6})).masks());
  }
}

TEST(Agent, ResetForgetsTheEpisodeAndKeepsTheLibrary) {
  Agent<64> agent(kBits, kCommandMask, kGoal, 4, AgentConfig::learned());
  Corridor world;
  S state = world.state();
  for (int t = 0; t < 500; ++t) state = world.step(agent.step(state));
  const std::size_t library = agent.engine().library().size();
  ASSERT_GT(library, 0u);
  ASSERT_TRUE(agent.last_event().has_value());
  agent.reset();
  EXPECT_TRUE(agent.engine().history().empty());
  EXPECT_FALSE(agent.engine().following().has_value());
  EXPECT_FALSE(agent.last_event().has_value());
  EXPECT_FALSE(agent.last_decision().has_value());
  EXPECT_TRUE(agent.goal_replay()->next_starts());
  EXPECT_EQ(agent.engine().library().size(), library);
  EXPECT_EQ(agent.steps(), 500u);
}

TEST(Agent, DecisionRuleAndGoalCallbackHooks) {
  Agent<64> agent(kBits, kCommandMask, kGoal, 1, AgentConfig::paper());
  int calls = 0;
  agent.set_decision_rule([&](const Engine<64>&, const S&, const Goal<64>*, const std::vector<S>& commands, PCG64&) {
    ++calls;
    Decision<64> d;
    d.command = commands[2];
    d.kind = DecisionKind::explore_no_plan;
    return d;
  });
  agent.set_goal_callback([](const S& state) -> std::optional<Goal<64>> {
    if (state[6]) return kOtherGoal;  // at the corridor's end, the goal moves to its start
    return std::nullopt;
  });
  Corridor world;
  S state = world.state();
  for (int t = 0; t < 6; ++t) {
    const S command = agent.step(state);
    EXPECT_EQ(command, bits({1}));
    EXPECT_EQ(agent.last_decision(), DecisionKind::explore_no_plan);
    state = world.step(command);
  }
  EXPECT_EQ(calls, 6);
  EXPECT_EQ(agent.goal()->masks(), kOtherGoal.masks());  // position 4 seen at step 5
  agent.set_decision_rule([](const Engine<64>&, const S&, const Goal<64>*, const std::vector<S>&, PCG64&) {
    Decision<64> d;
    d.command = bits({4});  // not a command bit
    return d;
  });
  EXPECT_THROW(agent.step(state), std::invalid_argument);
}

TEST(Agent, LearnedGoalChangeReplaysAndSwitchesCounts) {
  Agent<64> agent(kBits, kCommandMask, kGoal, 6, AgentConfig::learned());
  Corridor world;
  S state = world.state();
  for (int t = 0; t < 1500; ++t) state = world.step(agent.step(state));
  ASSERT_FALSE(agent.goal_replay()->view().has_value());
  const std::size_t before = agent.engine().library().size();
  agent.set_goal(kOtherGoal);  // never reached before: the kept states are replayed over its group
  ASSERT_TRUE(agent.goal_replay()->view().has_value());
  EXPECT_EQ(*agent.goal_replay()->view(), bits({2, 3, 4, 5, 6}));  // the position's one-hot group
  EXPECT_GE(agent.engine().library().size(), before);
  EXPECT_EQ(agent.learned_projection()->set_aside().size(), 1u);  // the old goal's counts set aside
  EXPECT_EQ(agent.bit_statistics()->goal_states(), 0u);          // the new goal's: none yet
  for (int t = 0; t < 500; ++t) state = world.step(agent.step(state));
  agent.set_goal(kGoal);  // back: its counts are taken up again
  EXPECT_GT(agent.bit_statistics()->goal_states(), 0u);
  for (int t = 0; t < 200; ++t) state = world.step(agent.step(state));
  EXPECT_EQ(agent.steps(), 2200u);
}

TEST(Agent, TheStateWidthDoesNotChangeTheRun) {
  // The same corridor at widths 64 and 256: the same commands (nothing depends on the width).
  Agent<64> narrow(kBits, kCommandMask, kGoal, 8, AgentConfig::learned());
  Agent<256> wide(kBits, becca::resize_state<256>(kCommandMask), Goal<256>(becca::resize_state<256>(bits({5}))), 8,
                  AgentConfig::learned());
  Corridor wn, ww;
  S sn = wn.state(), sw = ww.state();
  for (int t = 0; t < 2500; ++t) {
    const S cn = narrow.step(sn);
    const State<256> cw = wide.step(becca::resize_state<256>(sw));
    ASSERT_EQ(becca::resize_state<256>(cn), cw) << "step " << t;
    sn = wn.step(cn);
    sw = ww.step(becca::resize_state<64>(cw));
  }
  EXPECT_EQ(narrow.engine().library().size(), wide.engine().library().size());
}

}  // namespace

namespace {

// What bc.Agent.from_bytes does with a saved agent (agent.hpp's restore, set_engine and the
// writable parts): an Agent made with the same config continues another one's run exactly.
TEST(Agent, RestoredFromAnotherAgentsPartsItContinuesTheRun) {
  Agent<64> a(kBits, kCommandMask, kGoal, 4, AgentConfig::learned());
  Corridor world;
  S state = world.state();
  for (int t = 0; t < 1500; ++t) state = world.step(a.step(state));
  Agent<64> b(kBits, kCommandMask, kGoal, 99, AgentConfig::learned());
  b.set_engine(a.engine());
  b.restore(a.goal(), a.hazard(), a.steps(), a.projections_added(), a.last_event());
  b.mutable_planner().set_state(a.planner().state(), a.planner().subgoal());
  b.mutable_bit_statistics()->restore(a.bit_statistics()->saved());
  b.mutable_learned_projection()->restore(a.learned_projection()->saved());
  b.mutable_co_activation()->restore(a.co_activation()->saved());
  b.mutable_goal_replay()->restore(a.goal_replay()->saved(a.coarse_record_view()->held()), true);
  b.mutable_coarse_record_view()->set_held(a.coarse_record_view()->held());
  b.rng().set_state(a.rng().state());
  EXPECT_EQ(b.steps(), 1500u);
  EXPECT_EQ(b.last_event(), a.last_event());
  for (int t = 0; t < 1000; ++t) {
    const S ca = a.step(state), cb = b.step(state);
    ASSERT_EQ(ca, cb) << "step " << t;
    ASSERT_EQ(a.last_decision(), b.last_decision()) << "step " << t;
    state = world.step(ca);
  }
  EXPECT_EQ(a.engine().library().size(), b.engine().library().size());
  EXPECT_THROW(b.restore(std::nullopt, std::nullopt, 0, 0, std::nullopt), std::invalid_argument);
  EXPECT_THROW(b.set_engine(Engine<64>(becca::LearningParams{}, kBits + 1)), std::invalid_argument);
  // an engine of other learning parameters than the config's: an agent file could not hold both
  try {
    b.set_engine(Engine<64>(becca::LearningParams{}, kBits));
    ADD_FAILURE() << "set_engine took an engine of other learning parameters";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("learning parameters"), std::string::npos) << e.what();
  }
  EXPECT_EQ(b.engine().library().size(), a.engine().library().size());  // (left as it was)
}

TEST(Agent, SetCommandsChecksTheRowsAndExploresWithThem) {
  Agent<64> agent(kBits, kCommandMask, kGoal, 1, AgentConfig::paper());
  EXPECT_THROW(agent.set_commands({bits({0, 3})}), std::invalid_argument);  // bit 3 is no command bit
  EXPECT_THROW(agent.set_commands({}), std::invalid_argument);
  agent.set_commands({bits({1})});  // only "right": every exploration goes right
  Corridor world;
  S state = world.state();
  for (int t = 0; t < 3; ++t) EXPECT_EQ(agent.step(state), bits({1})) << t;
}

}  // namespace

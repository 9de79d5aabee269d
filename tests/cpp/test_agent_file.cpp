// The agent file (becca/agent/agent_file.hpp, version 2): an agent saved mid-run and loaded
// continues exactly as the agent that was not saved (the same commands, events and decisions
// for hundreds of steps, and at the end the same file), for the paper and the learned presets,
// with a hazard, on a grid world with goal changes and episode resets and on the arm; and a
// damaged or foreign file is refused with AgentFileError naming the problem, never a crash
// (this test runs under ASan/UBSan in CI).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "becca/agent/agent_file.hpp"
#include "becca/arm/arm_world.hpp"
#include "becca/arm/reaching_task.hpp"
#include "becca/core/checksum.hpp"
#include "becca/core/persistence.hpp"

namespace {

using becca::Goal;
using becca::State;
using becca::agent::Agent;
using becca::agent::AgentConfig;
using becca::agent::AgentFileError;
using becca::agent::AgentFileExtras;
using Bytes = std::vector<std::uint8_t>;

// A 5 x 5 grid: bits 0-3 the commands (up, down, left, right), 4-28 the cell one-hot. A goal
// is a cell; the hazard (if any) is the centre cell.
constexpr std::size_t kGridBits = 29;
constexpr std::size_t W = 64;
using S = State<W>;

S cell(int row, int col) {
  S s;
  s.set(static_cast<std::size_t>(4 + 5 * row + col));
  return s;
}

S grid_command_mask() {
  S m;
  for (std::size_t b = 0; b < 4; ++b) m.set(b);
  return m;
}

struct Grid {
  int row = 0, col = 0;
  S state(const S& command = {}) const { return cell(row, col) | (command & grid_command_mask()); }
  S step(const S& c) {
    if (c.count() == 1) {
      if (c[0] && row > 0) --row;
      if (c[1] && row < 4) ++row;
      if (c[2] && col > 0) --col;
      if (c[3] && col < 4) ++col;
    }
    return state(c);
  }
};

Goal<W> corner(int k) { return Goal<W>(cell(k % 2 ? 4 : 0, k / 2 % 2 ? 4 : 0)); }

std::unique_ptr<Agent<W>> grid_agent(const AgentConfig& config, bool hazard) {
  std::optional<Goal<W>> h;
  if (hazard) h = Goal<W>(cell(2, 2));
  return std::make_unique<Agent<W>>(kGridBits, grid_command_mask(), std::optional<Goal<W>>(corner(3)), h, 7, config);
}

template <std::size_t AW>
std::unique_ptr<Agent<AW>> reload(const Agent<AW>& agent, const AgentFileExtras& extras = {}) {
  const Bytes bytes = becca::agent::to_bytes(agent, extras);
  auto loaded = becca::agent::from_bytes(bytes);
  auto* typed = std::get_if<std::unique_ptr<Agent<AW>>>(&loaded.agent);
  if (typed == nullptr) throw std::logic_error("loaded at another width");
  EXPECT_EQ(loaded.extras, extras);
  EXPECT_EQ(becca::agent::to_bytes(**typed, extras), bytes) << "a loaded agent saves other bytes";
  return std::move(*typed);
}

// Two agents on two grids in lockstep from the start; at each save step the second is replaced
// by its reloaded copy. Goal changes every 450 steps, an episode reset every 700. Returns how
// many decisions followed a plan (so a test can say the run is not all exploration).
int run_grid_pair(const AgentConfig& config, bool hazard, int steps, std::vector<int> saves) {
  auto reference = grid_agent(config, hazard);
  auto saved = grid_agent(config, hazard);
  Grid a, b;
  S sa = a.state(), sb = b.state();
  int follows = 0;
  for (int t = 0; t < steps; ++t) {
    if (t > 0 && t % 450 == 0) {
      reference->set_goal(corner(t / 450));
      saved->set_goal(corner(t / 450));
    }
    if (t > 0 && t % 700 == 0) {
      reference->reset();
      saved->reset();
      a = Grid{};
      b = Grid{};
      sa = a.state();
      sb = b.state();
    }
    for (const int k : saves)
      if (t == k) saved = reload(*saved);
    const S ca = reference->step(sa);
    const S cb = saved->step(sb);
    EXPECT_EQ(ca, cb) << "commands differ at step " << t;
    EXPECT_EQ(reference->last_event(), saved->last_event()) << "events differ at step " << t;
    EXPECT_EQ(reference->last_decision(), saved->last_decision()) << "decisions differ at step " << t;
    if (ca != cb) return follows;
    if (reference->last_decision() == becca::agent::DecisionKind::follow ||
        reference->last_decision() == becca::agent::DecisionKind::continue_plan)
      ++follows;
    sa = a.step(ca);
    sb = b.step(cb);
  }
  EXPECT_EQ(becca::agent::to_bytes(*reference), becca::agent::to_bytes(*saved)) << "the two agents ended apart";
  return follows;
}

TEST(AgentFile, PaperAgentContinuesExactly) {
  EXPECT_GT(run_grid_pair(AgentConfig::paper(), false, 3000, {1, 333, 1200, 2100}), 100);
}

TEST(AgentFile, LearnedAgentContinuesExactly) {
  // 2,000+ steps: the coarse view's updates at 1000 and 2000, the goal replay at each goal change.
  EXPECT_GT(run_grid_pair(AgentConfig::learned(), false, 3000, {0, 10, 999, 1000, 1451, 2222}), 100);
}

TEST(AgentFile, HazardAgentContinuesExactly) {
  EXPECT_GT(run_grid_pair(AgentConfig::learned(), true, 2500, {500, 1501}), 50);
  run_grid_pair(AgentConfig::paper(), true, 1500, {700});
}

TEST(AgentFile, LearnedAgentWithEveryPartContinuesExactly) {
  AgentConfig config = AgentConfig::learned();
  config.learned_context->narrow_after = 3;  // the narrowing's bookkeeping too
  config.learned_context->per_goal = true;
  config.planner.chain_interval = 5;
  run_grid_pair(config, false, 2500, {300, 1800});
}

TEST(AgentFile, TheArmWithTheLearnedAgentContinuesExactly) {
  constexpr std::size_t AW = becca::arm::kStateWidth;
  becca::arm::ArmWorld wa(10), wb(10);
  wa.set_task(becca::arm::subtask_a());
  wb.set_task(becca::arm::subtask_a());
  auto sa = wa.reset(10), sb = wb.reset(10);
  const auto make = [&] {
    return std::make_unique<Agent<AW>>(wa.n_bits(), wa.command_mask(), Goal<AW>(wa.goal_mask()), 10,
                                       AgentConfig::learned());
  };
  auto reference = make(), saved = make();
  for (int t = 0; t < 2600; ++t) {
    if (t == 1200 || t == 2000) saved = reload(*saved, {{"python", {1, 2, 3}}});
    const auto ca = reference->step(sa);
    const auto cb = saved->step(sb);
    ASSERT_EQ(ca, cb) << "commands differ at step " << t;
    sa = wa.step(ca);
    sb = wb.step(cb);
  }
  EXPECT_GT(reference->engine().library().size(), 0U);
  EXPECT_EQ(becca::agent::to_bytes(*reference), becca::agent::to_bytes(*saved));
}

// --- Refusals ---------------------------------------------------------------------------

Bytes small_file() {
  auto agent = grid_agent(AgentConfig::learned(), true);
  Grid g;
  S s = g.state();
  for (int t = 0; t < 300; ++t) s = g.step(agent->step(s));
  return becca::agent::to_bytes(*agent, {{"k", {9}}});
}

std::string refusal(const Bytes& bytes) {
  try {
    becca::agent::from_bytes(bytes);
  } catch (const AgentFileError& e) {
    return e.what();
  }
  return "";
}

void fix_crc(Bytes& b) {
  const std::uint32_t crc = becca::crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

// Positions spread over the whole file, about `n` of them (the file is ~40 kB: every byte would
// take minutes under the sanitizers).
std::vector<std::size_t> positions(std::size_t size, std::size_t n) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < 64 && i < size; ++i) out.push_back(i);  // the header and the first fields
  for (std::size_t k = 0; k < n; ++k) out.push_back(64 + (size - 64) * k / n);
  return out;
}

TEST(AgentFile, TruncationsAreRefused) {
  const Bytes file = small_file();
  for (const std::size_t n : positions(file.size(), 300)) {
    const std::string message = refusal(Bytes(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(n)));
    EXPECT_NE(message.find("agent file: "), std::string::npos) << "a file cut at " << n << " bytes was not refused";
  }
}

TEST(AgentFile, ByteFlipsAreRefusedByTheChecksum) {
  const Bytes file = small_file();
  for (const std::size_t i : positions(file.size(), 400)) {
    Bytes b = file;
    b[i] ^= 0x5A;
    EXPECT_NE(refusal(b), "") << "a flip at " << i << " was not refused";
  }
}

// With the checksum fixed the parser and the checks behind it are reached: each flip is
// refused or loads an agent that steps (the property the fuzz target checks at random).
TEST(AgentFile, ByteFlipsBehindAValidChecksumLoadOnlyAgentsThatRun) {
  const Bytes file = small_file();
  int refused = 0, loaded = 0;
  for (const std::size_t i : positions(file.size() - 4, 600)) {
    if (i < becca::agent::kAgentFileHeaderSize) continue;
    for (const std::uint8_t mask : {std::uint8_t{0x01}, std::uint8_t{0x80}, std::uint8_t{0xFF}}) {
      Bytes b = file;
      b[i] ^= mask;
      fix_crc(b);
      try {
        auto agent = becca::agent::from_bytes(b);
        ++loaded;
        auto& a = *std::get<std::unique_ptr<Agent<W>>>(agent.agent);
        Grid g;
        S s = g.state();
        for (int t = 0; t < 30; ++t) s = g.step(a.step(s));
      } catch (const AgentFileError& e) {
        ++refused;
        EXPECT_EQ(std::string(e.what()).rfind("agent file: ", 0), 0U) << e.what();
      }
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(loaded, 0);  // (flips in a count's value, a weight, a seed: still a valid file)
}

Bytes header_with(std::uint32_t version) {
  Bytes b = small_file();
  for (int i = 0; i < 4; ++i) b[8 + i] = static_cast<std::uint8_t>(version >> (8 * i));
  fix_crc(b);
  return b;
}

TEST(AgentFile, VersionOneIsRefusedNamingItAndWhatToDo) {
  // Python's JSON agent file: magic, u32 version 1, u64 JSON length, u64 engine length, ...
  const std::string message = refusal(header_with(1));
  EXPECT_NE(message.find("version 1"), std::string::npos) << message;
  EXPECT_NE(message.find("save it again"), std::string::npos) << message;
}

TEST(AgentFile, AFutureVersionIsRefusedNamingIt) {
  const std::string message = refusal(header_with(3));
  EXPECT_NE(message.find("version 3"), std::string::npos) << message;
  EXPECT_NE(message.find("newer"), std::string::npos) << message;
}

TEST(AgentFile, ForeignFilesAreRefused) {
  becca::Engine<64> engine({}, 8);
  EXPECT_NE(refusal(becca::serialize(engine)).find("engine file"), std::string::npos);
  EXPECT_NE(refusal(Bytes(100, 0x41)).find("not a becca agent file"), std::string::npos);
  Bytes b = small_file();
  b[12] = 65;  // width 65
  fix_crc(b);
  EXPECT_NE(refusal(b).find("width"), std::string::npos);
  b = small_file();
  b.push_back(0);
  EXPECT_NE(refusal(b).find("truncated or damaged"), std::string::npos);
}

// Agent::restore's own checks (the file's reader passes what it read to them).
std::string restore_refusal(Agent<W>& agent, const becca::agent::AgentSaved<W>& saved) {
  try {
    agent.restore(saved);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(AgentFile, RestoreChecksNameTheField) {
  auto agent = grid_agent(AgentConfig::paper(), false);
  auto saved = agent->saved();
  saved.steps = ~std::uint64_t{0};
  EXPECT_NE(restore_refusal(*agent, saved).find("steps: above 2^62"), std::string::npos);
  saved = agent->saved();
  saved.engine.clear();
  EXPECT_NE(restore_refusal(*agent, saved).find("engine"), std::string::npos);
  saved = agent->saved();
  saved.subgoal = Goal<W>(cell(1, 1));
  saved.planner_caches.bound = false;
  auto hazard_only = std::make_unique<Agent<W>>(kGridBits, grid_command_mask(), std::nullopt,
                                                std::optional<Goal<W>>(Goal<W>(cell(2, 2))), 7, AgentConfig::paper());
  saved.engine = becca::serialize(hazard_only->engine());
  EXPECT_NE(restore_refusal(*hazard_only, saved).find("a sub-goal, but the agent has no goal"), std::string::npos);
}

// numpy's PCG64 takes an even increment (and so do PCG64::set_state and NativeAgent.rng_state):
// a file holding one loads and runs.
TEST(AgentFile, AnEvenPcg64IncrementIsKept) {
  auto agent = grid_agent(AgentConfig::paper(), false);
  auto saved = agent->saved();
  saved.rng.inc = 2;
  agent->restore(saved);
  EXPECT_TRUE(agent->saved().rng.inc == 2);
  auto loaded = reload(*agent);
  Grid g;
  S s = g.state();
  for (int t = 0; t < 50; ++t) s = g.step(loaded->step(s));
}

// A chain in progress follows its last sequence with chain_final_steps as steps_to_goal: it must
// be in 1..length - 1 of that sequence, or the next step would throw.
TEST(AgentFile, AChainInProgressNeedsItsFinalStepsInRange) {
  auto agent = grid_agent(AgentConfig::learned(), false);
  Grid g;
  S s = g.state();
  for (int t = 0; t < 400; ++t) s = g.step(agent->step(s));
  const auto ids = agent->engine().library().ids();
  ASSERT_FALSE(ids.empty());
  const std::uint64_t id = ids.front();
  const std::size_t length = agent->engine().library().sequence(id).size();
  auto saved = agent->saved();
  saved.planner.chain_rest = {id};
  saved.planner.chain_final_steps = 0;
  EXPECT_NE(restore_refusal(*agent, saved).find("chain_final_steps"), std::string::npos);
  saved.planner.chain_final_steps = length;
  EXPECT_NE(restore_refusal(*agent, saved).find("chain_final_steps"), std::string::npos);
  saved.planner.chain_final_steps = length - 1;
  EXPECT_EQ(restore_refusal(*agent, saved), "");
  for (int t = 0; t < 50; ++t) s = g.step(agent->step(s));  // runs
}

// Saved mid-chain (a sub-goal set, the last decision a follow_chain): continues exactly.
TEST(AgentFile, AnAgentSavedMidChainContinuesExactly) {
  auto reference = grid_agent(AgentConfig::learned(), false);
  Grid a;
  S sa = a.state();
  int t = 0;
  for (; t < 20000; ++t) {
    if (t > 0 && t % 450 == 0) reference->set_goal(corner(t / 450));
    sa = a.step(reference->step(sa));
    if (reference->last_decision() == becca::agent::DecisionKind::follow_chain &&
        !reference->saved().planner.chain_rest.empty())
      break;
  }
  ASSERT_LT(t, 20000) << "no chain in progress in 20,000 steps";
  ASSERT_TRUE(reference->saved().subgoal.has_value());
  auto saved = reload(*reference);
  Grid b = a;
  S sb = sa;
  for (int k = 0; k < 300; ++k) {
    const S ca = reference->step(sa), cb = saved->step(sb);
    ASSERT_EQ(ca, cb) << "commands differ " << k << " steps after the reload";
    ASSERT_EQ(reference->last_decision(), saved->last_decision());
    sa = a.step(ca);
    sb = b.step(cb);
  }
  EXPECT_EQ(becca::agent::to_bytes(*reference), becca::agent::to_bytes(*saved));
}

// chain_interval and chain_backoff are bounded (2^62), so next_search = step + chain_interval
// cannot overflow and a file saved with the largest interval loads.
TEST(AgentFile, TheLargestChainIntervalSavesAFileThatLoads) {
  AgentConfig config = AgentConfig::learned();
  config.planner.chain_interval = (std::uint64_t{1} << 62) + 1;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config.planner.chain_interval = 1;
  config.planner.chain_backoff = (std::uint64_t{1} << 62) + 1;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config.planner.chain_backoff = 16;
  config.planner.chain_interval = std::uint64_t{1} << 62;
  auto agent = grid_agent(config, false);
  Grid g;
  S s = g.state();
  for (int t = 0; t < 300; ++t) s = g.step(agent->step(s));
  EXPECT_GT(agent->saved().planner.next_search, std::uint64_t{1} << 62);  // a search set it past 2^62
  auto loaded = reload(*agent);
  for (int t = 0; t < 20; ++t) s = g.step(loaded->step(s));
}

// Restoring the state of an agent that never chose (unbound caches) on one that did drops the
// old binding and caches, so the two save the same file.
TEST(AgentFile, RestoringUnboundCachesOnASteppedAgentDropsItsCaches) {
  auto stepped = grid_agent(AgentConfig::learned(), false);
  Grid g;
  S s = g.state();
  for (int t = 0; t < 400; ++t) s = g.step(stepped->step(s));
  ASSERT_GT(stepped->planner().cached_sequences(), 0U);
  auto fresh = grid_agent(AgentConfig::learned(), false);
  stepped->restore(fresh->saved());
  EXPECT_EQ(stepped->planner().cached_sequences(), 0U);
  EXPECT_EQ(becca::agent::to_bytes(*stepped), becca::agent::to_bytes(*fresh));
}

// A refused restore changes nothing the file holds (the caches are checked before anything).
TEST(AgentFile, ARefusedRestoreLeavesTheAgentAsItWas) {
  auto agent = grid_agent(AgentConfig::learned(), false);
  auto other = grid_agent(AgentConfig::learned(), false);
  Grid g, h;
  S s = g.state(), r = h.state();
  for (int t = 0; t < 400; ++t) s = g.step(agent->step(s));
  for (int t = 0; t < 200; ++t) r = h.step(other->step(r));
  auto saved = other->saved();
  ASSERT_FALSE(saved.planner_caches.sequences.empty());
  saved.planner_caches.sequences.push_back(saved.planner_caches.sequences.front());  // cached twice
  const Bytes before = becca::agent::to_bytes(*agent);
  EXPECT_NE(restore_refusal(*agent, saved).find("cached twice"), std::string::npos);
  EXPECT_EQ(becca::agent::to_bytes(*agent), before);
}

// With a capacity, the Planner's cache limit never passes max(256, 2 x capacity).
TEST(AgentFile, ACacheLimitBeyondTwiceTheCapacityIsRefused) {
  auto agent = grid_agent(AgentConfig::learned(), false);  // capacity 50,000
  Grid g;
  S s = g.state();
  for (int t = 0; t < 300; ++t) s = g.step(agent->step(s));
  auto saved = agent->saved();
  ASSERT_TRUE(saved.planner_caches.bound);
  saved.planner_caches.cache_limit = 100001;
  EXPECT_NE(restore_refusal(*agent, saved).find("exceeds max(256, 2 x capacity) = 100000"), std::string::npos);
  saved.planner_caches.cache_limit = 100000;
  EXPECT_EQ(restore_refusal(*agent, saved), "");
}

// A decision rule's decision is checked as restore checks a saved one, so an agent with a rule
// cannot save a file it cannot load.
TEST(AgentFile, ADecisionRuleCannotMakeAnUnloadableFile) {
  auto agent = grid_agent(AgentConfig::paper(), false);
  agent->set_decision_rule([](const becca::Engine<W>&, const S&, const Goal<W>*, const std::vector<S>& commands,
                              becca::agent::PCG64&) {
    becca::agent::Decision<W> d;
    d.command = commands[1];
    d.kind = becca::agent::DecisionKind::explore_epsilon;
    d.action_index = commands.size();  // outside the action set
    return d;
  });
  Grid g;
  try {
    agent->step(g.state());
    ADD_FAILURE() << "a decision with an action index outside the action set was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("decision rule: returned a decision: action_index"), std::string::npos)
        << e.what();
  }
  reload(*agent);  // (what it holds still saves and loads)
}

// The coarse view's flag is held twice (the agent's and the goal replay's copy): they must agree.
TEST(AgentFile, TheTwoCopiesOfCoarseHeldMustAgree) {
  auto agent = grid_agent(AgentConfig::learned(), false);  // a coarse view and a goal replay
  auto saved = agent->saved();
  ASSERT_TRUE(saved.goal_replay.has_value());
  saved.goal_replay->coarse_held = !saved.coarse_held;
  EXPECT_NE(restore_refusal(*agent, saved).find("coarse_held differs"), std::string::npos);
}

// The engine's recording view must be the config's record_view (or none without one).
TEST(AgentFile, TheEnginesRecordingViewMustBeTheConfigs) {
  AgentConfig plain = AgentConfig::paper();
  plain.recording.enabled = true;
  AgentConfig viewed = plain;
  becca::agent::Bits view(kGridBits, false);
  for (std::size_t b = 4; b < kGridBits; ++b) view[b] = true;
  viewed.record_view = view;
  auto a = grid_agent(plain, false), b = grid_agent(viewed, false);
  ASSERT_NE(b->engine().recording_view(), nullptr);
  auto saved = a->saved();
  saved.engine = becca::serialize(b->engine());
  EXPECT_NE(restore_refusal(*a, saved).find("engine: a recording view, but the config has no record_view"),
            std::string::npos);
  saved = b->saved();
  saved.engine = becca::serialize(a->engine());
  EXPECT_NE(restore_refusal(*b, saved).find("engine: its recording view differs"), std::string::npos);
  EXPECT_EQ(restore_refusal(*b, b->saved()), "");
}

// --- Hostile counts: caps and the allocation budget ----------------------------------------

// A W = 1024 agent of 8 bits: each 1-byte row of the file is a 128-byte State in memory.
Bytes wide_file(std::size_t goal_masks, std::size_t hazard_masks) {
  constexpr std::size_t WW = 1024;
  State<WW> command;
  command.set(0);
  State<WW> bit7;
  bit7.set(7);
  std::optional<Goal<WW>> goal(Goal<WW>(std::vector<State<WW>>(goal_masks, bit7)));
  std::optional<Goal<WW>> hazard;
  if (hazard_masks > 0) hazard = Goal<WW>(std::vector<State<WW>>(hazard_masks, bit7 | command));
  Agent<WW> agent(8, command, std::move(goal), std::move(hazard), 1, AgentConfig::paper());
  return becca::agent::to_bytes(agent);
}

TEST(AgentFile, CountsAboveTheirCapsAreRefused) {
  const std::string what = refusal(wide_file(70000, 0));
  EXPECT_NE(what.find("goal: a count of 70000 (at most 65536)"), std::string::npos) << what;
}

TEST(AgentFile, AFileNeedingMoreMemoryThanItsBudgetIsRefused) {
  // 2 x 30,000 masks: a 60 kB file, 7.7 MB of States; the budget is 8 x 60 kB + 4 MiB = 4.7 MB.
  const Bytes bytes = wide_file(30000, 30000);
  ASSERT_LT(bytes.size(), 70000U);
  const std::string what = refusal(bytes);
  EXPECT_NE(what.find("allocation budget"), std::string::npos) << what;
  EXPECT_NE(what.find("hazard"), std::string::npos) << what;  // the goal fits (3.8 MB), the hazard does not
  EXPECT_EQ(refusal(wide_file(30000, 0)), "");
}

// --- Extras --------------------------------------------------------------------------------

// The encoding of extras (the file's last field): count, then key length, key, value length, value.
Bytes extras_field(const std::vector<std::pair<std::string, Bytes>>& entries) {
  Bytes out;
  const auto u64 = [&](std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  u64(entries.size());
  for (const auto& [key, value] : entries) {
    u64(key.size());
    out.insert(out.end(), key.begin(), key.end());
    u64(value.size());
    out.insert(out.end(), value.begin(), value.end());
  }
  return out;
}

// A file of `agent` whose extras field is `entries`, written as is (no check), header and CRC fixed.
Bytes with_extras(const Agent<W>& agent, const std::vector<std::pair<std::string, Bytes>>& entries) {
  Bytes b = becca::agent::to_bytes(agent);
  const std::size_t none = extras_field({}).size();
  b.resize(b.size() - 4 - none);
  const Bytes tail = extras_field(entries);
  b.insert(b.end(), tail.begin(), tail.end());
  const std::uint64_t body = b.size() - becca::agent::kAgentFileHeaderSize;
  for (int i = 0; i < 8; ++i) b[20 + i] = static_cast<std::uint8_t>(body >> (8 * i));
  b.resize(b.size() + 4);
  fix_crc(b);
  return b;
}

TEST(AgentFile, ExtrasAreKeptAndChecked) {
  auto agent = grid_agent(AgentConfig::paper(), false);
  const AgentFileExtras extras{{"callables", {'g', 'o', 'a', 'l'}}, {"planner", {}}};
  reload(*agent, extras);
  EXPECT_THROW(becca::agent::to_bytes(*agent, {{"", {1}}}), std::invalid_argument);
  EXPECT_THROW(becca::agent::to_bytes(*agent, {{std::string(300, 'k'), {1}}}), std::invalid_argument);
  EXPECT_THROW(becca::agent::to_bytes(*agent, {{"\xff", {1}}}), std::invalid_argument);
  EXPECT_THROW(becca::agent::to_bytes(*agent, {{"a\xc0\x80", {1}}}), std::invalid_argument);  // overlong
  EXPECT_NO_THROW(becca::agent::to_bytes(*agent, {{"gr\xc3\xbc\xc3\x9f" "e \xe2\x82\xac \xf0\x9f\x98\x80", {1}}}));
}

TEST(AgentFile, ExtrasBeyondTheLimitsAreRefusedOnRead) {
  auto agent = grid_agent(AgentConfig::paper(), false);
  EXPECT_EQ(refusal(with_extras(*agent, {{"a", {1}}, {"b", {}}})), "");  // (the helper writes a valid file)
  EXPECT_NE(refusal(with_extras(*agent, {{"a", {1}}, {"a", {2}}})).find("a key appears twice"), std::string::npos);
  EXPECT_NE(refusal(with_extras(*agent, {{"", {1}}})).find("a key of 0 bytes"), std::string::npos);
  EXPECT_NE(refusal(with_extras(*agent, {{std::string(257, 'k'), {1}}})).find("a key of 257 bytes"),
            std::string::npos);
  EXPECT_NE(refusal(with_extras(*agent, {{"\xff\xfe", {1}}})).find("not valid UTF-8"), std::string::npos);
  EXPECT_NE(refusal(with_extras(*agent, {{"\xed\xa0\x80", {1}}})).find("not valid UTF-8"), std::string::npos);
  std::vector<std::pair<std::string, Bytes>> many;
  for (int i = 0; i < 1025; ++i) many.emplace_back("k" + std::to_string(i), Bytes{});
  EXPECT_NE(refusal(with_extras(*agent, many)).find("1025 entries (at most 1024)"), std::string::npos);
  many.pop_back();
  EXPECT_EQ(refusal(with_extras(*agent, many)), "");
}

TEST(AgentFile, SaveAndLoadAPath) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("becca-agent-file-" + std::to_string(::getpid())))
                              .string();
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/agent.becca";
  auto agent = grid_agent(AgentConfig::learned(), false);
  Grid g;
  S s = g.state();
  for (int t = 0; t < 200; ++t) s = g.step(agent->step(s));
  becca::agent::save(*agent, path, {{"x", {1}}});
  AgentFileExtras extras;
  auto loaded = becca::agent::load_as<W>(path, &extras);
  EXPECT_EQ(extras.at("x"), Bytes{1});
  EXPECT_EQ(becca::agent::to_bytes(*loaded), becca::agent::to_bytes(*agent));
  EXPECT_THROW(becca::agent::load_as<256>(path), AgentFileError);
  // only the file is left beside it (the temporary one was renamed)
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(entries, 1);
  // a truncated file on disk is refused by its header before it is read
  {
    Bytes b = becca::agent::to_bytes(*agent);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fwrite(b.data(), 1, b.size() / 2, f);
    std::fclose(f);
  }
  EXPECT_THROW(becca::agent::load(path), AgentFileError);
  EXPECT_THROW(becca::agent::load(dir), becca::IoError);
  EXPECT_THROW(becca::agent::load(dir + "/missing"), becca::IoError);
  std::filesystem::remove_all(dir);
}

}  // namespace

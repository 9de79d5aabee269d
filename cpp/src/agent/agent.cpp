// The Agent (see agent.hpp; python/becca_cpp/agent.py's Agent.__init__, step, the goal
// setter, reset, carry_out and _observed_goal are the reference, statement for statement where
// the order matters).
#include "becca/agent/agent.hpp"

#include "becca/core/persistence.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace becca::agent {

namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

double from_bits(std::uint64_t bits) {
  double value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

}  // namespace

const std::vector<double>& numpy_discount_power_0_8() {
  // 0.8 ** (np.arange(17) - 1.0) printed with float.hex() by numpy 2.4.6 (AVX-512 machine); the
  // entries k = 3 and 9 are one unit in the last place below std::pow(0.8, k - 1.0).
  static const std::vector<double> table = {
      from_bits(0x3FF4000000000000ULL), from_bits(0x3FF0000000000000ULL), from_bits(0x3FE999999999999AULL),
      from_bits(0x3FE47AE147AE147BULL), from_bits(0x3FE0624DD2F1A9FDULL), from_bits(0x3FDA36E2EB1C432EULL),
      from_bits(0x3FD4F8B588E368F2ULL), from_bits(0x3FD0C6F7A0B5ED8FULL), from_bits(0x3FCAD7F29ABCAF4BULL),
      from_bits(0x3FC5798EE2308C3CULL), from_bits(0x3FC12E0BE826D697ULL), from_bits(0x3FBB7CDFD9D7BDBFULL),
      from_bits(0x3FB5FD7FE1796499ULL), from_bits(0x3FB19799812DEA14ULL), from_bits(0x3FAC25C268497687ULL),
      from_bits(0x3FA6849B86A12BA0ULL), from_bits(0x3FA203AF9EE7561AULL)};
  return table;
}

AgentConfig AgentConfig::paper() {
  AgentConfig c;  // every default: the paper's agent
  c.planner.discount_power = numpy_discount_power_0_8();
  return c;
}

AgentConfig AgentConfig::learned() {
  AgentConfig c;
  c.learned_context = LearnedContextConfig::learned();  // learned-projection.md, tails-on-success.md, loop-erasure.md
  c.engine.max_length = 16;                             // max-length-16.md
  c.planner.replan = true;                              // replanning.md
  c.engine.capacity = 50000;                            // capacity.md
  c.recording.enabled = true;                           // recording-and-chains.md
  c.recording.max_window = 5;
  c.planner.chains = true;
  c.planner.chain_cache = true;
  c.planner.chain_backoff = 16;
  c.planner.work_budget = 20000;                        // work-budget.md
  c.planner.exploration = ExplorationSchedule{0.3, 0.0, 2000.0};  // exploration-to-zero.md
  c.engine.weaken_factor = 0.1;                         // weaken-factor.md
  c.coarse_record_view = CoarseRecordViewConfig{};      // coarse-record-view.md
  c.goal_replay = GoalReplayConfig{};                   // goal-replay.md
  c.planner.discount_power = numpy_discount_power_0_8();
  return c;
}

AgentConfig AgentConfig::preset(const std::string& name) {
  if (name == "paper") return paper();
  if (name == "learned" || name == "default" || name == "auto") return learned();
  fail("preset: unknown name '" + name + "'; choose from paper, learned (default, auto)");
}

void AgentConfig::validate() const {
  try {
    engine.validate();
  } catch (const std::invalid_argument& e) {
    fail(std::string("AgentConfig.engine: ") + e.what());
  }
  try {
    recording.validate();
  } catch (const std::invalid_argument& e) {
    fail(std::string("AgentConfig.recording: ") + e.what());
  }
  planner.validate();
  if (!planner.discount_power.empty() &&
      (planner.discount_power[1] != 1.0 || planner.discount_power[2] != planner.discount))
    fail("Planner.discount_power: the table is not discount ** (k - 1) for discount = " +
         std::to_string(planner.discount) + " (entry 2 must equal the discount, entry 1 must be 1)");
  if (learned_context) learned_context->validate();
  if (learned_within && !learned_context) fail("learned_context['within']: given without learned_context");
  if (coarse_record_view) {
    coarse_record_view->validate();
    if (record_view) fail("coarse_record_view: pass either record_view or coarse_record_view, not both");
    if (!recording.enabled) fail("coarse_record_view: needs continual recording (recording.enabled)");
  }
  if (goal_replay) {
    goal_replay->validate();
    if (!recording.enabled) fail("goal_replay: needs continual recording (recording.enabled)");
  }
  if (record_view && !recording.enabled)
    fail("record_view: needs continual recording (recording.enabled; the view is for continual recording)");
}

template <std::size_t W>
State<W> Agent<W>::mask_of(const Bits& bits, const char* name) const {
  if (bits.size() != n_bits_)
    fail(std::string(name) + ": expected a mask of " + std::to_string(n_bits_) + " bits, got " +
         std::to_string(bits.size()));
  State<W> mask;
  for (std::size_t b = 0; b < n_bits_; ++b)
    if (bits[b]) mask.set(b);
  return mask;
}

template <std::size_t W>
Agent<W>::Agent(std::size_t n_bits, const State<W>& command_mask, Goal<W> goal, std::optional<std::uint64_t> seed,
                AgentConfig config)
    : Agent(n_bits, command_mask, std::optional<Goal<W>>(std::move(goal)), std::nullopt, seed, std::move(config)) {}

template <std::size_t W>
void Agent<W>::check_masks(const Goal<W>& goal, const char* what) const {
  for (const auto& mask : goal.masks())
    if (!fits_in<W>(mask, n_bits_))
      fail(std::string(what) + ": a mask has a bit set at or above n_bits = " + std::to_string(n_bits_));
}

template <std::size_t W>
Agent<W>::Agent(std::size_t n_bits, const State<W>& command_mask, std::optional<Goal<W>> goal,
                std::optional<Goal<W>> hazard, std::optional<std::uint64_t> seed, AgentConfig config)
    : config_(std::move(config)),
      n_bits_(n_bits),
      command_mask_(command_mask),
      seed_(seed),
      rng_(seed ? PCG64(*seed) : PCG64::from_fresh_entropy()),
      goal_(std::move(goal)),
      hazard_(std::move(hazard)) {
  if (n_bits < 1 || n_bits > W)
    fail("n_bits: expected 1.." + std::to_string(W) + " for this state width, got " + std::to_string(n_bits));
  if (!fits_in<W>(command_mask, n_bits))
    fail("command_mask: a bit is set at or above n_bits = " + std::to_string(n_bits));
  if (command_mask.none()) fail("command_mask: no bit set (the agent has no command to issue)");
  if (goal_) check_masks(*goal_, "goal");
  if (hazard_) check_masks(*hazard_, "hazard");
  if (!goal_ && !hazard_) fail("goal: none given and no hazard (an agent needs a goal, a hazard or both)");
  for (std::size_t b = 0; b < n_bits_; ++b)
    if (!command_mask_[b]) hazard_view_.set(b);
  config_.validate();

  // The action set (Python: as_commands / single_bit_commands).
  if (config_.commands.empty()) {
    commands_ = single_bit_commands<W>(command_mask_, n_bits_);
  } else {
    for (const auto& row : config_.commands) {
      const State<W> command = mask_of(row, "commands");
      if ((command & ~command_mask_).any()) fail("commands: a row has a bit set outside the command mask");
      commands_.push_back(command);
    }
  }

  // The state transforms, in Python's order of construction.
  if (config_.observation_mask) {
    const State<W> mask = mask_of(*config_.observation_mask, "observation_mask");
    if (mask.none()) fail("observation_mask: no bit set (every projected state would be empty)");
    observation_ = mask | command_mask_;
  }
  if (config_.learned_context) {
    std::optional<State<W>> within;
    if (config_.learned_within) {
      within = mask_of(*config_.learned_within, "learned_context['within']");
      if (within->none()) fail("learned_context['within']: no bit set (every projected state would be empty)");
    }
    statistics_.emplace(n_bits_);
    learned_.emplace(*config_.learned_context, n_bits_, command_mask_, within);
  }
  if (config_.coarse_record_view || config_.goal_replay) counts_.emplace(n_bits_);
  if (config_.coarse_record_view) coarse_.emplace(*config_.coarse_record_view, n_bits_, command_mask_);
  if (config_.goal_replay) replay_.emplace(*config_.goal_replay, n_bits_, command_mask_, !coarse_.has_value());
  if (config_.context_mask) {
    const State<W> mask = mask_of(*config_.context_mask, "context_mask");
    if (mask.none()) fail("context_mask: no bit set (every projected state would be empty)");
    context_.emplace(n_bits_, mask);
  }
  if (config_.record_view) {
    const State<W> view = mask_of(*config_.record_view, "record_view") & ~command_mask_;
    if (view.none())
      fail("record_view: no bit set outside the command bits (a recorded window's first element would be empty)");
    record_view_ = RecordingView<W>{view, view | command_mask_};
  }
  if (replay_ && record_view_) replay_->set_base_view(record_view_);

  planner_ = Planner<W>(config_.planner);
  engine_ = Engine<W>(config_.engine, n_bits_, config_.recording);
  if (record_view_) engine_.set_recording_view(record_view_->first, record_view_->rest);
}

template <std::size_t W>
std::optional<DecisionKind> Agent<W>::last_decision() const {
  if (rule_) return decision_ ? std::optional<DecisionKind>(decision_->kind) : std::nullopt;
  return planner_.state().last_decision;
}

template <std::size_t W>
void Agent<W>::set_decision_rule(DecisionRule rule) {
  std::lock_guard<std::mutex> lock(mutex_);
  rule_ = std::move(rule);
}

template <std::size_t W>
void Agent<W>::set_goal_callback(GoalCallback callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  goal_callback_ = std::move(callback);
}

template <std::size_t W>
void Agent<W>::set_goal(std::optional<Goal<W>> goal) {
  std::lock_guard<std::mutex> lock(mutex_);
  change_goal(std::move(goal));
}

template <std::size_t W>
void Agent<W>::set_hazard(std::optional<Goal<W>> hazard) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!hazard && !goal_) fail("hazard: the agent has no goal; an agent needs a goal, a hazard or both");
  if (hazard) check_masks(*hazard, "hazard");
  hazard_ = std::move(hazard);
}

template <std::size_t W>
void Agent<W>::change_goal(std::optional<Goal<W>> goal) {
  if (!goal && !hazard_) fail("goal: none given and no hazard (an agent needs a goal, a hazard or both)");
  if (goal) check_masks(*goal, "goal");
  const bool changed = !goal || !goal_ || goal->masks() != goal_->masks();
  std::optional<Goal<W>> old = std::move(goal_);
  goal_ = std::move(goal);
  if (!changed) return;
  if (engine_.following()) engine_.cancel();
  if (!rule_) planner_.drop_chain();
  // (no goal, or none before: the per-goal counts wait for a goal; the replay runs for a goal)
  if (learned_ && old && goal_) learned_->on_goal(*statistics_, old->masks(), goal_->masks());
  if (replay_ && goal_) replay_->on_goal(*counts_, goal_->masks(), engine_, coarse_ ? &*coarse_ : nullptr);
}

template <std::size_t W>
void Agent<W>::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  engine_.reset_history();
  if (replay_) replay_->reset();
  if (!rule_) planner_.reset();
  decision_.reset();
  last_event_.reset();
}

template <std::size_t W>
const State<W>& Agent<W>::carry_out(Engine<W>& engine, const Decision<W>& decision) {
  if (decision.cancel) engine.cancel();
  if (decision.starts_plan()) {
    if (!decision.plan || !decision.steps_to_goal)
      throw std::invalid_argument("carry_out: a decision that starts a plan needs its plan and steps_to_goal");
    engine.follow(*decision.plan, *decision.steps_to_goal);
  }
  return decision.command;
}

template <std::size_t W>
const Goal<W>& Agent<W>::observed_goal(const State<W>& state) {
  // The goal reached on the way to a junction: the segment is abandoned (neither reinforced nor
  // weakened) and the chain dropped, so the engine stores the history as usual.
  if (goal_->satisfied(state)) {  // (a sub-goal exists only with a goal)
    engine_.cancel();
    planner_.drop_chain();
    return *goal_;
  }
  return *planner_.subgoal();
}

template <std::size_t W>
State<W> Agent<W>::step(const State<W>& observed) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!fits_in<W>(observed, n_bits_)) fail("state: a bit is set at or above n_bits = " + std::to_string(n_bits_));
  if (goal_callback_) {
    std::optional<Goal<W>> goal = goal_callback_(observed);
    if (goal) change_goal(std::move(*goal));
  }
  const State<W> state = observation_ ? (observed & *observation_) : observed;
  if (learned_) learned_->before_observe(*statistics_, state);
  if (coarse_) coarse_->before_observe(*counts_, state, engine_, steps_);
  if (replay_) replay_->before_observe(*counts_, state);
  // The goal the engine judges this state against: the sub-goal on a chain segment.
  const bool on_segment = !rule_ && planner_.subgoal().has_value();
  const Goal<W>* observed_against = on_segment ? &observed_goal(state) : (goal_ ? &*goal_ : nullptr);
  const Event event = hazard_ ? engine_.observe(state, observed_against, Hazard<W>{*hazard_, hazard_view_})
                              : engine_.observe(state, *observed_against);
  last_event_ = event;
  if (replay_ && goal_) replay_->after_observe(state, goal_->masks());  // nothing unless the rule is scoped
  if (context_) projections_added_ += context_->after_observe(engine_, event);
  if (learned_) projections_added_ += learned_->after_observe(*statistics_, engine_, event);
  const Goal<W>* goal = goal_ ? &*goal_ : nullptr;
  Decision<W> decision = rule_     ? rule_(engine_, state, goal, commands_, rng_)
                         : hazard_ ? planner_.choose(engine_, state, goal, &*hazard_, commands_, RandomSource(rng_))
                                   : planner_.choose(engine_, state, *goal, commands_, RandomSource(rng_));
  if (rule_ && (decision.command & ~command_mask_).any())
    fail("decision rule: returned a command with bits outside the command mask");
  if (rule_) check_decision(decision, "decision rule: returned a decision");
  carry_out(engine_, decision);
  if (learned_ && learned_->narrowing() != nullptr) {
    // Only the start of a plan or a judgement of the followed one concerns the narrowing.
    const DecisionKind kind = decision.kind;
    if (kind == DecisionKind::follow || kind == DecisionKind::follow_chain || event == Event::success ||
        event == Event::failure) {
      std::optional<std::uint64_t> follow;
      if (kind == DecisionKind::follow) follow = decision.plan;
      learned_->after_decision(*statistics_, engine_, follow, kind == DecisionKind::follow_chain);
    }
  }
  ++steps_;
  decision_ = std::move(decision);
  return decision_->command;
}

template <std::size_t W>
void Agent<W>::check_decision(const Decision<W>& d, const std::string& where) const {
  if ((d.command & ~command_mask_).any()) fail(where + ": the command has a bit outside the command mask");
  if (d.plan && *d.plan > kMaxPlannerId) fail(where + ": a plan id above 2^63 - 1");
  if (d.steps_to_goal && (*d.steps_to_goal < 1 || *d.steps_to_goal > kMaxSequenceLength))
    fail(where + ": steps_to_goal outside 1.." + std::to_string(kMaxSequenceLength));
  if (d.chain.size() > config_.planner.max_hops) fail(where + ": a chain longer than max_hops");
  for (const std::uint64_t id : d.chain)
    if (id > kMaxPlannerId) fail(where + ": a chain id above 2^63 - 1");
  if (d.action_index && *d.action_index >= commands_.size())
    fail(where + ": action_index " + std::to_string(*d.action_index) + " outside the action set of " +
         std::to_string(commands_.size()) + " rows");
  if (d.subgoal) check_masks(*d.subgoal, (where + ": subgoal").c_str());
}

template <std::size_t W>
AgentSaved<W> Agent<W>::saved() const {
  std::lock_guard<std::mutex> lock(mutex_);
  AgentSaved<W> s;
  s.steps = steps_;
  s.projections_added = projections_added_;
  s.last_event = last_event_;
  s.decision = decision_;
  s.rng = rng_.state();
  s.planner = planner_.state();
  s.subgoal = planner_.subgoal();
  s.planner_caches = planner_.caches();
  if (statistics_) s.bit_statistics = statistics_->saved();
  if (learned_) s.learned_projection = learned_->saved();
  if (counts_) s.co_activation = counts_->saved();
  if (coarse_) s.coarse_held = coarse_->held();
  if (replay_) s.goal_replay = replay_->saved(s.coarse_held);
  s.engine = serialize<W>(engine_);
  s.goal = goal_;
  s.hazard = hazard_;
  return s;
}

template <std::size_t W>
void Agent<W>::restore(const AgentSaved<W>& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto part = [](bool has, bool saved, const char* name) {
    if (has != saved)
      fail(std::string(name) + ": the saved state " + (saved ? "has" : "lacks") + " this part, the agent " +
           (has ? "has" : "does not have") + " it");
  };
  part(statistics_.has_value(), s.bit_statistics.has_value(), "bit_statistics");
  part(learned_.has_value(), s.learned_projection.has_value(), "learned_projection");
  part(counts_.has_value(), s.co_activation.has_value(), "co_activation");
  part(replay_.has_value(), s.goal_replay.has_value(), "goal_replay");
  if (s.coarse_held && !coarse_) fail("coarse_held: set, but the agent has no coarse recording view");
  if (s.goal_replay && s.goal_replay->coarse_held != s.coarse_held)
    fail("goal_replay: its coarse_held differs from the agent's coarse_held (the file holds the flag twice)");
  if (s.steps > kMaxSavedAgentCounter) fail("steps: above 2^62");
  if (s.projections_added > kMaxSavedAgentCounter) fail("projections_added: above 2^62");
  // (Any PCG64 increment is accepted, an even one too: numpy's PCG64 and PCG64::set_state take it.)

  // The engine: its reader checks the file; it must be this agent's engine.
  Engine<W> engine;
  try {
    engine = deserialize_engine<W>(s.engine.data(), s.engine.size());
  } catch (const FormatError& e) {
    fail(std::string("engine: ") + e.what());
  }
  if (engine.n_bits() != n_bits_)
    fail("engine: n_bits = " + std::to_string(engine.n_bits()) + ", the agent's is " + std::to_string(n_bits_));
  if (engine.params() != config_.engine) fail("engine: its learning parameters differ from AgentConfig.engine");
  if (engine.recording_params() != config_.recording)
    fail("engine: its recording parameters differ from AgentConfig.recording");
  // Its recording view: the config's record_view, or none without one (the coarse view and the
  // goal replay set views of their own as they run: not checked then).
  if (!coarse_ && !replay_) {
    const RecordingView<W>* view = engine.recording_view();
    if (!record_view_ && view != nullptr)
      fail("engine: a recording view, but the config has no record_view, coarse_record_view or goal_replay");
    if (record_view_ && (view == nullptr || *view != *record_view_))
      fail("engine: its recording view differs from the config's record_view");
  }
  // The Planner's caches, against this engine, before anything is changed.
  planner_.check_caches(engine, s.planner_caches);
  // A chain in progress: its last sequence is followed with chain_final_steps as steps_to_goal,
  // which the engine requires in 1..length - 1 (of the library's sequence, or the cached copy).
  if (!s.planner.chain_rest.empty()) {
    const std::size_t final_steps = s.planner.chain_final_steps;
    if (final_steps < 1) fail("planner state: 'chain_final_steps' must be at least 1 with a chain in progress");
    const std::uint64_t last = s.planner.chain_rest.back();
    std::optional<std::size_t> length;
    if (engine.library().contains(last)) length = engine.library().sequence(last).size();
    for (const auto& [id, sequence] : s.planner_caches.sequences)
      if (id == last) length = sequence.size();
    if (length && final_steps > *length - 1)
      fail("planner state: 'chain_final_steps' = " + std::to_string(final_steps) + " exceeds the length - 1 = " +
           std::to_string(*length - 1) + " of the chain's last sequence " + std::to_string(last));
  }

  // The last decision.
  if (s.decision) check_decision(*s.decision, "decision");
  // The Planner: a sub-goal is judged in the goal's place, so it needs a goal.
  if (s.subgoal) {
    if (!goal_) fail("planner: a sub-goal, but the agent has no goal");
    if (rule_) fail("planner: a sub-goal, but the agent uses a decision rule");
    check_masks(*s.subgoal, "planner: subgoal");
  }
  planner_.set_state(s.planner, s.subgoal);

  // The parts (each restore checks its state).
  if (statistics_) statistics_->restore(*s.bit_statistics);
  if (learned_) learned_->restore(*s.learned_projection);
  if (counts_) counts_->restore(*s.co_activation);
  if (replay_) replay_->restore(*s.goal_replay, coarse_.has_value());
  if (coarse_) coarse_->set_held(s.coarse_held);

  engine_ = std::move(engine);
  planner_.restore_caches(engine_, commands_, s.planner_caches);
  rng_.set_state(s.rng);
  steps_ = s.steps;
  projections_added_ = s.projections_added;
  last_event_ = s.last_event;
  decision_ = s.decision;
}

template <std::size_t W>
void Agent<W>::restore(std::optional<Goal<W>> goal, std::optional<Goal<W>> hazard, std::uint64_t steps,
                       std::uint64_t projections_added, std::optional<Event> last_event) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!goal && !hazard) fail("goal: none given and no hazard (an agent needs a goal, a hazard or both)");
  if (goal) check_masks(*goal, "goal");
  if (hazard) check_masks(*hazard, "hazard");
  goal_ = std::move(goal);
  hazard_ = std::move(hazard);
  steps_ = steps;
  projections_added_ = projections_added;
  last_event_ = last_event;
}

template <std::size_t W>
void Agent<W>::set_engine(Engine<W> engine) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (engine.n_bits() != n_bits_)
    fail("engine: has " + std::to_string(engine.n_bits()) + " bits per state, the agent " + std::to_string(n_bits_));
  // (an agent file holds the config beside the engine, and its reader refuses the two differing)
  if (engine.params() != config_.engine) fail("engine: its learning parameters differ from AgentConfig.engine");
  if (engine.recording_params() != config_.recording)
    fail("engine: its recording parameters differ from AgentConfig.recording");
  engine_ = std::move(engine);
  planner_.bind(engine_, commands_);
}

template <std::size_t W>
void Agent<W>::set_commands(std::vector<State<W>> commands) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (commands.empty()) fail("commands: expected at least one command");
  for (const auto& command : commands)
    if ((command & ~command_mask_).any()) fail("commands: a row has a bit set outside the command mask");
  // The config holds the action set in effect, so that an agent file keeps it (agent_file.hpp).
  config_.commands.clear();
  for (const auto& command : commands) {
    Bits row(n_bits_);
    for (std::size_t b = 0; b < n_bits_; ++b) row[b] = command[b];
    config_.commands.push_back(std::move(row));
  }
  commands_ = std::move(commands);
}

template class Agent<64>;
template class Agent<256>;
template class Agent<1024>;

}  // namespace becca::agent

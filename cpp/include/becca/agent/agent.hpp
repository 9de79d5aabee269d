// The Agent (paper, Fig. 1 and II-A): sets the goal, runs the S-Learning Engine and the
// Planner, and carries the Planner's decisions out. A port of python/becca_cpp/agent.py's
// Agent with its built-in Planner (issue 34), step for step: the same calls to the Engine and
// to the state transforms, in the same order, and the same draws from the same stream (numpy's
// default_rng(seed): PCG64(SeedSequence(seed)), random.hpp). For the same seed and the same
// states, Agent<W>::step returns the commands the Python Agent returns
// (tests/python/agent/test_native_agent.py runs the two side by side).
//
// With a hazard (set_hazard; beyond the paper), step 4 observes with it and step 6 chooses
// with it; the goal may then be none (the task is to avoid the hazard).
//
// One step (step()), in this fixed order (docs/agent.md, "One iteration"):
//   1. the goal callback, if one is set (a non-empty result becomes the goal: set_goal);
//   2. the observation mask (state & (mask | command bits));
//   3. the counts: the learned projection's bit counts, the coarse recording view's bit-pair
//      counts (at steps first_update x 2^k it sets the engine's recording view), the goal
//      replay keeps the state;
//   4. engine.observe against the goal, or against the Planner's sub-goal on a chain segment
//      (if the goal itself is reached on the way to the junction, the segment is cancelled and
//      the chain dropped, and the state is judged against the goal);
//   5. the goal replay notes a reached goal (scoped); the context projection's tails, then the
//      learned projection's (projections_added counts them);
//   6. the Planner decides (Planner<W>::choose, drawing from the Agent's PCG64);
//   7. carry_out: cancel the followed plan if the decision says so, follow the plan it starts;
//   8. the narrowing (learned_context's narrow_after) learns from the judged plan and notes the
//      plan started, when the decision starts one or the engine judged one.
//
// The presets are AgentConfig::paper() (the paper's agent) and AgentConfig::learned() (the
// default agent, Python's PRESETS["learned"]); each parameter has its default once, here and
// in the configs of the parts (planner.hpp, learned_projection.hpp, coarse_record_view.hpp,
// goal_replay.hpp, the Engine's LearningParams / RecordingParams).
//
// Threads: one mutex per Agent. step, set_goal, reset and the decision-rule hooks take it; the
// accessors returning references (engine(), planner(), ...) do not: read them between steps.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "becca/agent/coarse_record_view.hpp"
#include "becca/agent/context_projection.hpp"
#include "becca/agent/decision.hpp"
#include "becca/agent/goal_replay.hpp"
#include "becca/agent/learned_projection.hpp"
#include "becca/agent/planner.hpp"
#include "becca/agent/random.hpp"
#include "becca/core/bit_statistics.hpp"
#include "becca/core/co_activation.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/goal.hpp"
#include "becca/core/state.hpp"

namespace becca::agent {

// A mask of n_bits bits, independent of the state width (bit i = element i).
using Bits = std::vector<bool>;

// NumPy's discount table for discount 0.8, 0.8 ** (arange(17) - 1.0), as numpy 2.4.6 computes
// it on the machine the project's numbers come from (x86-64 with AVX-512: numpy's SIMD power,
// whose results at k = 3 and 9 are one unit in the last place below the correctly rounded
// ones that std::pow gives). The Python Planner weighs plans with NumPy's table, so the presets
// carry this one: with it the C++ Agent decides as the Python Agent does on such a machine.
// On a machine where numpy computes the correctly rounded table (no AVX-512), Python's own
// table is std::pow's; give PlannerConfig::discount_power = {} (std::pow) there.
const std::vector<double>& numpy_discount_power_0_8();

// The Agent's parameters: the Engine's, the Planner's, the state transforms' rules and the
// action set. Python: Agent's keywords (engine / planner groups, learned_context,
// coarse_record_view, goal_replay, context_mask, record_view, observation_mask, commands).
struct AgentConfig {
  // The Engine's learning rule (max_length, initial_weight, reinforce_amount, weaken_factor,
  // drop_threshold, capacity; defaults and sources in sequence_library.hpp).
  LearningParams engine{};
  // Continual recording (Python's record, recurrence_threshold, candidate_capacity,
  // forget_after, max_window; recorder.hpp). Off by default (the paper's agent).
  RecordingParams recording{};
  // The Planner's rule (planner.hpp).
  PlannerConfig planner{};
  // The learned projection (none: off) and its optional prior `learned_within` (the bits a
  // context may keep; needs learned_context and a bit outside the command bits).
  std::optional<LearnedContextConfig> learned_context;
  std::optional<Bits> learned_within;
  // The coarse recording view (needs recording.enabled; not with record_view).
  std::optional<CoarseRecordViewConfig> coarse_record_view;
  // The goal-group replay (needs recording.enabled).
  std::optional<GoalReplayConfig> goal_replay;
  // Context projection's mask (a bit set), the recording view (a bit outside the command bits;
  // needs recording.enabled) and the observation mask (a bit set): none = off.
  std::optional<Bits> context_mask;
  std::optional<Bits> record_view;
  std::optional<Bits> observation_mask;
  // The action set for exploration, rows of n_bits with only command bits set; empty: the no-op
  // and each command bit in ascending order (single_bit_commands).
  std::vector<Bits> commands;

  // The paper's agent (Python's PRESETS["paper"]: every default): whole states, goal-triggered
  // storage only, direct plans only, no capacity.
  static AgentConfig paper();
  // The default agent (Python's PRESETS["learned"], Agent.for_world's default): the learned
  // projection, max_length 16, re-planning, capacity 50,000, continual recording with windows
  // of at most 5, chains with the chain cache, back-off 16 and work budget 20,000, exploration
  // 0.3 -> 0 (half-life 2000), weaken_factor 0.1, the coarse recording view and the goal replay
  // (docs/agent.md, "The default agent"; each choice: docs/lab/decisions/).
  static AgentConfig learned();
  // A preset by name: "paper", "learned" (also "default" and "auto", its other names).
  // std::invalid_argument naming the preset otherwise.
  static AgentConfig preset(const std::string& name);

  // std::invalid_argument naming the parameter ("AgentConfig.engine: max_length ...",
  // "Planner.discount: ...", "learned_context['min_lift']: ...", "coarse_record_view: needs
  // continual recording ...") unless valid. The masks' sizes are checked by the Agent, which
  // knows n_bits.
  void validate() const;
};

// The default action set: the no-op, then one row per command bit in ascending order.
template <std::size_t W>
std::vector<State<W>> single_bit_commands(const State<W>& command_mask, std::size_t n_bits) {
  std::vector<State<W>> commands(1);
  for (std::size_t b = 0; b < n_bits; ++b)
    if (command_mask[b]) {
      State<W> row;
      row.set(b);
      commands.push_back(row);
    }
  return commands;
}

// What an Agent has changed since it was made (its constructor's arguments aside): the state
// an agent file holds (agent_file.hpp) beside the constructor's arguments. Agent::saved()
// fills it; Agent::restore() checks and restores it on an agent made with the same arguments.
// Each part's state is present exactly when the agent has the part.
template <std::size_t W>
struct AgentSaved {
  std::uint64_t steps = 0;
  std::uint64_t projections_added = 0;
  std::optional<Event> last_event;
  std::optional<Decision<W>> decision;  // the last decision in full
  PCG64State rng;
  PlannerState planner;
  std::optional<Goal<W>> subgoal;  // the Planner's, on a chain segment
  PlannerCaches<W> planner_caches;
  std::optional<BitStatisticsState> bit_statistics;        // with learned_context
  std::optional<LearnedProjectionState> learned_projection;  // with learned_context
  std::optional<CoActivationState> co_activation;          // with coarse_record_view or goal_replay
  std::optional<GoalReplayState> goal_replay;              // with goal_replay
  bool coarse_held = false;                                // the coarse view's flag (with coarse_record_view)
  std::vector<std::uint8_t> engine;                        // the engine file (persistence.hpp)
  // The goal and the hazard when saved() was taken (so a file is one snapshot); restore does not
  // read them (the Agent's constructor is given them).
  std::optional<Goal<W>> goal;
  std::optional<Goal<W>> hazard;
};

// Bound of the counters of a saved agent (steps, projections_added): 2^62.
inline constexpr std::uint64_t kMaxSavedAgentCounter = std::uint64_t{1} << 62;

template <std::size_t W>
class Agent {
 public:
  static constexpr std::size_t width = W;
  // A decision rule in place of the built-in Planner's choose (an extension point: a Planner
  // not written in C++). Called as choose is; the Agent carries its decision out. The built-in
  // Planner's chain state is then not used (no sub-goal): engine.observe judges against the goal.
  // `goal` is null when the agent has no goal (a hazard alone, see set_hazard).
  using DecisionRule = std::function<Decision<W>(const Engine<W>&, const State<W>&, const Goal<W>*,
                                                 const std::vector<State<W>>&, PCG64&)>;
  // Called at the start of each step with the state; a goal it returns becomes the goal.
  using GoalCallback = std::function<std::optional<Goal<W>>(const State<W>&)>;

  // n_bits in 1..W; command_mask within n_bits with a bit set; goal of any masks within n_bits;
  // seed: numpy's default_rng(seed) stream (none: fresh entropy from the operating system).
  // std::invalid_argument naming the parameter for anything invalid.
  Agent(std::size_t n_bits, const State<W>& command_mask, Goal<W> goal, std::optional<std::uint64_t> seed,
        AgentConfig config = AgentConfig::learned());
  // The same with an optional goal and an optional hazard, the states to avoid (beyond the
  // paper; docs/algorithm.md, "Hazards"; Python's Agent(goal=..., hazard=...)). An agent needs a
  // goal, a hazard or both: std::invalid_argument ("goal: ...") if both are none, or a hazard
  // mask with a bit at or above n_bits ("hazard: ...").
  Agent(std::size_t n_bits, const State<W>& command_mask, std::optional<Goal<W>> goal,
        std::optional<Goal<W>> hazard, std::optional<std::uint64_t> seed, AgentConfig config = AgentConfig::learned());

  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;

  // One BECCA step: observe `state` (n_bits; its command bits hold the command that produced
  // it), learn, plan; returns the command to issue (only command bits set).
  State<W> step(const State<W>& state);

  // The goal; none when the agent has only a hazard.
  const std::optional<Goal<W>>& goal() const { return goal_; }
  // A goal whose masks differ from the current goal's (in order), or a change between a goal
  // and none, cancels the plan being followed and drops the Planner's chain; when both the old
  // and the new goal exist it switches the learned projection's per-goal counts, and when the
  // new one exists the goal replay runs (Python's goal setter, statement for statement).
  // std::invalid_argument for a goal with a bit at or above n_bits, or for none when the agent
  // has no hazard.
  void set_goal(std::optional<Goal<W>> goal);
  void set_goal(Goal<W> goal) { set_goal(std::optional<Goal<W>>(std::move(goal))); }

  // The hazard (none: the agent without hazards, bit for bit). When set, a state that satisfies
  // it (and not the goal) is observed with Engine::observe(state, goal, Hazard{hazard, every
  // bit but the command bits}), and the Planner chooses with it (Planner::choose's hazard).
  // Changing it cancels nothing. std::invalid_argument for a mask with a bit at or above
  // n_bits, or for none when the agent has no goal.
  const std::optional<Goal<W>>& hazard() const { return hazard_; }
  void set_hazard(std::optional<Goal<W>> hazard);

  // A new episode: forget the engine's history and expectation (the library stays), mark the
  // goal replay's episode start, forget the Planner's last decision and chain.
  void reset();

  // Carry a decision out on `engine`: cancel, then follow the plan it starts. Returns its command.
  static const State<W>& carry_out(Engine<W>& engine, const Decision<W>& decision);

  void set_decision_rule(DecisionRule rule);
  void set_goal_callback(GoalCallback callback);

  std::size_t n_bits() const { return n_bits_; }
  const State<W>& command_mask() const { return command_mask_; }
  const AgentConfig& config() const { return config_; }
  const std::vector<State<W>>& commands() const { return commands_; }
  Engine<W>& engine() { return engine_; }
  const Engine<W>& engine() const { return engine_; }
  const Planner<W>& planner() const { return planner_; }
  PCG64& rng() { return rng_; }
  const PCG64& rng() const { return rng_; }
  std::optional<std::uint64_t> seed() const { return seed_; }
  std::uint64_t steps() const { return steps_; }
  std::optional<Event> last_event() const { return last_event_; }
  // The last decision's kind (the Planner's, or the decision rule's), none before the first
  // step and after reset.
  std::optional<DecisionKind> last_decision() const;
  // The last decision in full (none before the first step).
  const std::optional<Decision<W>>& decision() const { return decision_; }
  std::uint64_t projections_added() const { return projections_added_; }
  const BitStatistics<W>* bit_statistics() const { return statistics_ ? &*statistics_ : nullptr; }
  const CoActivation<W>* co_activation() const { return counts_ ? &*counts_ : nullptr; }
  const LearnedProjection<W>* learned_projection() const { return learned_ ? &*learned_ : nullptr; }
  const CoarseRecordingView<W>* coarse_record_view() const { return coarse_ ? &*coarse_ : nullptr; }
  const GoalReplay<W>* goal_replay() const { return replay_ ? &*replay_ : nullptr; }

  // Everything the agent has changed since it was made (AgentSaved), between steps (takes the
  // lock).
  AgentSaved<W> saved() const;
  // Restores saved() on an agent made with the same constructor arguments (agent_file.hpp's
  // load does this). A saved state is hostile input: everything is checked (the engine file by
  // its reader; its n_bits and parameters must be the config's; counters <= 2^62; a PCG64
  // increment that is odd; the decision's command within the command bits and its indices
  // within the action set; a sub-goal only with a goal; the parts' states by their restore();
  // the Planner's by set_state and restore_caches). std::invalid_argument naming the field;
  // after an error the agent is half restored and must be discarded.
  void restore(const AgentSaved<W>& saved);

  // For restoring a saved agent (Python's bc.Agent.set_state and from_bytes; call them between
  // steps). The parts, writable (none: the part is off). restore() puts back the goal, the
  // hazard and the counters as they were saved, without a goal change's effects (nothing is
  // cancelled, the chain and the counts stay); std::invalid_argument ("goal: ...", "hazard:
  // ...") for a mask with a bit at or above n_bits or for neither a goal nor a hazard.
  // set_engine() replaces the engine (one read from a file, of this agent's n_bits and of the
  // config's learning and recording parameters, else std::invalid_argument "engine: ...") and
  // restarts the Planner's caches for it.
  Planner<W>& mutable_planner() { return planner_; }
  BitStatistics<W>* mutable_bit_statistics() { return statistics_ ? &*statistics_ : nullptr; }
  CoActivation<W>* mutable_co_activation() { return counts_ ? &*counts_ : nullptr; }
  LearnedProjection<W>* mutable_learned_projection() { return learned_ ? &*learned_ : nullptr; }
  CoarseRecordingView<W>* mutable_coarse_record_view() { return coarse_ ? &*coarse_ : nullptr; }
  GoalReplay<W>* mutable_goal_replay() { return replay_ ? &*replay_ : nullptr; }
  void restore(std::optional<Goal<W>> goal, std::optional<Goal<W>> hazard, std::uint64_t steps,
               std::uint64_t projections_added, std::optional<Event> last_event);
  void set_engine(Engine<W> engine);
  // Replace the action set (>= 1 row, only command bits set; std::invalid_argument "commands: ...").
  void set_commands(std::vector<State<W>> commands);

 private:
  State<W> mask_of(const Bits& bits, const char* name) const;
  Engine<W> make_engine() const;
  void change_goal(std::optional<Goal<W>> goal);
  void check_masks(const Goal<W>& goal, const char* what) const;
  // A decision as restore takes it (`where` begins each message): a decision rule's, in step, so
  // that what an agent saves it can load.
  void check_decision(const Decision<W>& d, const std::string& where) const;
  const Goal<W>& observed_goal(const State<W>& state);

  AgentConfig config_;
  std::size_t n_bits_;
  State<W> command_mask_;
  std::vector<State<W>> commands_;
  std::optional<State<W>> observation_;
  std::optional<RecordingView<W>> record_view_;
  std::optional<BitStatistics<W>> statistics_;
  std::optional<LearnedProjection<W>> learned_;
  std::optional<CoActivation<W>> counts_;  // the coarse view's, shared with the goal replay
  std::optional<CoarseRecordingView<W>> coarse_;
  std::optional<GoalReplay<W>> replay_;
  std::optional<ContextProjection<W>> context_;
  Engine<W> engine_;
  Planner<W> planner_;
  std::optional<std::uint64_t> seed_;
  PCG64 rng_;
  std::optional<Goal<W>> goal_;
  std::optional<Goal<W>> hazard_;
  State<W> hazard_view_;  // a hazard tail's first element keeps these bits: all but the command bits
  std::optional<Event> last_event_;
  std::optional<Decision<W>> decision_;
  std::uint64_t steps_ = 0;
  std::uint64_t projections_added_ = 0;
  DecisionRule rule_;
  GoalCallback goal_callback_;
  mutable std::mutex mutex_;
};

extern template class Agent<64>;
extern template class Agent<256>;
extern template class Agent<1024>;

}  // namespace becca::agent

// The Planner (paper, Fig. 1 and II-A): decides which command to issue at each step, by
// querying the Engine for plans from the current state, or by exploring (motor babbling).
// A port of python/becca_cpp/planner.py's built-in rule (docs/agent.md, "The Planner"), bit for
// bit: the same Engine queries in the same order, the same arithmetic (the Engine's
// plan_choice, which reproduces the Python Planner's NumPy weighing), and the same draws from
// the random stream (numpy's Generator.random(): one for the exploration coin when the
// schedule is > 0, one for an exploratory command).
//
// The rule, once per step, after the Engine has observed the state (choose()):
//  1. Keep following the plan the Engine follows (its next command), unless re-planning
//     (`replan`) finds a plan from here that reaches the goal in fewer steps than it still
//     needs; a plan evicted from the library is cancelled instead.
//  2. At the end of a chain segment: a junction reached keeps the rest of the chain; else the
//     chain is dropped.
//  3. Weigh every sequence that starts with the current state (Engine::plan_choice). None:
//     explore ("explore_unfamiliar"). No command scoring above min_score: a chain (`chains`)
//     or explore ("explore_no_plan"). Else, with probability exploration(step), explore
//     ("explore_epsilon"); otherwise follow the best command's best plan ("follow").
//  4. Chains: the rest of the chain being followed if it still applies, else a chain search
//     (with the state cache, the back-off and the interval that bound its cost); the same
//     exploration coin; then follow the chain's next sequence with the next junction as the
//     sub-goal ("follow_chain").
// The Planner only reads the Engine: the Agent carries the decision out (follow / cancel).
//
// Caches (bit-for-bit relevant): the Planner keeps a copy of each sequence it looked at
// (followed, or part of a chain) until the cache is swept, as the Python Planner does; a
// followed plan that was cached is continued even if the library has meanwhile evicted it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "becca/agent/decision.hpp"
#include "becca/agent/exploration_schedule.hpp"
#include "becca/core/chain_search.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/goal.hpp"
#include "becca/core/plan_choice.hpp"
#include "becca/core/state.hpp"

namespace becca::agent {

// The Planner's parameters (Python: bc.Planner's constructor; docs/agent.md, "The Planner").
struct PlannerConfig {
  // Probability of exploring although a good plan exists, per decision (a schedule of the
  // decision count). Default start 0.3, end 0.05, half_life 2000 (exploration_schedule.hpp).
  ExplorationSchedule exploration{};
  // In (0, 1]. Value kept per extra step to the goal: a plan reaching the goal in k steps is
  // worth weight * discount^(k - 1). 0.8: a 4-step plan reinforced once beats a 1-step plan
  // seen once (0.5 and 0.95 measured the same on the corridor and the arm; docs/agent.md).
  double discount = 0.8;
  // Finite, >= 0. A sequence predicting no goal counts -failure_weight * weight against its
  // command. 1.0: one recorded failure outweighs the plan it disproved (paper, II-B).
  double failure_weight = 1.0;
  // The weighing's table, discount^(k - 1) for k = 0..kMaxSequenceLength. Empty (the default):
  // std::pow(discount, k - 1.0), the C library's pow, as Python's float ** computes it. Python's
  // bc.Planner gives NumPy's table instead (discount ** (arange(17) - 1.0)), which NumPy may
  // compute with SIMD code that differs from pow in the last bit (on AVX-512 machines, at
  // k = 3 and 9 for 0.8): so the C++ rule decides exactly as the Python rule did. Else 17
  // finite entries.
  std::vector<double> discount_power;
  // Not NaN. A command's net score must exceed it for its plan to be followed (0: more
  // evidence for than against).
  double min_score = 0.0;
  // Look for chained plans when no direct plan is good enough (beyond the paper; off keeps
  // the paper's Planner; the "best" and "learned" presets turn it on).
  bool chains = false;
  // The Engine's chain limits (ChainLimits, its defaults): hops >= 1, node_budget >= 1,
  // max_chains >= 1, work_budget >= 0 (0 = no bound).
  std::size_t max_hops = 3;
  std::size_t node_budget = 2000;
  std::size_t max_chains = 8;
  std::size_t work_budget = 0;
  // Closed-loop planning: while a direct plan is followed, switch to a shorter one from here.
  bool replan = false;
  // Skip the chain search in a state where it found nothing until the library's size changes.
  bool chain_cache = false;
  // 0..2^62, 0 = off. After the n-th empty chain search in a row, skip the next
  // min(2^(n-1), chain_backoff) occasions to search.
  std::uint64_t chain_backoff = 0;
  // 0..2^62, 0 = off. At most one chain search per chain_interval steps.
  std::uint64_t chain_interval = 0;
  // Finite, >= 0. With a hazard (choose's hazard argument; beyond the paper, docs/algorithm.md
  // "Hazards"), a command's score is lowered by hazard_weight * its known danger. 1.0: a
  // sequence reaching the hazard in k steps counts as much against its command as one reaching
  // the goal in k steps counts for it. Unused without a hazard.
  double hazard_weight = 1.0;
  // With a hazard: whether an exploration with a goal also draws among the least dangerous
  // commands (true) or uniformly, as without a hazard (false); with no goal it always does.
  bool hazard_explore_with_goal = true;
  // 0..kMaxSequenceLength, 0 = no limit (the rule as first fixed). With a hazard and a goal,
  // the danger an exploration draws by counts only the matching sequences that reach the
  // hazard within this many steps (1: the commands whose known continuation reaches it at the
  // next step); the plans' scores still pay the full danger, and with no goal it is unused.
  std::size_t hazard_goal_explore_horizon = 0;

  // std::invalid_argument naming the parameter ("Planner.discount: ...") unless valid.
  void validate() const;
  ChainLimits limits() const { return ChainLimits{max_hops, node_budget, max_chains, work_budget}; }
};

// What the Planner has changed since it was made, bar the sub-goal (a Goal of the state width)
// and the caches: Python's Planner.get_state fields. Bounds checked by Planner::set_state.
struct PlannerState {
  std::uint64_t steps = 0;                     // decisions made (the schedule's clock)
  std::optional<DecisionKind> last_decision;   // none before the first step and after reset
  std::optional<std::uint64_t> last_plan_id;   // plan started or continued by the last decision
  std::vector<std::uint64_t> chain_rest;       // chain ids still to come after the segment
  std::size_t chain_final_steps = 0;           // the chain's last sequence's steps to the goal
  std::uint64_t chains_started = 0;
  std::uint64_t junctions_reached = 0;
  std::uint64_t follow_steps = 0;              // steps_to_goal of the direct plan followed
  std::uint64_t replans = 0;
  std::uint64_t empty_searches = 0;            // chain searches in a row that found nothing
  std::uint64_t skip_searches = 0;             // occasions to search still to skip (back-off)
  std::uint64_t next_search = 0;               // no chain search before this step (interval)
};

// Bounds of a saved state (Python's set_state): counters at most 2^62, ids at most 2^63 - 1.
inline constexpr std::uint64_t kMaxPlannerCounter = std::uint64_t{1} << 62;
inline constexpr std::uint64_t kMaxPlannerId = (std::uint64_t{1} << 63) - 1;

// The Planner's caches (planner.hpp's file comment): the copies of the sequences it looked at,
// the size that triggers their sweep, and the states where a chain search found nothing (with
// the library's size then). Saved in an agent file so a loaded agent continues exactly: a
// followed plan that the library has evicted is continued from its copy, and the sweeps and
// skipped searches happen at the same steps. `bound`: the Planner has chosen at least once (its
// caches belong to the Agent's engine and action set); unbound caches are empty.
template <std::size_t W>
struct PlannerCaches {
  bool bound = false;
  std::vector<std::pair<std::uint64_t, std::vector<State<W>>>> sequences;  // by id, ascending
  std::size_t cache_limit = 256;
  std::vector<std::pair<State<W>, std::size_t>> no_chain;  // state -> library size at the empty search
};

// A source of doubles in [0, 1) with a random() method (PCG64, or the binding's numpy
// generator), passed by reference without a copy.
class RandomSource {
 public:
  template <class G>
  RandomSource(G& generator)  // NOLINT(google-explicit-constructor): any generator converts
      : self_(&generator), draw_([](void* self) { return static_cast<G*>(self)->random(); }) {}
  RandomSource(void* self, double (*draw)(void*)) : self_(self), draw_(draw) {}
  double random() { return draw_(self_); }

 private:
  void* self_;
  double (*draw_)(void*);
};

template <std::size_t W>
class Planner {
 public:
  // std::invalid_argument naming the parameter for a bad config.
  explicit Planner(PlannerConfig config = {});

  const PlannerConfig& config() const { return config_; }
  // Replace the schedule (validated; the clock is kept).
  void set_exploration(const ExplorationSchedule& schedule);

  // The decision for now. `engine` has observed `state`; `goal` is the Agent's goal;
  // `commands` is the action set (>= 1 row; the union of its rows is the command bits).
  // Caches restart when the engine or the action set differs from the last call's.
  // std::invalid_argument for an empty action set; the Engine's exceptions pass through.
  Decision<W> choose(const Engine<W>& engine, const State<W>& state, const Goal<W>& goal,
                     const std::vector<State<W>>& commands, RandomSource rng);
  // The same with an optional goal and an optional hazard (beyond the paper; docs/algorithm.md,
  // "Hazards"). With both null pointers but a goal this is choose() above, bit for bit. With a
  // hazard: every command's known danger (Engine::hazard_danger: the discounted weights of the
  // matching sequences that reach the hazard, by their first command) lowers its score by
  // hazard_weight * danger before the choice (direct plans and re-planning), and an exploratory
  // command is drawn uniformly among the action set's rows of least danger (one draw, as
  // before). With no goal (goal null): no plan is weighed and no chain searched; the decision
  // is "explore_unfamiliar" (no sequence matches) or "explore_no_plan", drawn as above.
  Decision<W> choose(const Engine<W>& engine, const State<W>& state, const Goal<W>* goal, const Goal<W>* hazard,
                     const std::vector<State<W>>& commands, RandomSource rng);

  // Restart the caches for `engine` and `commands` (choose does it when they change).
  void bind(const Engine<W>& engine, const std::vector<State<W>>& commands);

  // Forget the last decision and any chain (between episodes); caches and clock kept.
  void reset();
  // Forget the chain being followed, the cached empty searches and the back-off / interval
  // waits (a new goal, an episode reset, the goal reached on the way to a junction).
  void drop_chain();

  const PlannerState& state() const { return state_; }
  const std::optional<Goal<W>>& subgoal() const { return subgoal_; }
  // Restore a state (on a Planner of the same config). Checks first, changes nothing on an
  // error: counters <= 2^62, ids <= 2^63 - 1, chain_final_steps and follow_steps at most the
  // longest sequence, chain_rest at most max_hops - 1 ids, skip_searches <= chain_backoff,
  // next_search <= steps + chain_interval. std::invalid_argument naming the field.
  void set_state(const PlannerState& state, std::optional<Goal<W>> subgoal);

  // The caches, for an agent file (PlannerCaches).
  PlannerCaches<W> caches() const;
  // Restores caches() on a Planner about to choose for `engine` and `commands` (it binds them,
  // as choose would). Checks first, changes nothing on an error: unbound caches empty; a
  // cache_limit from 256 to 2^40 and at most that many sequences; ids <= 2^63 - 1, distinct;
  // each copy 2..kMaxSequenceLength states within the engine's n_bits, equal to the library's
  // sequence of that id if the library holds it and to the engine's followed plan if it is that
  // plan; at most 65,536 cached empty searches with library sizes <= 2^62. Unbound caches
  // unbind the Planner (a Planner that chose before drops its binding and caches).
  // std::invalid_argument ("planner caches: ...") naming the field.
  void restore_caches(const Engine<W>& engine, const std::vector<State<W>>& commands, PlannerCaches<W> caches);
  // restore_caches's checks alone (it changes nothing): the same errors.
  void check_caches(const Engine<W>& engine, const PlannerCaches<W>& caches) const;

  // Sequences whose copy the Planner holds (at most about twice the library's size).
  std::size_t cached_sequences() const { return cache_.size(); }
  // discount^(k - 1) for k = 0..kMaxSequenceLength (the weighing's table).
  const std::vector<double>& discount_power() const { return weighing_.discount_power; }
  // The command bits (union of the action set's rows) of the last bind, and the action set.
  const State<W>& command_mask() const { return command_mask_; }
  const std::vector<State<W>>& commands() const { return commands_; }

 private:
  using Sequence = std::vector<State<W>>;

  const Sequence* cached(std::uint64_t id) const;
  const Sequence* load_plan(std::uint64_t id);
  void prune_cache();
  const State<W>& first_of(std::uint64_t id);
  bool starts_in(std::uint64_t id, const State<W>& state);
  std::optional<Decision<W>> replan(const Engine<W>& engine, const Goal<W>& goal);
  Decision<W> chain_or_explore(const Engine<W>& engine, const State<W>& state, const Goal<W>& goal,
                               RandomSource& rng, std::uint64_t step, bool cancel);
  Decision<W> follow_segment(std::vector<std::uint64_t> rest, std::size_t final_steps, bool cancel);
  Decision<W> explore(DecisionKind kind, RandomSource& rng, bool cancel);
  Decision<W> follow(const PlanChoice<W>& choice, bool cancel);
  Decision<W> decided(Decision<W> decision);
  // The danger of the commands from the current state, for this choose (null: no hazard).
  const HazardDanger<W>* danger();
  // The danger an exploration draws by (hazard_goal_explore_horizon), for this choose.
  const HazardDanger<W>* explore_danger();

  PlannerConfig config_;
  PlanWeighing weighing_;  // discount_power and failure_weight for plan_choice
  PlannerState state_;
  std::optional<Goal<W>> subgoal_;

  const Engine<W>* engine_ = nullptr;
  const SequenceLibrary<W>* library_ = nullptr;
  std::vector<State<W>> commands_;
  State<W> command_mask_;
  std::unordered_map<std::uint64_t, Sequence> cache_;  // sequence id -> its elements
  std::size_t cache_limit_ = kMinCacheLimit;
  std::unordered_map<State<W>, std::size_t> no_chain_;  // state -> library size of an empty search
  const Goal<W>* hazard_ = nullptr;                     // the hazard of the choose in progress
  bool has_goal_ = true;                                // whether that choose has a goal
  std::optional<HazardDanger<W>> danger_;               // its danger, once computed
  std::optional<HazardDanger<W>> near_danger_;          // within the horizon (explore_danger)
  std::vector<double> horizon_power_;                   // discount_power, 0 past the horizon

  static constexpr std::size_t kMinCacheLimit = 256;
  static constexpr std::size_t kMaxNoChain = 65536;
};

extern template class Planner<64>;
extern template class Planner<256>;
extern template class Planner<1024>;

}  // namespace becca::agent

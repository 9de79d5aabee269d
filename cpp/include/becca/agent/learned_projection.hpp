// The learned projection (beyond the paper; docs/agent.md, "The default agent"): the Agent's
// keyword learned_context, ported from python/becca_cpp/agent.py (issue 34), bit for bit.
//
// before_observe counts every state's bits (becca::BitStatistics). after_observe, on
// Event::stored (goal reached without a plan) and Event::success (a followed plan reached it):
// the history's states count as goal-history states, and on stored (or on both with
// tails_on_success) every tail of it goes to the library with its first element reduced to the
// bits the projection keeps (becca::learn_from_goal_history; the command bits, and those outside
// `within`, never kept).
//
// per_goal: the goal-history counts are those of the current goal. When the goal changes
// (on_goal), the counts so far are set aside under the old goal and the new goal's are taken
// up again (none for a goal never set before). At most max_goals goals are set aside; beyond
// that, the goal left longest ago is forgotten. A goal is its set of masks (order and repeats
// do not matter).
//
// narrow_after (k >= 1; 0 = off): failures narrow plans (becca::PlanNarrowing, narrowing.hpp).
// after_decision feeds it the engine's judgement and the plan the decision starts. With
// narrow_slow only the slow bits (BitStatistics::slow_bits(kSlowMinIntervals,
// kSlowMinShare)) count as missing.
//
// The bit statistics are not owned here: they are the Agent's (its saved part
// "bit_statistics"), so each hook takes them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "becca/core/bit_statistics.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/narrowing.hpp"
#include "becca/core/saved_array.hpp"
#include "becca/core/state.hpp"

namespace becca::agent {

// The rule. The field defaults are what a key left out of a rule dict takes (everything off);
// learned() is the "learned" preset's rule (chosen on seeds 0-4 by the criterion of
// docs/results.md, "The worlds suite"; the variants measured are in docs/agent.md).
struct LearnedContextConfig {
  // Bits set in fewer than this share of the states are dropped, in [0, 1] (0 = off).
  double min_frequency = 0.0;
  // Bits are kept while the product of their frequencies stays >= this, in [0, 1] (0 = off).
  double min_recurrence = 0.0;
  // Bits whose lift (goal-history frequency / overall frequency) is below this are dropped,
  // in [0, inf) (0 = off).
  double min_lift = 0.0;
  // The order min_recurrence takes bits in: by lift (true) or by frequency. A Python rule that
  // leaves it out takes min_lift > 0.
  bool by_lift = false;
  // Tails also on Event::success (not only on Event::stored).
  bool tails_on_success = false;
  // Loop erasure of the history before its tails are taken (docs/algorithm.md, "Loop erasure").
  bool erase_loops = false;
  // Bits set in more than this share of the states are dropped, in [0, 1] (1 = off).
  double max_frequency = 1.0;
  // The goal-history counts of each goal apart (see the file comment).
  bool per_goal = false;
  // Narrow a plan with at least this many successes when it fails, 0 (off) .. 2**31 - 1.
  std::int64_t narrow_after = 0;
  // Only slow missing bits narrow (needs narrow_after).
  bool narrow_slow = false;

  // The "learned" preset's rule (LEARNED_CONTEXT in Python).
  static LearnedContextConfig learned();
  // The projection part, as becca::ProjectionRule.
  ProjectionRule projection() const;
  // std::invalid_argument naming the field ("learned_context['min_lift']: ...") unless valid.
  void validate() const;
};

// narrow_slow: a slow bit was set in at least this many goal intervals and throughout at least
// this share of them (docs/algorithm.md, "Slow bits").
inline constexpr std::uint64_t kSlowMinIntervals = 20;
inline constexpr double kSlowMinShare = 0.95;

// One step of a plan narrowing, after engine.observe and the agent's decision: the plan the
// engine has just judged (engine.last_judgement()) updates its record or is narrowed (bits in
// `eligible()`); then `follow` (a plan of the library) starts being followed from the engine's
// latest state, or with `chain` nothing is followed. Returns whether a narrowed copy was added.
// Throws std::out_of_range if `follow` is not in the library, std::logic_error if the engine
// has observed nothing.
template <std::size_t SW, std::size_t EW, class Eligible>
bool narrowing_step(PlanNarrowing<SW>& narrowing, Engine<EW>& engine, std::optional<std::uint64_t> follow, bool chain,
                    Eligible&& eligible) {
  auto& library = engine.library();
  bool added = false;
  if (const auto& j = engine.last_judgement()) added = narrowing.judged(library, j->plan_id, j->success, eligible);
  if (follow) {
    if (engine.history().empty()) throw std::logic_error("narrowing: the engine has observed no state");
    if (!library.contains(*follow)) throw std::out_of_range("no plan " + std::to_string(*follow) + " in the library");
    narrowing.follow(library, *follow, resize_state<SW>(engine.history().back()));
  } else if (chain) {
    narrowing.stop();
  }
  return added;
}

// The saved form of a LearnedProjection: the agent file's "learned_projection" part (Python's
// LearnedProjection.get_state() dict: "goals", a list of dicts with "masks", "goal_states"
// and "goal_counts", and with narrow_after "narrowing", a dict with "plans", "successes",
// "starts", "followed" (None or "plan", "weight", "state") and "narrowed"). States are packed
// as numpy.packbits does (LearnedProjection::pack): rows of (n_bits + 7) / 8 bytes. Signed and
// as read, because a file is hostile input: LearnedProjection::restore() checks every field.
struct LearnedProjectionState {
  struct Goal {
    SavedArray<std::uint8_t> masks;          // k >= 1 packed masks (k x row bytes)
    std::int64_t goal_states = 0;            // 0 .. 2**62
    SavedArray<std::uint64_t> goal_counts;   // n_bits counts, each <= goal_states
  };
  struct Followed {
    std::int64_t plan = 0;              // >= 0
    double weight = 0.0;                // finite
    SavedArray<std::uint8_t> state;     // one packed state (row bytes)
  };
  struct Narrowing {
    SavedArray<std::int64_t> plans;      // k distinct ids >= 0
    SavedArray<std::int64_t> successes;  // k counts, 1 .. 2**62
    SavedArray<std::uint8_t> starts;     // k packed states (k x row bytes)
    std::optional<Followed> followed;
    std::int64_t narrowed = 0;           // 0 .. 2**62
  };
  std::vector<Goal> goals;              // the goals set aside, oldest first; at most max_goals()
  std::optional<Narrowing> narrowing;   // none: nothing to restore (no narrowing is kept)
};

template <std::size_t W>
class LearnedProjection {
 public:
  static constexpr std::size_t kMaxGoals = 256;

  // The goal-history counts of a goal set aside (per_goal): its masks (packed as numpy's
  // packbits(axis=1): byte j holds bits 8j..8j+7, bit 8j the highest; rows sorted and
  // distinct), goal_states and goal_counts.
  struct SetAside {
    std::vector<std::vector<std::uint8_t>> masks;
    std::uint64_t goal_states = 0;
    std::vector<std::uint64_t> goal_counts;
  };

  // Throws std::invalid_argument for an invalid config, n_bits outside 1..W, a mask bit at or
  // above n_bits, or a `within` with no bit outside the command bits.
  LearnedProjection(const LearnedContextConfig& config, std::size_t n_bits, const State<W>& command_mask,
                    const std::optional<State<W>>& within = std::nullopt)
      : config_(config), rule_(config.projection()), n_bits_(n_bits), command_mask_(command_mask), within_(within) {
    config.validate();
    if (n_bits < 1 || n_bits > W)
      throw std::invalid_argument("learned_context: n_bits must be from 1 to " + std::to_string(W) + ", got " +
                                  std::to_string(n_bits));
    if (!fits_in<W>(command_mask, n_bits) || (within && !fits_in<W>(*within, n_bits)))
      throw std::invalid_argument("learned_context: a mask has a bit set at or above n_bits = " + std::to_string(n_bits));
    if (within && (*within & ~command_mask).none())
      throw std::invalid_argument("learned_context['within']: no bit set outside the command bits "
                                  "(every context would be empty)");
    exclude_ = within ? (command_mask | (~*within & low_bits_mask<W>(n_bits))) : command_mask;
    not_command_ = ~command_mask & low_bits_mask<W>(n_bits);
    if (config.narrow_after > 0) narrowing_.emplace(static_cast<std::uint64_t>(config.narrow_after));
  }

  const LearnedContextConfig& config() const { return config_; }
  std::size_t n_bits() const { return n_bits_; }
  const State<W>& command_mask() const { return command_mask_; }
  const std::optional<State<W>>& within() const { return within_; }
  // The bits a context may never keep: the command bits and those outside `within`.
  const State<W>& exclude() const { return exclude_; }

  std::size_t max_goals() const { return max_goals_; }
  // Throws std::invalid_argument for 0.
  void set_max_goals(std::size_t n) {
    if (n < 1) throw std::invalid_argument("learned_projection: MAX_GOALS must be >= 1");
    max_goals_ = n;
  }

  // The engine events after_observe acts on.
  static bool acts_on(Event event) { return event == Event::stored || event == Event::success; }

  // Before engine.observe: count `state`'s bits.
  void before_observe(BitStatistics<W>& statistics, const State<W>& state) const { statistics.observe(state); }

  // After engine.observe returned `event`: learn from the history the engine has just judged;
  // returns how many tails were passed to add.
  template <std::size_t EW>
  std::size_t after_observe(BitStatistics<W>& statistics, Engine<EW>& engine, Event event) const {
    if (!acts_on(event)) return 0;
    check(statistics, engine.n_bits());
    const auto& history = engine.history();
    return learn_from_goal_history(engine.library(), history.begin(), history.end(), statistics, rule_, exclude_,
                                   event == Event::stored || config_.tails_on_success, config_.erase_loops);
  }

  // narrow_after: after the decision is carried out, learn from the plan the engine has just
  // judged and note the plan the decision starts (`follow`; `chain`: a chain segment starts).
  // Nothing without narrow_after. Returns whether a narrowed copy was added.
  template <std::size_t EW>
  bool after_decision(const BitStatistics<W>& statistics, Engine<EW>& engine, std::optional<std::uint64_t> follow,
                      bool chain) {
    if (!narrowing_) return false;
    check(statistics, engine.n_bits());
    return narrowing_step(*narrowing_, engine, follow, chain, [&] {
      return config_.narrow_slow ? (not_command_ & statistics.slow_bits(kSlowMinIntervals, kSlowMinShare))
                                 : not_command_;
    });
  }

  // The goal changed from `old_masks` to `new_masks`: with per_goal, set the goal-history
  // counts aside under the old goal and take up the new goal's. Nothing without per_goal or
  // when both are the same set of masks.
  void on_goal(BitStatistics<W>& statistics, const std::vector<State<W>>& old_masks,
               const std::vector<State<W>>& new_masks) {
    if (!config_.per_goal) return;
    check(statistics, n_bits_);
    auto old_key = goal_key(old_masks);
    auto new_key = goal_key(new_masks);
    if (old_key == new_key) return;
    auto found = find(old_key);
    if (found != set_aside_.end()) set_aside_.erase(found);
    set_aside_.push_back(SetAside{std::move(old_key), statistics.goal_states(), statistics.goal_counts()});
    std::uint64_t goal_states = 0;
    std::vector<std::uint64_t> goal_counts(n_bits_, 0);
    found = find(new_key);
    if (found != set_aside_.end()) {
      goal_states = found->goal_states;
      goal_counts = std::move(found->goal_counts);
      set_aside_.erase(found);
    }
    while (set_aside_.size() > max_goals_) set_aside_.erase(set_aside_.begin());
    statistics.set_counts(statistics.states(), statistics.counts(), goal_states, std::move(goal_counts));
  }

  // The goals set aside, oldest first.
  const std::vector<SetAside>& set_aside() const { return set_aside_; }
  // The narrowing (narrow_after), or nullptr.
  const PlanNarrowing<W>* narrowing() const { return narrowing_ ? &*narrowing_ : nullptr; }
  std::uint64_t narrowed() const { return narrowing_ ? narrowing_->narrowed() : 0; }

  // Restores a saved state: the goals set aside (oldest first; a goal given twice keeps the
  // first one's place and the last one's counts) and the narrowing's bookkeeping (records by
  // plan id, the plan followed, the narrowed count). Throws std::invalid_argument (and changes
  // nothing) for more than max_goals goals, a goal with no mask or a mask row of the wrong
  // size or with a bit at or above n_bits, counts of the wrong size or above their goal_states,
  // a count above 2**62, or a narrowing when this rule has no narrow_after.
  using NarrowingParts = std::tuple<std::unordered_map<std::uint64_t, typename PlanNarrowing<W>::Record>,
                                    std::optional<typename PlanNarrowing<W>::Followed>, std::uint64_t>;
  void set_state(std::vector<SetAside> goals,
                 std::optional<std::tuple<std::unordered_map<std::uint64_t, typename PlanNarrowing<W>::Record>,
                                          std::optional<typename PlanNarrowing<W>::Followed>, std::uint64_t>>
                     narrowing) {
    constexpr std::uint64_t kMaxCounter = std::uint64_t{1} << 62;
    if (goals.size() > max_goals_)
      throw std::invalid_argument("learned_projection: 'goals' must be a list of at most " +
                                  std::to_string(max_goals_) + " goals");
    const std::size_t row = (n_bits_ + 7) / 8;
    std::vector<SetAside> aside;
    for (auto& goal : goals) {
      if (goal.masks.empty())
        throw std::invalid_argument("learned_projection: a goal's masks must be a uint8 array (k >= 1, " +
                                    std::to_string(row) + ")");
      std::vector<State<W>> masks;
      for (const auto& packed : goal.masks) {
        if (packed.size() != row)
          throw std::invalid_argument("learned_projection: a goal's masks must be a uint8 array (k >= 1, " +
                                      std::to_string(row) + ")");
        bool outside = false;
        masks.push_back(unpack(packed, &outside));
        if (outside)
          throw std::invalid_argument("learned_projection: a goal mask has a bit at or above n_bits = " +
                                      std::to_string(n_bits_));
      }
      if (goal.goal_states > kMaxCounter)
        throw std::invalid_argument("learned_projection: 'goal_states' must be an int from 0 to " +
                                    std::to_string(kMaxCounter));
      if (goal.goal_counts.size() != n_bits_)
        throw std::invalid_argument("learned_projection: 'goal_counts' must be a uint64 array (" +
                                    std::to_string(n_bits_) + ",)");
      for (std::uint64_t c : goal.goal_counts)
        if (c > goal.goal_states)
          throw std::invalid_argument("learned_projection: a goal-history count exceeds its goal_states");
      auto key = goal_key(masks);
      auto it = std::find_if(aside.begin(), aside.end(), [&](const SetAside& a) { return a.masks == key; });
      if (it != aside.end()) {
        it->goal_states = goal.goal_states;
        it->goal_counts = std::move(goal.goal_counts);
      } else {
        aside.push_back(SetAside{std::move(key), goal.goal_states, std::move(goal.goal_counts)});
      }
    }
    if (narrowing && !narrowing_) {
      const auto& [records, followed, narrowed] = *narrowing;
      if (!records.empty() || followed || narrowed)
        throw std::invalid_argument(
            "learned_projection: the state has a narrowing, this agent's rule has no narrow_after");
    }
    if (narrowing_) {
      if (narrowing) {
        auto& [records, followed, narrowed] = *narrowing;
        for (const auto& [plan, record] : records)
          if (!fits_in<W>(record.common, n_bits_))
            throw std::invalid_argument("learned_projection: a narrowing start state has a bit at or above n_bits = " +
                                        std::to_string(n_bits_));
        if (followed && !fits_in<W>(followed->start, n_bits_))
          throw std::invalid_argument("learned_projection: the followed plan's state has a bit at or above n_bits");
        narrowing_->set_state(std::move(records), std::move(followed), narrowed);
      } else {
        narrowing_->set_state({}, std::nullopt, 0);
      }
    }
    set_aside_ = std::move(aside);
  }

  // The largest count a saved state may hold (2**62).
  static constexpr std::uint64_t kMaxSavedCount = std::uint64_t{1} << 62;
  // Bytes of one packed state.
  std::size_t row_bytes() const { return (n_bits_ + 7) / 8; }

  // The whole state, for restore(): the goals set aside and, with narrow_after, the narrowing's
  // bookkeeping (records by plan id, ascending).
  LearnedProjectionState saved() const {
    const std::size_t row = row_bytes();
    const auto packed_rows = [&](const std::vector<std::vector<std::uint8_t>>& rows) {
      SavedArray<std::uint8_t> out({rows.size(), row}, {});
      for (const auto& r : rows) out.values.insert(out.values.end(), r.begin(), r.end());
      return out;
    };
    LearnedProjectionState s;
    for (const auto& aside : set_aside_)
      s.goals.push_back({packed_rows(aside.masks), static_cast<std::int64_t>(aside.goal_states),
                         SavedArray<std::uint64_t>(aside.goal_counts)});
    if (narrowing_) {
      std::vector<std::uint64_t> ids;
      for (const auto& [id, record] : narrowing_->records()) ids.push_back(id);
      std::sort(ids.begin(), ids.end());
      LearnedProjectionState::Narrowing n;
      std::vector<std::vector<std::uint8_t>> starts;
      for (std::uint64_t id : ids) {
        const auto& record = narrowing_->records().at(id);
        n.plans.values.push_back(static_cast<std::int64_t>(id));
        n.successes.values.push_back(static_cast<std::int64_t>(record.successes));
        starts.push_back(pack(record.common));
      }
      n.plans.shape = n.successes.shape = {ids.size()};
      n.starts = packed_rows(starts);
      if (const auto& f = narrowing_->followed())
        n.followed = LearnedProjectionState::Followed{static_cast<std::int64_t>(f->plan), f->weight,
                                                      SavedArray<std::uint8_t>(pack(f->start))};
      n.narrowed = static_cast<std::int64_t>(narrowing_->narrowed());
      s.narrowing = std::move(n);
    }
    return s;
  }

  // Restores what saved() returned (e.g. read from a saved agent). Throws
  // std::invalid_argument naming the field ("learned_projection: ...") and changes nothing for
  // more than max_goals() goals, a goal's masks not k >= 1 packed rows or with a bit at or above
  // n_bits, a goal_states outside 0 .. 2**62, goal_counts not n_bits counts or above their
  // goal_states, a narrowing whose arrays do not fit, whose ids repeat or are negative, whose
  // successes are outside 1 .. 2**62, whose states have a bit at or above n_bits, whose followed
  // plan has a negative id, a weight that is not finite or a state not one packed row, whose
  // narrowed is outside 0 .. 2**62, or a narrowing when this rule has no narrow_after
  // (set_state).
  void restore(const LearnedProjectionState& s) {
    const std::string where = "learned_projection: ";
    const std::size_t row = row_bytes();
    if (s.goals.size() > max_goals_)
      throw std::invalid_argument(where + "'goals' must be a list of at most " + std::to_string(max_goals_) + " goals");
    const auto unpacked = [&](const std::uint8_t* bytes, bool* outside) {
      return unpack(std::vector<std::uint8_t>(bytes, bytes + row), outside);
    };
    std::vector<SetAside> goals;
    for (const auto& goal : s.goals) {
      const auto& m = goal.masks;
      if (m.shape.size() != 2 || m.shape[0] < 1 || !m.is_matrix(m.shape[0], row))
        throw std::invalid_argument(where + "a goal's masks must be a uint8 array (k >= 1, " + std::to_string(row) + ")");
      SetAside aside;
      for (std::size_t i = 0; i < m.shape[0]; ++i) {
        bool outside = false;
        aside.masks.push_back(pack(unpacked(m.values.data() + i * row, &outside)));
        if (outside)
          throw std::invalid_argument(where + "a goal mask has a bit at or above n_bits = " + std::to_string(n_bits_));
      }
      if (goal.goal_states < 0 || static_cast<std::uint64_t>(goal.goal_states) > kMaxSavedCount)
        throw std::invalid_argument(where + "'goal_states' must be an int from 0 to " + std::to_string(kMaxSavedCount) +
                                    ", got " + std::to_string(goal.goal_states));
      if (!goal.goal_counts.is_vector(n_bits_))
        throw std::invalid_argument(where + "'goal_counts' must be a uint64 array (" + std::to_string(n_bits_) + ",)");
      aside.goal_states = static_cast<std::uint64_t>(goal.goal_states);
      aside.goal_counts = goal.goal_counts.values;
      goals.push_back(std::move(aside));
    }
    NarrowingParts narrowing;
    if (s.narrowing) {
      const auto& n = *s.narrowing;
      const std::size_t k = n.plans.shape.size() == 1 ? n.plans.shape[0] : 0;
      if (!(n.plans.is_vector(k) && n.successes.is_vector(k) && n.starts.is_matrix(k, row)))
        throw std::invalid_argument(where + "'narrowing' needs plans and successes (int64, k) and starts (uint8, k x " +
                                    std::to_string(row) + ")");
      auto& [records, followed, narrowed] = narrowing;
      for (std::size_t i = 0; i < k; ++i) {
        const std::int64_t plan = n.plans.values[i], successes = n.successes.values[i];
        if (plan < 0 || successes < 1 || static_cast<std::uint64_t>(successes) > kMaxSavedCount ||
            records.count(static_cast<std::uint64_t>(plan)) != 0)
          throw std::invalid_argument(where + "narrowing plan ids must be distinct and >= 0, successes from 1 to " +
                                      std::to_string(kMaxSavedCount));
        records.emplace(static_cast<std::uint64_t>(plan), typename PlanNarrowing<W>::Record{});
      }
      for (std::size_t i = 0; i < k; ++i) {
        bool outside = false;
        const State<W> start = unpacked(n.starts.values.data() + i * row, &outside);
        if (outside)
          throw std::invalid_argument(where + "a narrowing start state has a bit at or above n_bits = " +
                                      std::to_string(n_bits_));
        records[static_cast<std::uint64_t>(n.plans.values[i])] =
            typename PlanNarrowing<W>::Record{static_cast<std::uint64_t>(n.successes.values[i]), start};
      }
      if (n.followed) {
        const auto& f = *n.followed;
        bool outside = false;
        const bool ok = f.plan >= 0 && std::isfinite(f.weight) && f.state.is_vector(row) &&
                        (unpacked(f.state.values.data(), &outside), !outside);
        if (!ok)
          throw std::invalid_argument(where + "'followed' must be None or a plan id (0 to " +
                                      std::to_string(std::numeric_limits<std::int64_t>::max()) +
                                      "), a finite weight and a packed state of " + std::to_string(row) + " bytes");
        followed = typename PlanNarrowing<W>::Followed{static_cast<std::uint64_t>(f.plan), f.weight,
                                                       unpacked(f.state.values.data(), nullptr)};
      }
      if (n.narrowed < 0 || static_cast<std::uint64_t>(n.narrowed) > kMaxSavedCount)
        throw std::invalid_argument(where + "'narrowed' must be an int from 0 to " + std::to_string(kMaxSavedCount) +
                                    ", got " + std::to_string(n.narrowed));
      narrowed = static_cast<std::uint64_t>(n.narrowed);
    }
    set_state(std::move(goals), std::move(narrowing));
  }

  // numpy's packbits of a state's n_bits (see SetAside), and back (`outside`: a padding bit
  // is set).
  std::vector<std::uint8_t> pack(const State<W>& s) const {
    std::vector<std::uint8_t> out((n_bits_ + 7) / 8, 0);
    for (std::size_t b = 0; b < n_bits_; ++b)
      if (s[b]) out[b / 8] |= static_cast<std::uint8_t>(0x80u >> (b % 8));
    return out;
  }
  State<W> unpack(const std::vector<std::uint8_t>& packed, bool* outside = nullptr) const {
    State<W> s;
    for (std::size_t i = 0; i < packed.size(); ++i)
      for (std::size_t k = 0; k < 8; ++k)
        if (packed[i] & (0x80u >> k)) {
          const std::size_t b = 8 * i + k;
          if (b < n_bits_)
            s.set(b);
          else if (outside)
            *outside = true;
        }
    return s;
  }

 private:
  void check(const BitStatistics<W>& statistics, std::size_t engine_bits) const {
    if (statistics.n_bits() != n_bits_ || engine_bits != n_bits_)
      throw std::invalid_argument("learned_context: the statistics have n_bits = " +
                                  std::to_string(statistics.n_bits()) + ", the engine " + std::to_string(engine_bits) +
                                  ", the projection " + std::to_string(n_bits_));
  }

  // A goal's key: its masks packed, sorted and distinct (Python: the sorted set of packed rows).
  std::vector<std::vector<std::uint8_t>> goal_key(const std::vector<State<W>>& masks) const {
    std::vector<std::vector<std::uint8_t>> rows;
    for (const auto& m : masks) rows.push_back(pack(m));
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    return rows;
  }

  typename std::vector<SetAside>::iterator find(const std::vector<std::vector<std::uint8_t>>& key) {
    return std::find_if(set_aside_.begin(), set_aside_.end(), [&](const SetAside& a) { return a.masks == key; });
  }

  LearnedContextConfig config_;
  ProjectionRule rule_;
  std::size_t n_bits_;
  State<W> command_mask_;
  std::optional<State<W>> within_;
  State<W> exclude_;
  State<W> not_command_;
  std::size_t max_goals_ = kMaxGoals;
  std::vector<SetAside> set_aside_;
  std::optional<PlanNarrowing<W>> narrowing_;
};

}  // namespace becca::agent

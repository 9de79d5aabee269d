// Bit statistics and the learned projection (beyond the paper; docs/algorithm.md, "Learned
// projection").
//
// The paper's engine matches a stored sequence only when its first element is contained in
// the current state. Where whole states do not recur (the arm: fine angles, velocities; a
// grid with random distractor bits) nothing ever matches. The context projection keeps, of a
// goal-reaching history's first element, only the bits that recur. Which bits those are is
// learned here from the stream of states alone: BitStatistics counts how often each bit is
// set over every observed state, and over the states of the goal-reaching histories; a
// ProjectionRule turns those counts into the projection of one state.
//
// add_projected_tails() is the learning rule that uses it: every tail (length >= 2, each ends
// at the goal) of a goal-reaching history is added to the library with its first element
// projected. A projected first element that recurs gains weight (library.add reinforces an
// exact duplicate). learn_from_goal_history() is the whole step the default agent takes with a
// judged history: count it, erase its loops, add its projected tails.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "becca/core/saved_array.hpp"
#include "becca/core/sequence_library.hpp"
#include "becca/core/state.hpp"

namespace becca {

// How the projection of a state is chosen from the bit statistics. The defaults keep every
// bit (no rule on); docs/algorithm.md gives the values the default agent uses and why.
struct ProjectionRule {
  // Bits set in fewer than this fraction of the observed states are dropped. [0, 1]; 0 = off.
  double min_frequency = 0.0;
  // Expected recurrence: bits are taken in order (highest lift first with by_lift, else most
  // frequent first; ties: lowest bit) and kept while the product of their frequencies,
  // the rate at which the projected context would recur if bits were independent, stays at or
  // above this; a bit that would take it below is skipped. [0, 1]; 0 = off.
  double min_recurrence = 0.0;
  // Bits whose lift, (frequency among goal-history states) / (frequency among all states), is
  // below this are dropped: a bit as common before the goal as anywhere says nothing about
  // reaching it. >= 0; 0 = off.
  double min_lift = 0.0;
  // The order in which min_recurrence takes bits: by lift (true) or by frequency (false).
  bool by_lift = false;
  // Bits set in more than this fraction of the observed states are dropped: a bit that is
  // (nearly) always on tells states apart no better than no bit, and a context that carries it
  // stops matching when it changes (e.g. a target's position, constant within a task). [0, 1];
  // 1 = off.
  double max_frequency = 1.0;

  void validate() const {
    if (!(min_frequency >= 0.0 && min_frequency <= 1.0))
      throw std::invalid_argument("min_frequency must be in [0, 1], got " + std::to_string(min_frequency));
    if (!(min_recurrence >= 0.0 && min_recurrence <= 1.0))
      throw std::invalid_argument("min_recurrence must be in [0, 1], got " + std::to_string(min_recurrence));
    if (!(min_lift >= 0.0) || !std::isfinite(min_lift))
      throw std::invalid_argument("min_lift must be a finite number >= 0, got " + std::to_string(min_lift));
    if (!(max_frequency >= 0.0 && max_frequency <= 1.0))
      throw std::invalid_argument("max_frequency must be in [0, 1], got " + std::to_string(max_frequency));
  }
};

// The saved form of BitStatistics: the agent file's "bit_statistics" part (Python's
// BitStatistics.get_state() dict, one entry per field, under the field's name). Signed, and
// arrays as read, because a file is hostile input: BitStatistics::restore() checks every
// field. The six goal-interval fields are all present or all absent (absent: a state written
// before the intervals were counted, restored as no interval yet); saved() fills them all.
struct BitStatisticsState {
  std::int64_t n_bits = 0;
  std::int64_t states = 0;       // states observed
  std::int64_t goal_states = 0;  // states of goal-reaching histories counted
  SavedArray<std::int64_t> counts, goal_counts;  // n_bits each
  std::optional<std::int64_t> intervals;                                // goal intervals ended
  std::optional<SavedArray<std::int64_t>> interval_counts, throughout_counts;  // n_bits each
  std::optional<std::int64_t> interval_states;  // states of the current interval
  std::optional<std::vector<bool>> interval_any, interval_all;  // n_bits each: its bits set in any / all
};

template <std::size_t W>
class BitStatistics {
 public:
  // Throws std::invalid_argument unless 1 <= n_bits <= W.
  explicit BitStatistics(std::size_t n_bits = W)
      : n_bits_(n_bits),
        counts_(n_bits, 0),
        goal_counts_(n_bits, 0),
        interval_counts_(n_bits, 0),
        throughout_counts_(n_bits, 0) {
    if (n_bits < 1 || n_bits > W)
      throw std::invalid_argument("n_bits must be between 1 and " + std::to_string(W) + ", got " +
                                  std::to_string(n_bits));
  }

  std::size_t n_bits() const { return n_bits_; }
  // States observed so far.
  std::uint64_t states() const { return states_; }
  // States of goal-reaching histories counted so far.
  std::uint64_t goal_states() const { return goal_states_; }
  std::uint64_t count(std::size_t bit) const { return counts_.at(bit); }
  std::uint64_t goal_count(std::size_t bit) const { return goal_counts_.at(bit); }

  // Counts one state of the stream (and adds it to the current goal interval, below). Throws
  // std::invalid_argument for a bit at or above n_bits.
  void observe(const State<W>& state) {
    check(state);
    ++states_;
    for_each_bit(state, [&](std::size_t b) { ++counts_[b]; });
    body_all_ = body_states_ == 0 ? state : (body_all_ & state);
    body_any_ |= state;
    ++body_states_;
  }

  // Goal intervals (for the narrowing's slow bits; docs/algorithm.md, "Slow bits"): the states
  // observed since the last end_interval() (or the start) form the current interval. This
  // ends it: each bit set in one of its states counts one interval, and each bit set in all of
  // them one interval "throughout". An empty interval (two calls with no state between) is not
  // counted. learn_from_goal_history() calls it on every goal event, so an interval runs from
  // the state after one goal state up to and including the next.
  void end_interval() {
    if (body_states_ > 0) {
      ++intervals_;
      for_each_bit(body_any_, [&](std::size_t b) { ++interval_counts_[b]; });
      for_each_bit(body_all_, [&](std::size_t b) { ++throughout_counts_[b]; });
    }
    body_states_ = 0;
    body_any_.reset();
    body_all_.reset();
  }

  // The slow bits: those set in at least `min_intervals` goal intervals and set throughout at
  // least `min_share` of those (bits that change between goals, not within them: on the arm, the
  // target's). Throws std::invalid_argument unless 0 <= min_share <= 1.
  State<W> slow_bits(std::uint64_t min_intervals = 20, double min_share = 0.95) const {
    if (!(min_share >= 0.0 && min_share <= 1.0))
      throw std::invalid_argument("min_share must be in [0, 1], got " + std::to_string(min_share));
    State<W> out;
    for (std::size_t b = 0; b < n_bits_; ++b) {
      const std::uint64_t n = interval_counts_[b];
      if (n > 0 && n >= min_intervals &&
          static_cast<double>(throughout_counts_[b]) >= min_share * static_cast<double>(n))
        out.set(b);
    }
    return out;
  }

  // Goal intervals ended so far (non-empty ones).
  std::uint64_t intervals() const { return intervals_; }
  std::uint64_t interval_count(std::size_t bit) const { return interval_counts_.at(bit); }
  std::uint64_t throughout_count(std::size_t bit) const { return throughout_counts_.at(bit); }
  // The current (unfinished) interval: its states, the bits set in any / all of them (both
  // empty when it has no state).
  std::uint64_t body_states() const { return body_states_; }
  const State<W>& body_any() const { return body_any_; }
  const State<W>& body_all() const { return body_all_; }

  // Counts the states of a goal-reaching history (all but the last, the goal state itself).
  template <class It>
  void observe_goal_history(It begin, It end) {
    if (begin == end) return;
    --end;
    for (It it = begin; it != end; ++it) check(*it);
    for (It it = begin; it != end; ++it) {
      ++goal_states_;
      for_each_bit(*it, [&](std::size_t b) { ++goal_counts_[b]; });
    }
  }

  // Fraction of observed states with the bit set (0 before any state).
  double frequency(std::size_t bit) const {
    return states_ == 0 ? 0.0 : static_cast<double>(counts_.at(bit)) / static_cast<double>(states_);
  }

  // Lift of a bit: its frequency among goal-history states over its frequency among all
  // states, with one pseudo-state at the overall frequency added to the goal-history counts
  // (so an unseen bit has lift 1 and a single sighting does not make it huge). 1 before any
  // goal history.
  double lift(std::size_t bit) const {
    const double f = frequency(bit);
    if (f <= 0.0) return 1.0;
    const double g = (static_cast<double>(goal_counts_.at(bit)) + f) / (static_cast<double>(goal_states_) + 1.0);
    return g / f;
  }

  // The projection of `state` under `rule`, ignoring the bits of `exclude` (e.g. the command
  // bits, which say how the state was reached, not what follows). May be empty.
  State<W> project(const State<W>& state, const ProjectionRule& rule, const State<W>& exclude = {}) const {
    check(state);
    struct Candidate {
      std::size_t bit;
      double frequency, lift;
    };
    std::vector<Candidate> kept;
    for_each_bit(state & ~exclude, [&](std::size_t b) {
      const double f = frequency(b);
      if (f < rule.min_frequency || f > rule.max_frequency) return;
      const double l = (rule.min_lift > 0.0 || rule.by_lift) ? lift(b) : 1.0;
      if (l < rule.min_lift) return;
      kept.push_back({b, f, l});
    });
    State<W> out;
    if (rule.min_recurrence <= 0.0) {
      for (const Candidate& c : kept) out.set(c.bit);
      return out;
    }
    const bool by_lift = rule.by_lift;
    std::sort(kept.begin(), kept.end(), [by_lift](const Candidate& a, const Candidate& b) {
      const double ka = by_lift ? a.lift : a.frequency, kb = by_lift ? b.lift : b.frequency;
      if (ka != kb) return ka > kb;
      return a.bit < b.bit;
    });
    double recurrence = 1.0;
    for (const Candidate& c : kept) {
      if (recurrence * c.frequency < rule.min_recurrence) continue;
      recurrence *= c.frequency;
      out.set(c.bit);
    }
    return out;
  }

  void clear() {
    std::fill(counts_.begin(), counts_.end(), 0);
    std::fill(goal_counts_.begin(), goal_counts_.end(), 0);
    states_ = goal_states_ = 0;
    std::fill(interval_counts_.begin(), interval_counts_.end(), 0);
    std::fill(throughout_counts_.begin(), throughout_counts_.end(), 0);
    intervals_ = body_states_ = 0;
    body_any_.reset();
    body_all_.reset();
  }

  // Restores counts (e.g. from a saved agent). Throws std::invalid_argument if the sizes are
  // not n_bits or a count exceeds its total.
  void set_counts(std::uint64_t states, std::vector<std::uint64_t> counts, std::uint64_t goal_states,
                  std::vector<std::uint64_t> goal_counts) {
    if (counts.size() != n_bits_ || goal_counts.size() != n_bits_)
      throw std::invalid_argument("bit statistics: expected " + std::to_string(n_bits_) + " counts per table");
    for (std::size_t b = 0; b < n_bits_; ++b)
      if (counts[b] > states || goal_counts[b] > goal_states)
        throw std::invalid_argument("bit statistics: count of bit " + std::to_string(b) + " exceeds its total");
    states_ = states;
    goal_states_ = goal_states;
    counts_ = std::move(counts);
    goal_counts_ = std::move(goal_counts);
  }
  const std::vector<std::uint64_t>& counts() const { return counts_; }
  const std::vector<std::uint64_t>& goal_counts() const { return goal_counts_; }

  // Restores the goal intervals (e.g. from a saved agent). Throws std::invalid_argument if the
  // sizes are not n_bits, a bit is at or above n_bits, a throughout count exceeds its bit's
  // interval count or an interval count `intervals`, or the current interval is inconsistent
  // (bits set in all its states but not in any; bits with no state).
  void set_intervals(std::uint64_t intervals, std::vector<std::uint64_t> interval_counts,
                     std::vector<std::uint64_t> throughout_counts, std::uint64_t body_states,
                     const State<W>& body_any, const State<W>& body_all) {
    if (interval_counts.size() != n_bits_ || throughout_counts.size() != n_bits_)
      throw std::invalid_argument("bit statistics: expected " + std::to_string(n_bits_) + " interval counts");
    for (std::size_t b = 0; b < n_bits_; ++b)
      if (interval_counts[b] > intervals || throughout_counts[b] > interval_counts[b])
        throw std::invalid_argument("bit statistics: interval count of bit " + std::to_string(b) +
                                    " exceeds its total");
    check(body_any);
    if ((body_all & ~body_any).any())
      throw std::invalid_argument("bit statistics: the current interval has bits set throughout but never set");
    if (body_states == 0 && body_any.any())
      throw std::invalid_argument("bit statistics: the current interval has bits but no state");
    intervals_ = intervals;
    interval_counts_ = std::move(interval_counts);
    throughout_counts_ = std::move(throughout_counts);
    body_states_ = body_states;
    body_any_ = body_any;
    body_all_ = body_all;
  }
  const std::vector<std::uint64_t>& interval_counts() const { return interval_counts_; }
  const std::vector<std::uint64_t>& throughout_counts() const { return throughout_counts_; }

  // The whole state, for restore() (e.g. in a saved agent).
  BitStatisticsState saved() const {
    const auto as_signed = [](const std::vector<std::uint64_t>& v) {
      return SavedArray<std::int64_t>(std::vector<std::int64_t>(v.begin(), v.end()));
    };
    const auto bits = [&](const State<W>& s) {
      std::vector<bool> out(n_bits_);
      for (std::size_t b = 0; b < n_bits_; ++b) out[b] = s[b];
      return out;
    };
    BitStatisticsState s;
    s.n_bits = static_cast<std::int64_t>(n_bits_);
    s.states = static_cast<std::int64_t>(states_);
    s.goal_states = static_cast<std::int64_t>(goal_states_);
    s.counts = as_signed(counts_);
    s.goal_counts = as_signed(goal_counts_);
    s.intervals = static_cast<std::int64_t>(intervals_);
    s.interval_counts = as_signed(interval_counts_);
    s.throughout_counts = as_signed(throughout_counts_);
    s.interval_states = static_cast<std::int64_t>(body_states_);
    s.interval_any = bits(body_any_);
    s.interval_all = bits(body_all_);
    return s;
  }

  // Restores what saved() returned (e.g. read from a saved agent). Throws
  // std::invalid_argument naming the field ("BitStatistics.set_state: ...") for an n_bits other
  // than this object's, a negative total or count, an array of the wrong size, some but not all
  // of the interval fields, or counts that counting could not have produced (set_counts,
  // set_intervals). A refused state changes nothing.
  void restore(const BitStatisticsState& s) {
    const std::string where = "BitStatistics.set_state: ";
    if (s.n_bits != static_cast<std::int64_t>(n_bits_))
      throw std::invalid_argument(where + "n_bits " + std::to_string(s.n_bits) + " differs from this object's " +
                                  std::to_string(n_bits_));
    if (s.states < 0 || s.goal_states < 0) throw std::invalid_argument(where + "negative total");
    const auto read = [&](const SavedArray<std::int64_t>& a, const char* key) {
      if (!a.is_vector(n_bits_))
        throw std::invalid_argument(where + "'" + key + "' must be " + std::to_string(n_bits_) + " counts");
      std::vector<std::uint64_t> out(n_bits_);
      for (std::size_t b = 0; b < n_bits_; ++b) {
        if (a.values[b] < 0) throw std::invalid_argument(where + "negative count in '" + key + "'");
        out[b] = static_cast<std::uint64_t>(a.values[b]);
      }
      return out;
    };
    auto counts = read(s.counts, "counts");
    auto goal_counts = read(s.goal_counts, "goal_counts");
    const int present = int{s.intervals.has_value()} + int{s.interval_counts.has_value()} +
                        int{s.throughout_counts.has_value()} + int{s.interval_states.has_value()} +
                        int{s.interval_any.has_value()} + int{s.interval_all.has_value()};
    if (present != 0 && present != 6)
      throw std::invalid_argument(where + "the goal intervals need all of intervals, interval_counts, "
                                  "throughout_counts, interval_states, interval_any and interval_all");
    std::int64_t intervals = 0, interval_states = 0;
    std::vector<std::uint64_t> interval_counts(n_bits_, 0), throughout_counts(n_bits_, 0);
    State<W> interval_any, interval_all;
    if (present != 0) {
      intervals = *s.intervals;
      interval_states = *s.interval_states;
      if (intervals < 0 || interval_states < 0) throw std::invalid_argument(where + "negative total");
      interval_counts = read(*s.interval_counts, "interval_counts");
      throughout_counts = read(*s.throughout_counts, "throughout_counts");
      const auto bits = [&](const std::vector<bool>& v, const char* key) {
        if (v.size() != n_bits_)
          throw std::invalid_argument(where + "'" + key + "' must be a bool array of " + std::to_string(n_bits_));
        State<W> out;
        for (std::size_t b = 0; b < n_bits_; ++b)
          if (v[b]) out.set(b);
        return out;
      };
      interval_any = bits(*s.interval_any, "interval_any");
      interval_all = bits(*s.interval_all, "interval_all");
    }
    BitStatistics next(n_bits_);  // both parts checked before either is applied
    next.set_counts(static_cast<std::uint64_t>(s.states), std::move(counts), static_cast<std::uint64_t>(s.goal_states),
                    std::move(goal_counts));
    next.set_intervals(static_cast<std::uint64_t>(intervals), std::move(interval_counts), std::move(throughout_counts),
                       static_cast<std::uint64_t>(interval_states), interval_any, interval_all);
    *this = std::move(next);
  }

 private:
  void check(const State<W>& state) const {
    if (!fits_in<W>(state, n_bits_))
      throw std::invalid_argument("state has a bit set at or above n_bits = " + std::to_string(n_bits_));
  }

  template <class F>
  static void for_each_bit(const State<W>& state, F&& f) {
    const auto words = to_words<W>(state);
    for (std::size_t j = 0; j < words.size(); ++j)
      for (std::uint64_t w = words[j]; w; w &= w - 1) f(64 * j + detail::lowest_set_bit(w));
  }

  std::size_t n_bits_;
  std::uint64_t states_ = 0, goal_states_ = 0;
  std::vector<std::uint64_t> counts_, goal_counts_;
  std::uint64_t intervals_ = 0, body_states_ = 0;
  std::vector<std::uint64_t> interval_counts_, throughout_counts_;
  State<W> body_any_, body_all_;
};

namespace detail {
// Loop erasure on the projections `keys` of a history's states (erase_loops, below): the
// indices of the states kept, ascending. From a state whose projection recurs later (not in
// the last state, and never for an empty projection) the history jumps to the state after
// its last recurrence.
template <std::size_t W>
std::vector<std::size_t> kept_after_loop_erasure(const std::vector<State<W>>& keys) {
  const std::size_t n = keys.size();
  std::vector<std::size_t> out;
  out.reserve(n);
  std::size_t i = 0;
  while (i < n) {
    out.push_back(i);
    if (i + 1 >= n) break;
    std::size_t last = i;
    if (keys[i].any())
      for (std::size_t j = n - 2; j > i; --j)
        if (keys[j] == keys[i]) {
          last = j;
          break;
        }
    i = last + 1;
  }
  return out;
}
}  // namespace detail

// The projected tails of a goal-reaching history (oldest state first, the last one the goal
// state): for each start 0..h-2 the tail history[start..] with its first element projected
// (BitStatistics::project); tails whose projected first element is empty are left out (they
// would match every state). Later elements are kept whole: they carry the commands and the
// goal.
template <std::size_t W>
std::vector<std::vector<State<W>>> projected_tails(const std::vector<State<W>>& history,
                                                   const BitStatistics<W>& statistics, const ProjectionRule& rule,
                                                   const State<W>& exclude = {}) {
  rule.validate();
  std::vector<std::vector<State<W>>> out;
  for (std::size_t start = 0; start + 1 < history.size(); ++start) {
    std::vector<State<W>> tail(history.begin() + static_cast<std::ptrdiff_t>(start), history.end());
    tail.front() = statistics.project(tail.front(), rule, exclude);
    if (tail.front().none()) continue;
    out.push_back(std::move(tail));
  }
  return out;
}

// Loop erasure of a goal-reaching history (beyond the paper; docs/algorithm.md, "Loop
// erasure"): where the history comes back to a state it was in before (same projection under
// `rule`, ignoring `exclude`; a state whose projection is empty never counts as a return), the
// detour is cut: from the first visit the history continues with the state that followed the
// last visit (which holds the command issued there). In a world whose next state depends only
// on the projected state and the command this is a shorter route to the same goal; elsewhere
// it is a hypothesis the engine judges like any plan. The goal state (last) is never cut.
// Returns the kept states, oldest first; a history without returns comes back unchanged.
template <std::size_t W>
std::vector<State<W>> erase_loops(const std::vector<State<W>>& history, const BitStatistics<W>& statistics,
                                  const ProjectionRule& rule, const State<W>& exclude = {}) {
  rule.validate();
  std::vector<State<W>> keys(history.size());
  for (std::size_t i = 0; i < history.size(); ++i) keys[i] = statistics.project(history[i], rule, exclude);
  std::vector<State<W>> out;
  for (const std::size_t i : detail::kept_after_loop_erasure(keys)) out.push_back(history[i]);
  return out;
}

// The learning rule: adds the projected tails of `history` to `library` (an exact duplicate
// is reinforced). Returns the number of tails passed to library.add.
template <std::size_t W>
std::size_t add_projected_tails(SequenceLibrary<W>& library, const std::vector<State<W>>& history,
                                const BitStatistics<W>& statistics, const ProjectionRule& rule,
                                const State<W>& exclude = {}) {
  const auto tails = projected_tails(history, statistics, rule, exclude);
  for (const auto& tail : tails) library.add(tail);
  return tails.size();
}

// The learned projection's rule for one judged goal-reaching history, as the default agent
// applies it after the engine stores a history or a followed plan succeeds (docs/agent.md,
// "The default agent"). `begin`..`end` is the history, oldest first, its last state the goal
// state. The statistics' goal interval ends (end_interval). A history of fewer than 2 states is
// then ignored. Otherwise its states are counted
// (observe_goal_history); then, with `add_tails`, it is loop-erased (with `erase`; nothing more
// if fewer than 2 states are left) and its projected tails are added to `library`. Returns the
// number of tails passed to library.add.
//
// The statistics may have another width than the library (SW != W: the Python bindings keep
// their statistics at the widest width); the states cross between the two with
// resize_state, so the history must fit in the narrower one (a library's states fit in n_bits).
template <std::size_t W, std::size_t SW, class It>
std::size_t learn_from_goal_history(SequenceLibrary<W>& library, It begin, It end, BitStatistics<SW>& statistics,
                                    const ProjectionRule& rule, const State<SW>& exclude, bool add_tails,
                                    bool erase) {
  rule.validate();
  statistics.end_interval();
  std::vector<State<SW>> history;
  for (It it = begin; it != end; ++it) history.push_back(resize_state<SW>(*it));
  if (history.size() < 2) return 0;
  statistics.observe_goal_history(history.begin(), history.end());
  if (!add_tails) return 0;
  // Each state is projected once: the same projections serve the loop erasure and the tails'
  // first elements (as erase_loops then projected_tails would compute them).
  std::vector<State<SW>> keys(history.size());
  for (std::size_t i = 0; i < history.size(); ++i) keys[i] = statistics.project(history[i], rule, exclude);
  std::vector<std::size_t> kept;
  if (erase) {
    kept = detail::kept_after_loop_erasure(keys);
  } else {
    for (std::size_t i = 0; i < history.size(); ++i) kept.push_back(i);
  }
  std::size_t added = 0;
  std::vector<State<W>> tail;
  for (std::size_t start = 0; start + 1 < kept.size(); ++start) {
    if (keys[kept[start]].none()) continue;  // an empty first element would match every state
    tail.clear();
    tail.push_back(resize_state<W>(keys[kept[start]]));
    for (std::size_t k = start + 1; k < kept.size(); ++k) tail.push_back(resize_state<W>(history[kept[k]]));
    library.add(tail);
    ++added;
  }
  return added;
}

}  // namespace becca

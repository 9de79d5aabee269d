// The goal-group replay (beyond the paper; docs/algorithm.md, "Goal-group replay"): the Agent's
// keyword goal_replay, ported from python/becca_cpp/agent.py (issue 34), bit for bit.
//
// The bits of a goal mask belong to sensors (one-hot groups of bits: one of them is on in every
// state). Windows over those groups alone recur far more often than windows over whole states,
// so chained plans over them reach states never rewarded before. The replay keeps the last
// `history` states and where episodes began (reset); at a goal change it finds each goal bit's
// group from the bit-pair counts (CoActivation::one_hot_group; a bit whose group is not found
// stays alone), and if their union G differs from the last one replayed, every recurring window
// of the kept states over G (first element G, the others G and the command bits) goes to the
// library (becca::replay_windows). With set_view the engine's recording view becomes G too, and
// with hold_view the coarse recording view is held from then on. With scoped, the next goal
// change first drops the sequences lying within G and gives the recording back (to the coarse
// view, or the caller's recording view, or whole states), and a goal that an observed state
// satisfied while it was the goal (reached) replays nothing.
//
// The bit-pair counts are the coarse recording view's when there is one (shared), else the
// replay's own (own_counts: it then counts every state); either way the hooks take them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/agent/coarse_record_view.hpp"
#include "becca/core/co_activation.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/recorder.hpp"
#include "becca/core/saved_array.hpp"
#include "becca/core/state.hpp"

namespace becca::agent {

// The rule (the "learned" preset's, docs/lab/decisions/goal-replay.md; keyword goal_replay).
struct GoalReplayConfig {
  // States kept for the replay, 1 .. kMaxHistory (n_bits bits each, allocated at once).
  std::int64_t history = 8192;
  // Search nodes per goal bit for its one-hot group, 1 .. 2**31 - 1.
  std::int64_t node_budget = 100000;
  // The engine records over G from the replay on.
  bool set_view = true;
  // ... and the coarse recording view's updates leave that view in place (measured: docs/lab/rounds/round08.md).
  bool hold_view = true;
  // The next goal change undoes the replay, and a goal reached before replays nothing
  // (measured: docs/lab/rounds/round08.md).
  bool scoped = true;

  static constexpr std::int64_t kMaxHistory = std::int64_t{1} << 20;

  // std::invalid_argument naming the field ("goal_replay['history']: ...") unless valid.
  void validate() const;
};

// The saved form of a GoalReplay: the agent file's "goal_replay" part (Python's
// GoalReplay.get_state() dict, one entry per field; with own counts also "counts", the
// CoActivation's state). The kept states are packed as numpy.packbits does (rows of
// (n_bits + 7) / 8 bytes). As read, because a file is hostile input: GoalReplay::check()
// and restore() check every field. `typed` false: the saved array had another dtype (its
// shape is kept for the message; the shape {kNoArray}: it was no array at all).
struct GoalReplayState {
  static constexpr std::size_t kNoArray = static_cast<std::size_t>(-1);

  std::int64_t seen = 0;                 // states observed, 0 .. 2**62
  SavedArray<std::uint8_t> states;       // the kept states, oldest first: min(seen, history) x row
  bool states_typed = true;              // uint8
  SavedArray<bool> starts;               // their episode-start flags: min(seen, history)
  bool starts_typed = true;              // bool
  bool next_starts = true;               // the next state begins an episode
  std::optional<std::vector<bool>> view;  // the last G replayed (n_bits), or none
  bool coarse_held = false;              // the coarse recording view is held (only with one)
  std::vector<SavedArray<bool>> reached;  // scoped: the goals reached, each (k, n_bits) masks
  std::optional<bool> goal_reached;      // the current goal is among them (none: unknown)
};

template <std::size_t W>
class GoalReplay {
 public:
  static constexpr std::size_t kMaxReached = 256;  // goals remembered as reached (scoped), the most recent

  // Throws std::invalid_argument for an invalid config, n_bits outside 1..W or a command bit at
  // or above n_bits.
  GoalReplay(const GoalReplayConfig& config, std::size_t n_bits, const State<W>& command_mask, bool own_counts)
      : config_(config), n_bits_(n_bits), command_mask_(command_mask), own_counts_(own_counts) {
    config.validate();
    if (n_bits < 1 || n_bits > W)
      throw std::invalid_argument("goal_replay: n_bits must be from 1 to " + std::to_string(W) + ", got " +
                                  std::to_string(n_bits));
    if (!fits_in<W>(command_mask, n_bits))
      throw std::invalid_argument("goal_replay: a command bit is set at or above n_bits = " + std::to_string(n_bits));
    states_.assign(static_cast<std::size_t>(config.history), State<W>{});
    starts_.assign(static_cast<std::size_t>(config.history), false);
  }

  const GoalReplayConfig& config() const { return config_; }
  std::size_t n_bits() const { return n_bits_; }
  const State<W>& command_mask() const { return command_mask_; }
  bool own_counts() const { return own_counts_; }
  std::uint64_t seen() const { return seen_; }
  bool next_starts() const { return next_starts_; }
  // The last G replayed, or nullopt.
  const std::optional<State<W>>& view() const { return view_; }
  // With scoped: the goals (their masks) an observed state satisfied, oldest first.
  const std::vector<std::vector<State<W>>>& reached() const { return reached_; }
  // Whether the current goal is among them (nullopt: not yet known).
  std::optional<bool> goal_reached() const { return goal_reached_; }

  // A recording view given by the caller (record_view), restored on leaving a replay's view.
  void set_base_view(const std::optional<RecordingView<W>>& view) { base_view_ = view; }

  // Before engine.observe: keep `state` (and count it, with own counts).
  void before_observe(CoActivation<W>& counts, const State<W>& state) {
    const std::size_t i = static_cast<std::size_t>(seen_ % states_.size());
    states_[i] = state;
    starts_[i] = next_starts_;
    next_starts_ = false;
    ++seen_;
    if (own_counts_) counts.observe(state);
  }

  // An episode ends: no replayed window spans this point.
  void reset() { next_starts_ = true; }

  // After engine.observe, with scoped: note the goal (`masks`) as reached once `state`
  // satisfies it.
  void after_observe(const State<W>& state, const std::vector<State<W>>& masks) {
    if (!config_.scoped || goal_reached_.value_or(false)) return;
    for (const auto& m : masks)
      if ((state & m) == m) {
        reached_.push_back(masks);
        if (reached_.size() > kMaxReached) reached_.erase(reached_.begin());
        goal_reached_ = true;
        return;
      }
  }

  // Whether `masks` (in this order) is among the goals reached.
  bool was_reached(const std::vector<State<W>>& masks) const {
    return std::find(reached_.begin(), reached_.end(), masks) != reached_.end();
  }

  // The kept states, oldest first, and their episode-start flags.
  std::pair<std::vector<State<W>>, std::vector<bool>> recent() const {
    const std::size_t size = states_.size();
    const std::size_t kept = static_cast<std::size_t>(std::min<std::uint64_t>(seen_, size));
    std::vector<State<W>> states;
    std::vector<bool> starts;
    states.reserve(kept);
    const std::size_t first = seen_ <= size ? 0 : static_cast<std::size_t>(seen_ % size);
    for (std::size_t k = 0; k < kept; ++k) {
      const std::size_t i = (first + k) % size;
      states.push_back(states_[i]);
      starts.push_back(starts_[i]);
    }
    return {std::move(states), std::move(starts)};
  }

  // G: the union of the one-hot groups of the non-command bits set in `masks` (a goal bit
  // whose group is not found counts alone).
  State<W> groups(const CoActivation<W>& counts, const std::vector<State<W>>& masks) const {
    State<W> any;
    for (const auto& m : masks) any |= m;
    any &= ~command_mask_;
    State<W> view;
    for (std::size_t bit = 0; bit < n_bits_; ++bit) {
      if (!any[bit] || view[bit]) continue;
      for (std::size_t b : counts.one_hot_group(bit, command_mask_, static_cast<std::size_t>(config_.node_budget)))
        view.set(b);
      view.set(bit);
    }
    return view;
  }

  // The replay for a new goal (`masks`); returns the number of windows added (0 before two
  // states were kept, or if G is empty or the last one replayed). `coarse`: the coarse
  // recording view whose counts `counts` are, or nullptr.
  template <std::size_t EW>
  std::size_t on_goal(CoActivation<W>& counts, const std::vector<State<W>>& masks, Engine<EW>& engine,
                      CoarseRecordingView<W>* coarse) {
    if (engine.n_bits() != n_bits_ || counts.n_bits() != n_bits_)
      throw std::invalid_argument("goal_replay: the engine has n_bits = " + std::to_string(engine.n_bits()) +
                                  ", the counts " + std::to_string(counts.n_bits()) + ", the replay " +
                                  std::to_string(n_bits_));
    if (config_.scoped) {
      if (view_) leave(counts, engine, coarse);
      goal_reached_ = was_reached(masks);
      if (*goal_reached_) return 0;  // reached before: its own plans are stored; a replay would crowd them
    }
    if (seen_ < 2) return 0;  // nothing to replay, and no counts to find groups from
    const State<W> view = groups(counts, masks);
    if (view.none() || (view_ && *view_ == view)) return 0;
    view_ = view;
    const std::size_t max_length = engine.library().max_length();
    const std::size_t recorded = engine.recording_params().max_window;
    const std::size_t max_window = std::min(recorded ? recorded : max_length, max_length);
    const auto [states, starts] = recent();
    std::size_t added = 0;
    const State<EW> first = resize_state<EW>(view), rest = resize_state<EW>(view | command_mask_);
    if (max_window >= 2 && !states.empty()) {
      std::vector<State<EW>> stream;
      stream.reserve(states.size());
      for (const auto& s : states) stream.push_back(resize_state<EW>(s));
      added = replay_windows<EW>(stream, starts, first, rest, max_window, engine.recording_params().recurrence_threshold,
                                 engine.library());
    }
    if (config_.set_view) {
      set_view(engine, first, rest);
      if (config_.hold_view && coarse != nullptr) coarse->set_held(true);
    }
    return added;
  }

  // The whole state, for restore() (`coarse_held`: the coarse view's flag, which it holds).
  GoalReplayState saved(bool coarse_held) const {
    GoalReplayState s;
    const auto [states, starts] = recent();
    const std::size_t row = (n_bits_ + 7) / 8;
    s.seen = static_cast<std::int64_t>(seen_);
    s.states.shape = {states.size(), row};
    for (const auto& state : states)
      for (std::size_t j = 0; j < row; ++j) {
        std::uint8_t byte = 0;
        for (std::size_t k = 0; k < 8 && 8 * j + k < n_bits_; ++k)
          if (state[8 * j + k]) byte |= static_cast<std::uint8_t>(0x80u >> k);
        s.states.values.push_back(byte);
      }
    s.starts = SavedArray<bool>(starts);
    s.next_starts = next_starts_;
    if (view_) s.view = bits_of(*view_);
    s.coarse_held = coarse_held;
    for (const auto& masks : reached_) {
      SavedArray<bool> a({masks.size(), n_bits_}, {});
      for (const auto& m : masks) {
        const auto b = bits_of(m);
        a.values.insert(a.values.end(), b.begin(), b.end());
      }
      s.reached.push_back(std::move(a));
    }
    s.goal_reached = goal_reached_;
    return s;
  }

  // The checks of restore(), without restoring (for a caller that restores the counts between
  // the two). `has_coarse`: a coarse recording view is attached (coarse_held needs one).
  // Throws std::invalid_argument naming the field ("goal_replay: ...") for a seen outside
  // 0 .. 2**62, kept states or flags not min(seen, history) (packed uint8 rows, bool flags), a
  // state or view with a bit at or above n_bits, a view not n_bits long, coarse_held without a
  // coarse view, or a reached goal not (k, n_bits) masks.
  void check(const GoalReplayState& s, bool has_coarse) const { (void)restored(s, has_coarse); }

  // Restores what saved() returned, after the checks of check(). Changes nothing when it throws.
  void restore(const GoalReplayState& s, bool has_coarse) {
    auto r = restored(s, has_coarse);
    set_state(r.states, r.starts, r.seen, s.next_starts, r.view, std::move(r.reached), s.goal_reached);
  }

  // Restores a saved state (see the binding for its checks): the kept states, oldest first, and
  // their flags (at most `history`, and exactly min(seen, history)), the states seen, the flag
  // of the next state, the last G, the goals reached (the last kMaxReached kept) and whether
  // the current goal is among them. Throws std::invalid_argument (and changes nothing) for
  // states that do not fit.
  void set_state(const std::vector<State<W>>& states, const std::vector<bool>& starts, std::uint64_t seen,
                 bool next_starts, const std::optional<State<W>>& view, std::vector<std::vector<State<W>>> reached,
                 std::optional<bool> goal_reached) {
    const std::size_t size = states_.size();
    const std::size_t kept = static_cast<std::size_t>(std::min<std::uint64_t>(seen, size));
    if (states.size() != kept || starts.size() != kept)
      throw std::invalid_argument("goal_replay: expected " + std::to_string(kept) + " kept states and flags");
    for (const auto& s : states)
      if (!fits_in<W>(s, n_bits_))
        throw std::invalid_argument("goal_replay: a kept state has a bit set at or above n_bits = " +
                                    std::to_string(n_bits_));
    if (view && !fits_in<W>(*view, n_bits_))
      throw std::invalid_argument("goal_replay: 'view' has a bit set at or above n_bits");
    if (reached.size() > kMaxReached) reached.erase(reached.begin(), reached.end() - kMaxReached);
    std::fill(states_.begin(), states_.end(), State<W>{});
    std::fill(starts_.begin(), starts_.end(), false);
    for (std::size_t k = 0; k < kept; ++k) {
      const std::size_t i = static_cast<std::size_t>((seen - kept + k) % size);
      states_[i] = states[k];
      starts_[i] = starts[k];
    }
    seen_ = seen;
    next_starts_ = next_starts;
    view_ = view;
    reached_ = std::move(reached);
    goal_reached_ = goal_reached;
  }

 private:
  struct Restored {
    std::uint64_t seen = 0;
    std::vector<State<W>> states;
    std::vector<bool> starts;
    std::optional<State<W>> view;
    std::vector<std::vector<State<W>>> reached;
  };

  std::vector<bool> bits_of(const State<W>& s) const {
    std::vector<bool> out(n_bits_);
    for (std::size_t b = 0; b < n_bits_; ++b) out[b] = s[b];
    return out;
  }

  Restored restored(const GoalReplayState& s, bool has_coarse) const {
    constexpr std::uint64_t kMaxCounter = std::uint64_t{1} << 62;
    const std::string where = "goal_replay: ";
    if (s.seen < 0 || static_cast<std::uint64_t>(s.seen) > kMaxCounter)
      throw std::invalid_argument(where + "'seen' must be an int from 0 to " + std::to_string(kMaxCounter) + ", got " +
                                  std::to_string(s.seen));
    Restored r;
    r.seen = static_cast<std::uint64_t>(s.seen);
    const std::size_t kept = static_cast<std::size_t>(std::min<std::uint64_t>(r.seen, states_.size()));
    const std::size_t row = (n_bits_ + 7) / 8;
    const auto shape = [](const std::vector<std::size_t>& sh) {
      if (sh == std::vector<std::size_t>{GoalReplayState::kNoArray}) return std::string("?");
      std::string out = "(";
      for (std::size_t i = 0; i < sh.size(); ++i) out += std::to_string(sh[i]) + (sh.size() == 1 || i + 1 < sh.size() ? "," : "");
      return out + ")";
    };
    if (!(s.states_typed && s.states.is_matrix(kept, row) && s.starts_typed && s.starts.is_vector(kept)))
      throw std::invalid_argument(where + "expected " + std::to_string(kept) + " kept states (" + std::to_string(kept) +
                                  " x " + std::to_string(row) + " uint8, bits packed) and " + std::to_string(kept) +
                                  " flags, got arrays of shape " + shape(s.states.shape) + " and " +
                                  shape(s.starts.shape));
    r.states.assign(kept, State<W>{});
    for (std::size_t i = 0; i < kept; ++i)
      for (std::size_t j = 0; j < row; ++j)
        for (std::size_t k = 0; k < 8; ++k)
          if (s.states.values[i * row + j] & (0x80u >> k)) {
            if (8 * j + k >= n_bits_)
              throw std::invalid_argument(where + "a kept state has a bit set at or above n_bits = " +
                                          std::to_string(n_bits_));
            r.states[i].set(8 * j + k);
          }
    r.starts = s.starts.values;
    if (s.view) {
      if (s.view->size() != n_bits_)
        throw std::invalid_argument(where + "'view' must be None or a bool array of " + std::to_string(n_bits_));
      State<W> v;
      for (std::size_t b = 0; b < n_bits_; ++b)
        if ((*s.view)[b]) v.set(b);
      r.view = v;
    }
    if (s.coarse_held && !has_coarse)
      throw std::invalid_argument(where +
                                  "'coarse_held' must be True or False (True only with a coarse recording view)");
    for (const auto& a : s.reached) {
      if (a.shape.size() != 2 || !a.is_matrix(a.shape[0], n_bits_))
        throw std::invalid_argument(where + "'reached' must be a list of (masks, " + std::to_string(n_bits_) +
                                    ") bool arrays");
      std::vector<State<W>> masks(a.shape[0]);
      for (std::size_t i = 0; i < a.shape[0]; ++i)
        for (std::size_t b = 0; b < n_bits_; ++b)
          if (a.values[i * n_bits_ + b]) masks[i].set(b);
      r.reached.push_back(std::move(masks));
    }
    return r;
  }

  template <std::size_t EW>
  void set_view(Engine<EW>& engine, const State<EW>& first, const State<EW>& rest) const {
    if (!engine.recording_params().enabled)
      throw std::invalid_argument("goal_replay: needs continual recording (record=True)");
    engine.set_recording_view(first, rest);
  }

  // Scoped: undo the last replay's view: drop the windows lying within it and give the
  // recording back to the coarse view, or to the caller's record_view, or to whole states.
  template <std::size_t EW>
  void leave(CoActivation<W>& counts, Engine<EW>& engine, CoarseRecordingView<W>* coarse) {
    const State<W> view = *view_;
    view_.reset();
    engine.library().remove_within(resize_state<EW>(view), resize_state<EW>(view | command_mask_));
    if (coarse != nullptr) {
      coarse->set_held(false);
      coarse->update(counts, engine);
    } else if (base_view_) {
      set_view(engine, resize_state<EW>(base_view_->first), resize_state<EW>(base_view_->rest));
    } else if (engine.recording_view() != nullptr) {
      engine.clear_recording_view();
    }
  }

  GoalReplayConfig config_;
  std::size_t n_bits_;
  State<W> command_mask_;
  bool own_counts_;
  std::vector<State<W>> states_;  // a ring of `history` states
  std::vector<bool> starts_;
  std::uint64_t seen_ = 0;     // states observed so far (the ring holds the last `history`)
  bool next_starts_ = true;    // the next state begins an episode
  std::optional<State<W>> view_;
  std::vector<std::vector<State<W>>> reached_;
  std::optional<bool> goal_reached_;
  std::optional<RecordingView<W>> base_view_;
};

}  // namespace becca::agent

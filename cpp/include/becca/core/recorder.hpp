// Continual recording: an engine mode beside goal-triggered storage (docs/algorithm.md,
// "Continual recording"). The paper stores only "the sequence of events leading up to the
// goal" (II.B); with recording on, windows of the observed stream that recur are stored too,
// so the library also learns the routine transitions of the World, which chained plans
// (chain_search.hpp) join into longer routes.
//
// Policy, at each observed state (the engine's history holds the last N states, newest last):
//   for each window length L = 2 .. min(N, max_window, history size), the window = the last L states;
//   windows whose first element is empty are skipped (they would match every state);
//   the window's 64-bit hash is counted in a bounded candidate table (count, last-seen step);
//   when its count reaches recurrence_threshold the window is added to the library
//   (SequenceLibrary::add: a duplicate reinforces the stored copy) and the candidate is
//   removed, so the next threshold sightings add (reinforce) it again.
// The table is bounded: when full, the least recently seen candidate is forgotten; with
// forget_after = F > 0, a candidate not seen for more than F steps is dropped.
//
// Recording view (optional; set_view): the window is recorded over projections of the
// observed states, `first` masking its first element and `rest` masking the others. The
// hash is built from the masked states, so windows whose projections agree are sightings of
// one candidate. An Agent uses it to record the part of the state that recurs (e.g. coarse
// joint angles plus the command bits, with the command bits dropped from the first element:
// they say how that state was reached, not what follows it). Without a view the windows are
// the observed states as they are.
//
// Cost per step: N - 1 window hashes built incrementally (N state hashes of W/64 words each),
// N - 1 lookups in a flat hash table, O(1) moves in an index-linked LRU list kept in one array
// (nothing is allocated once the table is full); plus, for each window reaching the
// threshold, one library add (a content hash, a duplicate lookup, an index insert; at library
// capacity also an eviction, O(log n) through the library's weight order). Memory:
// candidate_capacity entries of about 64 bytes.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/core/flat_index.hpp"
#include "becca/core/sequence_library.hpp"
#include "becca/core/state.hpp"

namespace becca {

// Parameters of continual recording. None come from the paper (which has no recording); the
// defaults (docs/algorithm.md, "Continual recording") are chosen so a window is trusted
// once it has recurred and the table stays small next to a library.
struct RecordingParams {
  // Off by default: the engine then behaves exactly as without recording.
  bool enabled = false;
  // Sightings of a window (count) after which it is added to the library. >= 1; 1 stores
  // every window at every step. Default 2: a window is trusted once it is seen again.
  std::size_t recurrence_threshold = 2;
  // Most candidate windows tracked (count), 1..2^31. When full, the least recently seen one is
  // forgotten. Default 4096 (about 256 KiB).
  std::size_t candidate_capacity = 4096;
  // Steps (observes) after which an unseen candidate is dropped: a candidate last seen at step
  // s is gone at step s + forget_after + 1. Default 0 = never.
  std::uint64_t forget_after = 0;
  // Longest window recorded, in states: windows of 2..min(max_window, N). Default 0 = N
  // (max_length), else 2..kMaxSequenceLength. Lets goal-triggered storage keep long sequences
  // (e.g. N = 16) while the routine moves are recorded as short ones, which recur more and
  // chain more finely.
  std::size_t max_window = 0;

  // Throws std::invalid_argument naming the first invalid parameter.
  void validate() const {
    if (recurrence_threshold < 1)
      throw std::invalid_argument("recurrence_threshold must be >= 1, got " + std::to_string(recurrence_threshold));
    if (candidate_capacity < 1 || candidate_capacity > (std::size_t{1} << 31))
      throw std::invalid_argument("candidate_capacity must be between 1 and 2^31, got " +
                                  std::to_string(candidate_capacity));
    if (max_window == 1 || max_window > kMaxSequenceLength)
      throw std::invalid_argument("max_window must be 0 (= max_length) or 2.." + std::to_string(kMaxSequenceLength) +
                                  ", got " + std::to_string(max_window));
  }

  bool operator==(const RecordingParams& o) const {
    return enabled == o.enabled && recurrence_threshold == o.recurrence_threshold &&
           candidate_capacity == o.candidate_capacity && forget_after == o.forget_after &&
           max_window == o.max_window;
  }
  bool operator!=(const RecordingParams& o) const { return !(*this == o); }
};

// Which bits of the observed states a recorded window keeps (see the policy above).
template <std::size_t W>
struct RecordingView {
  State<W> first;  // bits kept in a window's first element (at least one set)
  State<W> rest;   // bits kept in its other elements

  bool operator==(const RecordingView& o) const { return first == o.first && rest == o.rest; }
  bool operator!=(const RecordingView& o) const { return !(*this == o); }
};

namespace detail {
template <std::size_t W>
class EngineCodec;  // persistence.hpp
}

// The candidate table and the recording rule. Owned by an Engine; usable on its own with any
// history and library.
template <std::size_t W>
class Recorder {
 public:
  // One tracked window: the hash of its states (and length), sightings, last step seen.
  struct Candidate {
    std::uint64_t hash = 0;
    std::uint64_t count = 0;
    std::uint64_t last_seen = 0;
  };

  // Throws std::invalid_argument on a bad parameter.
  explicit Recorder(RecordingParams params = {}) : params_(params) { params_.validate(); }

  const RecordingParams& params() const { return params_; }
  // Observes seen by observe() (the step counter the table's last_seen refers to).
  std::uint64_t step() const { return step_; }
  // New sequences the recorder has added to a library (reinforced duplicates not counted).
  std::uint64_t recorded() const { return recorded_; }
  std::size_t candidate_count() const { return count_; }
  // The table, least recently seen first.
  std::vector<Candidate> candidates() const {
    std::vector<Candidate> out;
    out.reserve(count_);
    for (std::uint32_t i = tail_; i != kNil; i = nodes_[i].prev) out.push_back(nodes_[i].candidate);
    return out;
  }

  // Applies the recording rule for one new state; `history` holds the last observed states,
  // oldest first, the new one last. Returns the number of new sequences added to `library`.
  // Does nothing when recording is disabled.
  std::size_t observe(const std::deque<State<W>>& history, SequenceLibrary<W>& library) {
    if (!params_.enabled) return 0;
    saturating_increment(step_);  // saturates at kMaxCount (2^63 - 1 observes), as files require
    forget_stale();
    std::size_t longest = std::min(history.size(), library.max_length());
    if (params_.max_window != 0) longest = std::min(longest, params_.max_window);
    std::size_t added = 0;
    // rest_hash covers the window's elements after the first (masked by view_->rest); without
    // a view both masks are "everything" and the two hashes coincide, as before views existed.
    std::uint64_t rest_hash = 0;
    for (std::size_t length = 1; length <= longest; ++length) {
      const State<W>& observed = history[history.size() - length];
      const State<W> first = view_ ? (observed & view_->first) : observed;
      const std::uint64_t hash = extend_hash(rest_hash, first, length);
      rest_hash = view_ ? extend_hash(rest_hash, observed & view_->rest, length) : hash;
      if (length < 2 || first.none()) continue;
      if (!count_sighting(hash)) continue;
      std::vector<State<W>> window(history.end() - static_cast<std::ptrdiff_t>(length), history.end());
      if (view_) {
        window.front() = first;
        for (std::size_t i = 1; i < window.size(); ++i) window[i] &= view_->rest;
      }
      if (library.add(window).inserted) {
        saturating_increment(recorded_);
        ++added;
      }
    }
    return added;
  }

  // The recording view, or nullptr when windows keep the whole observed states.
  const RecordingView<W>* view() const { return view_ ? &*view_ : nullptr; }
  // Records windows over projections from now on (see the policy above); clears the
  // candidate table, whose counts were of other projections. Throws std::invalid_argument if
  // `first` has no bit set (no window could be recorded).
  void set_view(const RecordingView<W>& view) {
    if (view.first.none()) throw std::invalid_argument("the recording view's first-element mask has no bit set");
    view_ = view;
    clear_candidates();
  }
  // Back to whole states; clears the candidate table.
  void clear_view() {
    view_.reset();
    clear_candidates();
  }

  // Forgets every candidate (the step counter and recorded count are kept).
  void clear_candidates() {
    nodes_.clear();
    free_.clear();
    head_ = tail_ = kNil;
    count_ = 0;
    by_hash_.clear();
  }

 private:
  friend class detail::EngineCodec<W>;

  // The LRU list: candidates in nodes_, linked by index, most recently seen at head_; slots
  // of removed candidates are reused (free_).
  static constexpr std::uint32_t kNil = ~std::uint32_t{0};
  struct Node {
    Candidate candidate;
    std::uint32_t prev = kNil;  // towards the most recent
    std::uint32_t next = kNil;  // towards the least recent
  };

  // Hash of the window of the last `length` states from that of the last length - 1: the
  // older state is folded in front, with the length, so windows of different lengths or
  // orders differ. Two distinct windows share a hash with probability about 2^-64 per pair;
  // a collision only merges two candidates' counts (the window added is always a real one).
  static std::uint64_t extend_hash(std::uint64_t hash, const State<W>& older, std::size_t length) {
    std::uint64_t h = mix64(hash + 0x9E3779B97F4A7C15ull * length);
    for (const std::uint64_t word : to_words<W>(older)) h = mix64(h ^ word);
    return h;
  }

  void forget_stale() {
    if (params_.forget_after == 0) return;
    while (tail_ != kNil && step_ - nodes_[tail_].candidate.last_seen > params_.forget_after) remove(tail_);
  }

  // Counts one sighting of `hash`; returns true when it reached the threshold (the candidate
  // is then removed: its window goes to the library).
  bool count_sighting(std::uint64_t hash) {
    const std::uint64_t found = by_hash_.find(hash);
    if (found != detail::U64Map::kEmpty) {
      const auto i = static_cast<std::uint32_t>(found);
      Candidate& c = nodes_[i].candidate;
      if (++c.count >= params_.recurrence_threshold) {
        remove(i);
        return true;
      }
      c.last_seen = step_;
      unlink(i);
      link_front(i);
      return false;
    }
    if (params_.recurrence_threshold <= 1) return true;  // threshold 1: store at once
    if (count_ >= params_.candidate_capacity) remove(tail_);
    push_front(Candidate{hash, 1, step_});
    return false;
  }

  bool has_candidate(std::uint64_t hash) const { return by_hash_.find(hash) != detail::U64Map::kEmpty; }

  // Adds a candidate as the most recently seen one (its hash must not be in the table).
  void push_front(const Candidate& c) {
    std::uint32_t i;
    if (free_.empty()) {
      i = static_cast<std::uint32_t>(nodes_.size());
      nodes_.emplace_back();
    } else {
      i = free_.back();
      free_.pop_back();
    }
    nodes_[i].candidate = c;
    link_front(i);
    by_hash_.insert(c.hash, i);
    ++count_;
  }

  void remove(std::uint32_t i) {
    unlink(i);
    by_hash_.erase(nodes_[i].candidate.hash, i);
    free_.push_back(i);
    --count_;
  }

  void unlink(std::uint32_t i) {
    Node& n = nodes_[i];
    if (n.prev != kNil) nodes_[n.prev].next = n.next;
    else head_ = n.next;
    if (n.next != kNil) nodes_[n.next].prev = n.prev;
    else tail_ = n.prev;
    n.prev = n.next = kNil;
  }

  void link_front(std::uint32_t i) {
    Node& n = nodes_[i];
    n.prev = kNil;
    n.next = head_;
    if (head_ != kNil) nodes_[head_].prev = i;
    head_ = i;
    if (tail_ == kNil) tail_ = i;
  }

  RecordingParams params_;
  std::optional<RecordingView<W>> view_;
  std::uint64_t step_ = 0;
  std::uint64_t recorded_ = 0;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> free_;
  std::uint32_t head_ = kNil, tail_ = kNil;
  std::size_t count_ = 0;
  detail::U64Map by_hash_;  // candidate hash -> index in nodes_
};

// Replaying a stream over a view (beyond the paper; docs/algorithm.md, "Goal-group replay"):
// the windows that the recording rule above would have stored from `stream` (oldest first)
// with the view (first, rest), had it recorded over that view all along and never forgotten a
// candidate. `episode_starts` is empty or holds one flag per state, true where an episode
// begins (the engine's history is reset there, so no window spans it). For each state in turn,
// for each window length 2..max_window in turn (within its episode), the window ending at that
// state is masked (`first` on its first element, `rest` on the others); a
// window whose first element is empty is skipped; otherwise its sighting is counted, keyed by
// its masked contents (no hash collisions), and at `threshold` sightings `add(window)` is called
// and its count starts again. Returns the number of add calls. Cost: O(|stream| x max_window)
// window builds and hash-map lookups; memory: one entry per distinct window. Throws
// std::invalid_argument for max_window < 2, threshold < 1, or episode_starts of another size.
template <std::size_t W, class Add>
std::size_t replay_windows(const std::vector<State<W>>& stream, const std::vector<bool>& episode_starts,
                           const State<W>& first, const State<W>& rest, std::size_t max_window,
                           std::size_t threshold, Add&& add) {
  if (max_window < 2) throw std::invalid_argument("max_window must be >= 2, got " + std::to_string(max_window));
  if (threshold < 1) throw std::invalid_argument("threshold must be >= 1, got " + std::to_string(threshold));
  if (!episode_starts.empty() && episode_starts.size() != stream.size())
    throw std::invalid_argument("episode_starts: " + std::to_string(episode_starts.size()) + " flags for " +
                                std::to_string(stream.size()) + " states");
  struct WordsHash {
    std::size_t operator()(const std::vector<std::uint64_t>& words) const {
      std::uint64_t h = words.size();
      for (const std::uint64_t w : words) h = mix64(h ^ w);
      return static_cast<std::size_t>(h);
    }
  };
  constexpr std::size_t kWords = (W + 63) / 64;
  std::unordered_map<std::vector<std::uint64_t>, std::size_t, WordsHash> sightings;
  std::vector<State<W>> window;
  std::vector<std::uint64_t> key;
  std::size_t adds = 0;
  std::size_t episode = 0;  // index of the current episode's first state
  for (std::size_t t = 0; t < stream.size(); ++t) {
    if (!episode_starts.empty() && episode_starts[t]) episode = t;
    for (std::size_t length = 2; length <= max_window && length <= t + 1 - episode; ++length) {
      const std::size_t start = t + 1 - length;
      const State<W> head = stream[start] & first;
      if (head.none()) continue;
      window.assign(1, head);
      for (std::size_t i = start + 1; i <= t; ++i) window.push_back(stream[i] & rest);
      key.clear();
      key.reserve(length * kWords);
      for (const State<W>& s : window) {
        const auto words = to_words<W>(s);
        key.insert(key.end(), words.begin(), words.end());
      }
      std::size_t& count = sightings[key];
      if (++count < threshold) continue;
      count = 0;
      add(static_cast<const std::vector<State<W>>&>(window));
      ++adds;
    }
  }
  return adds;
}

// The same into a library: each window is SequenceLibrary::add-ed (a window already stored is
// reinforced). Throws std::invalid_argument also for max_window above the library's max_length.
template <std::size_t W>
std::size_t replay_windows(const std::vector<State<W>>& stream, const std::vector<bool>& episode_starts,
                           const State<W>& first, const State<W>& rest, std::size_t max_window,
                           std::size_t threshold, SequenceLibrary<W>& library) {
  if (max_window > library.max_length())
    throw std::invalid_argument("max_window " + std::to_string(max_window) + " exceeds the library's max_length " +
                                std::to_string(library.max_length()));
  return replay_windows<W>(stream, episode_starts, first, rest, max_window, threshold,
                           [&](const std::vector<State<W>>& window) { library.add(window); });
}

extern template class Recorder<64>;
extern template class Recorder<256>;
extern template class Recorder<1024>;

}  // namespace becca

// Co-activation counts and the coarse recording view (beyond the paper; docs/algorithm.md,
// "Coarse recording view").
//
// Continual recording stores windows of the stream that recur. Over whole states of a world
// that senses one quantity at several resolutions (the arm: each joint angle in 10-degree and
// in 2-degree bins), windows rarely recur, because the finest bins rarely repeat. The coarse
// view leaves out every bit that only refines a coarser bit of the same state, found from the
// data alone: bit a refines bit b when b is on in every observed state where a is on (and b
// is on more often), and b is covered by its refiners, i.e. they are never on together and
// their counts add up to b's, so b is exactly the union of its finer bins. A thermometer code
// ("x > 0.2" is on whenever "x > 0.3" is) is not a refinement in this sense: the finer bit
// does not cover the coarser one, and both stay.
//
// The same counts also find a bit's one-hot group (one_hot_group): the bins of the sensor the
// bit belongs to, used by the goal-group replay (docs/algorithm.md, "Goal-group replay").
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "becca/core/sequence_library.hpp"  // detail::lowest_set_bit
#include "becca/core/saved_array.hpp"
#include "becca/core/state.hpp"

namespace becca {

// The saved form of CoActivation: the agent file's "co_activation" part (Python's
// CoActivation.get_state() dict, one entry per field). Signed and as read: restore() checks it.
struct CoActivationState {
  std::int64_t n_bits = 0;
  std::int64_t states = 0;          // states observed
  SavedArray<std::int64_t> pairs;   // n_bits x n_bits: entry [a, b] counts states with both set
};

template <std::size_t W>
class CoActivation {
 public:
  // Throws std::invalid_argument unless 1 <= n_bits <= W. Holds n_bits^2 counters.
  explicit CoActivation(std::size_t n_bits = W) : n_bits_(n_bits) {
    if (n_bits < 1 || n_bits > W)
      throw std::invalid_argument("n_bits must be between 1 and " + std::to_string(W) + ", got " +
                                  std::to_string(n_bits));
    pairs_.assign(n_bits * n_bits, 0);
  }

  std::size_t n_bits() const { return n_bits_; }
  // States observed so far.
  std::uint64_t states() const { return states_; }
  // States in which `bit` was set.
  std::uint64_t count(std::size_t bit) const { return together(bit, bit); }
  // States in which both bits were set. Throws std::out_of_range for a bit at or above n_bits.
  std::uint64_t together(std::size_t a, std::size_t b) const {
    if (a >= n_bits_ || b >= n_bits_) throw std::out_of_range("co-activation: bit index out of range");
    return pairs_[a * n_bits_ + b];
  }

  // Counts one state. Throws std::invalid_argument for a bit at or above n_bits.
  void observe(const State<W>& state) {
    if (!fits_in<W>(state, n_bits_))
      throw std::invalid_argument("state has a bit set at or above n_bits = " + std::to_string(n_bits_));
    bits_.clear();
    const auto words = to_words<W>(state);
    for (std::size_t j = 0; j < words.size(); ++j)
      for (std::uint64_t w = words[j]; w; w &= w - 1) bits_.push_back(64 * j + detail::lowest_set_bit(w));
    for (std::size_t a : bits_) {
      std::uint64_t* row = pairs_.data() + a * n_bits_;
      for (std::size_t b : bits_) ++row[b];
    }
    ++states_;
  }

  // The coarse view: every bit outside `exclude` except those that refine a coarser bit (see
  // the file comment). A refining bit a must have been seen at least `min_support` times (a
  // bit seen a few times is on only with the bits of those few states, which proves nothing);
  // the coarser bit b must be outside `exclude` and set in at most `max_frequency` of the
  // states (a bit that is always on is implied by every bit and refined by none of them).
  // With require_cover false, every bit that is on only with a coarser bit is left out,
  // partition or not: fine bins inside a coarse bin go, bins that straddle two coarse bins stay
  // (no single coarser bit holds them), and the finer bit of a thermometer code goes too.
  // Throws std::invalid_argument for min_support < 1 or max_frequency outside [0, 1].
  State<W> coarse_view(const State<W>& exclude, std::uint64_t min_support, double max_frequency,
                       bool require_cover = true) const {
    if (min_support < 1) throw std::invalid_argument("min_support must be >= 1");
    if (!(max_frequency >= 0.0 && max_frequency <= 1.0))
      throw std::invalid_argument("max_frequency must be in [0, 1], got " + std::to_string(max_frequency));
    const std::size_t n = n_bits_;
    std::vector<char> dropped(n, 0);
    std::vector<std::size_t> refiners;
    for (std::size_t b = 0; b < n; ++b) {
      const std::uint64_t nb = count(b);
      if (exclude[b] || nb == 0 ||
          static_cast<double>(nb) / static_cast<double>(states_) > max_frequency)
        continue;
      refiners.clear();
      std::uint64_t covered = 0;
      for (std::size_t a = 0; a < n; ++a) {
        const std::uint64_t na = count(a);
        if (a == b || exclude[a] || na < min_support || na >= nb || pairs_[a * n + b] != na) continue;
        refiners.push_back(a);
        covered += na;
      }
      if (refiners.empty() || (require_cover && (covered != nb || !exclusive(refiners)))) continue;
      for (std::size_t a : refiners) dropped[a] = 1;
    }
    State<W> out;
    for (std::size_t b = 0; b < n; ++b)
      if (!exclude[b] && !dropped[b]) out.set(b);
    return out;
  }

  // The one-hot group holding `bit`: bits outside `exclude`, `bit` among them, never on two
  // together and whose counts add up to the states observed, so that in every state exactly
  // one of them was on (the bins of one sensor). Found by a depth-first search over the bits
  // never on with `bit` (most counted first; ties: lower index): a branch takes a bit only if
  // it was never on with any bit taken so far, and ends when the bits it may still take cannot
  // add up to the states not yet covered. The first exact set found, ascending. A greedy
  // choice would fail where a bit of another sensor is never on with `bit` by chance of the
  // data (on the arm, target-angle bins never seen with one shoulder bin) and is counted
  // more than the sensor's own bins. Empty when `bit` is in `exclude` or was never seen, or
  // when no set is found within `node_budget` search nodes. Throws std::out_of_range for a
  // bit at or above n_bits.
  std::vector<std::size_t> one_hot_group(std::size_t bit, const State<W>& exclude,
                                         std::size_t node_budget = 100000) const {
    if (bit >= n_bits_) throw std::out_of_range("co-activation: bit index out of range");
    const std::uint64_t seen = count(bit);
    if (exclude[bit] || seen == 0) return {};
    if (seen == states_) return {bit};
    GroupSearch search;
    for (std::size_t c = 0; c < n_bits_; ++c)
      if (c != bit && !exclude[c] && count(c) > 0 && pairs_[bit * n_bits_ + c] == 0) search.candidates.push_back(c);
    std::stable_sort(search.candidates.begin(), search.candidates.end(),
                     [&](std::size_t a, std::size_t b) { return count(a) > count(b); });
    const std::size_t k = search.candidates.size();
    search.words = (k + 63) / 64;
    search.counts.resize(k);
    search.compatible.assign(k * search.words, 0);
    for (std::size_t i = 0; i < k; ++i) {
      search.counts[i] = count(search.candidates[i]);
      for (std::size_t j = 0; j < k; ++j)
        if (j != i && pairs_[search.candidates[i] * n_bits_ + search.candidates[j]] == 0)
          search.compatible[i * search.words + j / 64] |= std::uint64_t{1} << (j % 64);
    }
    search.budget = node_budget;
    std::vector<std::uint64_t> allowed(search.words, 0);
    for (std::size_t j = 0; j < k; ++j) allowed[j / 64] |= std::uint64_t{1} << (j % 64);
    if (!search.extend(states_ - seen, allowed)) return {};
    std::vector<std::size_t> group{bit};
    for (std::size_t i : search.chosen) group.push_back(search.candidates[i]);
    std::sort(group.begin(), group.end());
    return group;
  }

  void clear() {
    std::fill(pairs_.begin(), pairs_.end(), 0);
    states_ = 0;
  }

  // The counters, row-major (n_bits x n_bits; entry a * n_bits + b = together(a, b)).
  const std::vector<std::uint64_t>& pairs() const { return pairs_; }

  // Restores counts (e.g. from a saved agent). Throws std::invalid_argument unless `pairs`
  // holds n_bits^2 counters that counting could have produced: symmetric, no pair above
  // either bit's count and no count above `states`.
  void set_counts(std::uint64_t states, std::vector<std::uint64_t> pairs) {
    const std::size_t n = n_bits_;
    if (pairs.size() != n * n)
      throw std::invalid_argument("co-activation: expected " + std::to_string(n * n) + " counters");
    for (std::size_t a = 0; a < n; ++a) {
      const std::uint64_t na = pairs[a * n + a];
      if (na > states)
        throw std::invalid_argument("co-activation: count of bit " + std::to_string(a) + " exceeds the states");
      for (std::size_t b = 0; b < n; ++b) {
        const std::uint64_t ab = pairs[a * n + b];
        if (ab != pairs[b * n + a] || ab > na)
          throw std::invalid_argument("co-activation: counters of bits " + std::to_string(a) + " and " +
                                      std::to_string(b) + " are inconsistent");
      }
    }
    states_ = states;
    pairs_ = std::move(pairs);
  }

  // The whole state, for restore().
  CoActivationState saved() const {
    CoActivationState s;
    s.n_bits = static_cast<std::int64_t>(n_bits_);
    s.states = static_cast<std::int64_t>(states_);
    s.pairs = SavedArray<std::int64_t>({n_bits_, n_bits_}, std::vector<std::int64_t>(pairs_.begin(), pairs_.end()));
    return s;
  }

  // Restores what saved() returned (e.g. read from a saved agent). Throws
  // std::invalid_argument naming the field ("CoActivation.set_state: ...") for an n_bits other
  // than this object's, a negative total or count, a `pairs` not n_bits x n_bits, or counters
  // that counting could not have produced (set_counts). A refused state changes nothing.
  void restore(const CoActivationState& s) {
    const std::string where = "CoActivation.set_state: ";
    if (s.n_bits != static_cast<std::int64_t>(n_bits_))
      throw std::invalid_argument(where + "n_bits " + std::to_string(s.n_bits) + " differs from this object's " +
                                  std::to_string(n_bits_));
    if (s.states < 0) throw std::invalid_argument(where + "negative total");
    const std::size_t n = n_bits_;
    if (!s.pairs.is_matrix(n, n))
      throw std::invalid_argument(where + "'pairs' must be a " + std::to_string(n) + " x " + std::to_string(n) +
                                  " array of counts");
    std::vector<std::uint64_t> pairs(n * n);
    for (std::size_t i = 0; i < n * n; ++i) {
      if (s.pairs.values[i] < 0) throw std::invalid_argument(where + "negative count in 'pairs'");
      pairs[i] = static_cast<std::uint64_t>(s.pairs.values[i]);
    }
    set_counts(static_cast<std::uint64_t>(s.states), std::move(pairs));
  }

 private:
  // The depth-first search of one_hot_group over its candidates (indices into `candidates`,
  // most counted first); `compatible` row i has bit j set when candidates i and j were never on
  // together.
  struct GroupSearch {
    std::vector<std::size_t> candidates;
    std::vector<std::uint64_t> counts;
    std::vector<std::uint64_t> compatible;
    std::size_t words = 0;
    std::size_t budget = 0;
    std::size_t nodes = 0;
    std::vector<std::size_t> chosen;

    // True once the chosen candidates cover `remaining` states exactly, taking candidates from
    // `allowed` only.
    bool extend(std::uint64_t remaining, const std::vector<std::uint64_t>& allowed) {
      ++nodes;
      if (remaining == 0) return true;
      if (nodes > budget) return false;
      std::uint64_t reachable = 0;
      for (std::size_t w = 0; w < words; ++w)
        for (std::uint64_t m = allowed[w]; m; m &= m - 1) reachable += counts[64 * w + detail::lowest_set_bit(m)];
      if (reachable < remaining) return false;
      std::vector<std::uint64_t> next(words);
      for (std::size_t w = 0; w < words; ++w)
        for (std::uint64_t m = allowed[w]; m; m &= m - 1) {
          const std::size_t i = 64 * w + detail::lowest_set_bit(m);
          if (counts[i] <= remaining) {
            // the next level: candidates after i, never on with i
            for (std::size_t v = 0; v < words; ++v) {
              std::uint64_t after = v > w ? ~std::uint64_t{0} : v < w ? 0 : (i % 64 == 63 ? 0 : ~std::uint64_t{0} << (i % 64 + 1));
              next[v] = allowed[v] & compatible[i * words + v] & after;
            }
            chosen.push_back(i);
            if (extend(remaining - counts[i], next)) return true;
            chosen.pop_back();
          }
          if (nodes > budget) return false;
        }
      return false;
    }
  };

  bool exclusive(const std::vector<std::size_t>& bits) const {
    for (std::size_t i = 0; i < bits.size(); ++i)
      for (std::size_t j = i + 1; j < bits.size(); ++j)
        if (pairs_[bits[i] * n_bits_ + bits[j]] != 0) return false;
    return true;
  }

  std::size_t n_bits_;
  std::uint64_t states_ = 0;
  std::vector<std::uint64_t> pairs_;
  std::vector<std::size_t> bits_;  // scratch for observe()
};

}  // namespace becca

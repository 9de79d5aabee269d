// Narrowing failed plans (beyond the paper; docs/algorithm.md, "Narrowing failed plans").
//
// A stored plan matches every state that contains its first element. When the same plan
// succeeds from some of those states and fails from others, the engine only moves its one
// weight up and down. Narrowing keeps, for each plan followed, the bits common to every state
// it succeeded from. When a plan with at least `after` successes fails from a state that lacks
// some of those bits, a copy of the plan is added whose first element also requires them
// (only bits in `eligible`: the non-command bits, or only the slow ones), with the weight the
// plan had when it was followed. Where the bits are back, the copy matches at that weight;
// where they are missing, it does not match at all.
//
// PlanNarrowing holds this bookkeeping at the state width SW and works on a library of any
// width W (the states cross with resize_state, as in bit_statistics.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "becca/core/sequence_library.hpp"
#include "becca/core/state.hpp"

namespace becca {

// The most reinforcements a narrowed copy gets to take its plan's weight (PlanNarrowing).
inline constexpr double kMaxNarrowReinforcements = 1 << 20;

template <std::size_t SW>
class PlanNarrowing {
 public:
  // What is kept for a plan that succeeded: how often, and the bits set in every start state.
  struct Record {
    std::uint64_t successes = 0;
    State<SW> common;
  };
  // The plan being followed, waiting for its judgement.
  struct Followed {
    std::uint64_t plan = 0;
    double weight = 0.0;  // its weight when it was followed
    State<SW> start;      // the state it was followed from
  };

  // Throws std::invalid_argument unless after >= 1.
  explicit PlanNarrowing(std::uint64_t after) : after_(after) {
    if (after < 1) throw std::invalid_argument("narrowing: after must be >= 1, got " + std::to_string(after));
  }

  std::uint64_t after() const { return after_; }
  // Narrowed copies added so far.
  std::uint64_t narrowed() const { return narrowed_; }
  const std::optional<Followed>& followed() const { return followed_; }
  const std::unordered_map<std::uint64_t, Record>& records() const { return records_; }

  // The plan `plan` of `library` starts being followed from `start`. Throws std::out_of_range
  // if the library has no such plan.
  template <std::size_t W>
  void follow(const SequenceLibrary<W>& library, std::uint64_t plan, const State<SW>& start) {
    followed_ = Followed{plan, library.weight(plan), start};
  }
  // A plan that is not narrowed starts (a chain segment, judged against its junction).
  void stop() { followed_.reset(); }

  // The engine judged `plan`: nothing unless it is the plan followed. A success adds its start
  // to the plan's record; a failure of a plan with at least after() successes, from a start
  // lacking bits of its record that are in `eligible()` (a callable returning a State<SW>,
  // called only then), adds the narrowed copy (see the top of this file) to `library`, unless
  // the plan has left it. Returns whether a copy was added.
  template <std::size_t W, class Eligible>
  bool judged(SequenceLibrary<W>& library, std::uint64_t plan, bool success, Eligible&& eligible) {
    if (!followed_ || followed_->plan != plan) return false;
    const Followed f = *followed_;
    followed_.reset();
    if (success) {
      auto it = records_.find(plan);
      if (it == records_.end()) {
        records_.emplace(plan, Record{1, f.start});
      } else {
        ++it->second.successes;
        it->second.common &= f.start;
      }
      if (records_.size() > prune_at_) prune(library);
      return false;
    }
    const auto it = records_.find(plan);
    if (it == records_.end() || it->second.successes < after_) return false;
    State<SW> missing = it->second.common & ~f.start;
    if (missing.none()) return false;
    missing &= eligible();
    if (missing.none() || !library.contains(plan)) return false;
    std::vector<State<W>> sequence = library.sequence(plan);
    sequence.front() |= resize_state<W>(missing);
    const std::uint64_t copy = library.add(sequence).id;
    // The copy gets the plan's weight when followed, in whole reinforcements (rounded half to
    // even), at most kMaxNarrowReinforcements of them: a run reaches a handful, and a weight
    // restored from a crafted file must not make this loop run for ever.
    const double extra = std::min(std::nearbyint(f.weight - library.weight(copy)), kMaxNarrowReinforcements);
    for (double i = 0; i < extra; ++i) library.reinforce(copy);
    ++narrowed_;
    return true;
  }

  // Restores the bookkeeping (e.g. from a saved agent). Throws std::invalid_argument for a
  // record with no success.
  void set_state(std::unordered_map<std::uint64_t, Record> records, std::optional<Followed> followed,
                 std::uint64_t narrowed) {
    for (const auto& [plan, record] : records)
      if (record.successes < 1)
        throw std::invalid_argument("narrowing: the record of plan " + std::to_string(plan) + " has no success");
    records_ = std::move(records);
    followed_ = std::move(followed);
    narrowed_ = narrowed;
    prune_at_ = kFirstPrune;
  }

 private:
  static constexpr std::size_t kFirstPrune = 2048;

  // Forgets the records of plans no longer stored, once there are more than twice as many
  // records as plans (and at least kFirstPrune). Ids are never reused, so such a record would
  // never be read again: this bounds the memory only and changes no decision.
  template <std::size_t W>
  void prune(const SequenceLibrary<W>& library) {
    prune_at_ = 2 * std::max<std::size_t>(library.size(), kFirstPrune / 2);
    if (records_.size() <= prune_at_) return;
    for (auto it = records_.begin(); it != records_.end();)
      it = library.contains(it->first) ? std::next(it) : records_.erase(it);
  }

  std::uint64_t after_;
  std::uint64_t narrowed_ = 0;
  std::size_t prune_at_ = kFirstPrune;
  std::unordered_map<std::uint64_t, Record> records_;
  std::optional<Followed> followed_;
};

}  // namespace becca

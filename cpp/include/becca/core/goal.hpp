// Goals (paper II.A, Agent: "Goals can be a specific state, set of states, or portion of a
// state. Multiple, even conflicting, goals can exist.").
//
// A Goal is one or more masks; a state satisfies the goal when any mask is a subset of it
// (every bit of that mask is set in the state). A single mask with a few bits is "a portion of
// a state"; several masks are a set of alternatives.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "becca/core/state.hpp"

namespace becca {

template <std::size_t W>
class Goal {
 public:
  static_assert(W % 64 == 0, "state width must be a multiple of 64");

  // Throws std::invalid_argument if `masks` is empty or a mask has no bit set (an empty mask
  // would be a subset of every state, so the goal would always be satisfied).
  explicit Goal(std::vector<State<W>> masks) : masks_(std::move(masks)) {
    if (masks_.empty()) throw std::invalid_argument("a goal needs at least one mask");
    mask_words_.reserve(masks_.size() * kWordsPerState<W>);
    for (std::size_t m = 0; m < masks_.size(); ++m) {
      if (masks_[m].none())
        throw std::invalid_argument("goal mask " + std::to_string(m) + " has no bit set; every mask needs at least one");
      const auto words = to_words<W>(masks_[m]);
      mask_words_.insert(mask_words_.end(), words.begin(), words.end());
    }
  }

  explicit Goal(const State<W>& mask) : Goal(std::vector<State<W>>{mask}) {}

  bool satisfied(const State<W>& state) const {
    const auto words = to_words<W>(state);
    return satisfied_words(words.data());
  }

  // Fast path for the library's scans: `state` points to kWordsPerState<W> words.
  bool satisfied_words(const std::uint64_t* state) const {
    const std::uint64_t* mask = mask_words_.data();
    for (std::size_t m = 0; m < masks_.size(); ++m, mask += kWordsPerState<W>)
      if (words_subset(mask, state, kWordsPerState<W>)) return true;
    return false;
  }

  const std::vector<State<W>>& masks() const { return masks_; }
  std::size_t size() const { return masks_.size(); }
  // Mask m (< size()) as kWordsPerState<W> words.
  const std::uint64_t* mask_words(std::size_t m) const { return mask_words_.data() + m * kWordsPerState<W>; }

 private:
  std::vector<State<W>> masks_;
  std::vector<std::uint64_t> mask_words_;  // the masks as words, mask after mask
};

extern template class Goal<64>;
extern template class Goal<256>;
extern template class Goal<1024>;

}  // namespace becca

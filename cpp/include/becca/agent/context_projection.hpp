// The context projection (beyond the paper; docs/agent.md, "Context projection"): the Agent's
// keyword context_mask, ported from python/becca_cpp/agent.py (issue 34), bit for bit.
//
// Whenever the engine stores a goal-reaching history (Event::stored), every tail of it (the
// states from some start to the goal state, length 2 .. h) is added to the library with its
// first element reduced to the context bits. Full states of a rich world almost never recur,
// so the stored history's first element never matches again; its context part (on the arm,
// where the target is relative to the hand) does. A tail whose reduced first element is empty
// is left out (it would match every state). An exact duplicate is reinforced by the library,
// not added twice. At most h - 1 adds per stored history.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/core/engine.hpp"
#include "becca/core/state.hpp"

namespace becca::agent {

// The state width W of the mask; the engine may have any width (states cross with
// resize_state, so the engine's n_bits must fit in both).
template <std::size_t W>
class ContextProjection {
 public:
  // `mask`: the context bits, within n_bits (1..W) and with at least one set. Throws
  // std::invalid_argument naming "context_mask" otherwise.
  ContextProjection(std::size_t n_bits, const State<W>& mask) : n_bits_(n_bits), mask_(mask) {
    if (n_bits < 1 || n_bits > W)
      throw std::invalid_argument("context_mask: n_bits must be from 1 to " + std::to_string(W) + ", got " +
                                  std::to_string(n_bits));
    if (!fits_in<W>(mask, n_bits))
      throw std::invalid_argument("context_mask: a bit is set at or above n_bits = " + std::to_string(n_bits));
    if (mask.none()) throw std::invalid_argument("context_mask: no bit set (every projected state would be empty)");
  }

  std::size_t n_bits() const { return n_bits_; }
  const State<W>& mask() const { return mask_; }

  // The only event the hook acts on.
  static bool acts_on(Event event) { return event == Event::stored; }

  // After engine.observe returned `event`: on Event::stored, the projected tails of the
  // engine's history go to its library. Returns how many tails were passed to add. Throws
  // std::invalid_argument if the engine's n_bits differs.
  template <std::size_t EW>
  std::size_t after_observe(Engine<EW>& engine, Event event) const {
    if (engine.n_bits() != n_bits_)
      throw std::invalid_argument("context_mask: the engine has n_bits = " + std::to_string(engine.n_bits()) +
                                  ", the projection " + std::to_string(n_bits_));
    if (!acts_on(event)) return 0;
    const auto& history = engine.history();  // oldest first, ends at the goal state
    const State<EW> mask = resize_state<EW>(mask_);
    std::vector<State<EW>> tail;
    std::size_t added = 0;
    for (std::size_t start = 0; start + 1 < history.size(); ++start) {
      const State<EW> first = history[start] & mask;
      if (first.none()) continue;  // an empty first element would match every state
      tail.assign(history.begin() + static_cast<std::ptrdiff_t>(start), history.end());
      tail[0] = first;
      engine.library().add(tail);
      ++added;
    }
    return added;
  }

 private:
  std::size_t n_bits_;
  State<W> mask_;
};

}  // namespace becca::agent

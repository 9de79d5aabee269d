// The field tables of the engine's parameter structs: the one place the binding names them.
// bind_params.cpp makes them Python classes; the Engine, SequenceLibrary and chains()
// signatures take their fields as keyword arguments straight from these tables.
#pragma once

#include "becca/core/chain_search.hpp"
#include "becca/core/recorder.hpp"
#include "becca/core/sequence_library.hpp"
#include "fields.hpp"

namespace becca_bindings {

inline const auto& learning_table() {
  using P = becca::LearningParams;
  static const auto t = table(
      member("max_length", &P::max_length, "longest stored sequence in states, 2..16 (paper: N = 5)."),
      member("initial_weight", &P::initial_weight, "weight of a new sequence (> 0)."),
      member("reinforce_amount", &P::reinforce_amount,
             "added to the weight on a success or when an identical sequence is added again (>= 0)."),
      member("weaken_factor", &P::weaken_factor, "multiplies the weight on a failed prediction, in (0, 1)."),
      member("drop_threshold", &P::drop_threshold,
             "a weakened sequence whose weight falls below this is removed (>= 0, < initial_weight)."),
      member("capacity", &P::capacity,
             "most sequences kept, 0 = unlimited; when full, adding a new sequence first evicts the\n"
             "        lowest-weight one (ties: lowest id)."));
  return t;
}

inline const auto& recording_table() {
  using P = becca::RecordingParams;
  static const auto t = table(
      member("record", &P::enabled,
             "continual recording (off by default): windows of 2..max_window states (max_length if\n"
             "        max_window is 0) that recur are added to the library besides goal-triggered storage."),
      member("recurrence_threshold", &P::recurrence_threshold, "sightings after which a window is added (>= 1)."),
      member("candidate_capacity", &P::candidate_capacity,
             "most candidate windows tracked (1..2^31); when full the least recently seen is forgotten."),
      member("forget_after", &P::forget_after,
             "a candidate not seen for more than this many observes is dropped (0 = never)."),
      member("max_window", &P::max_window, "longest window recorded, in states (0 = max_length; else 2..16)."));
  return t;
}

inline const auto& chain_table() {
  using P = becca::ChainLimits;
  static const auto t =
      table(member("max_hops", &P::max_hops, "most sequences per chain (>= 1; 1 = direct plans only)."),
            member("node_budget", &P::node_budget, "most expansions (matching queries, the start included; >= 1)."),
            member("max_chains", &P::max_chains, "most chains returned (>= 1)."),
            member("work_budget", &P::work_budget,
                   "most work units per search (matches valued or looked at, partial chains ordered, 16 per "
                   "expansion, 1 per 16 words a junction query reads; 0 = no bound)."));
  return t;
}

// The chain search, for the chains() docstrings (followed by the chain_table() fields).
inline constexpr const char* kChainsDoc = R"doc(
    Chains join stored sequences: the first starts from the state (its first element is a
    subset of it), each next one starts from the previous one's last element (a junction,
    i.e. a sub-goal), and the last reaches the goal. Best-first search by (steps_to_goal,
    -reliability); reliability = product of weight / (weight + 1). Returns a list of Chain,
    best first. A direct plan is a 1-hop chain. Limits (keyword-only; ChainLimits):
)doc";

}  // namespace becca_bindings

// Chained plans: routes to a goal through several stored sequences (docs/algorithm.md,
// "Chained plans"). The paper's Planner uses one sequence that begins with the current state
// and contains a goal state (II.B); a chain joins sequences end to start:
//   s1's first element is a subset of the current state;
//   s(i+1)'s first element is a subset of s(i)'s last element, the junction (a sub-goal);
//   the last sequence has a goal-satisfying element at an index k >= 1.
// steps_to_goal = sum over i < h of (length(s_i) - 1) + k; reliability = the product over
// the chain of weight / (weight + 1). A direct plan is a one-hop chain.
//
// Search: best-first over partial chains ordered by (steps so far, -reliability). Expanding a
// partial chain = one indexed matching query on its junction (the library's matching(); the
// query state for the root) and a goal check of each match. A match that reaches the goal
// completes a chain (which is not extended further: any extension has more steps and a lower
// reliability); one that does not becomes a new partial chain if the hop limit allows. No
// sequence appears twice in a chain. The search stops when node_budget expansions are done,
// the frontier is empty, or max_chains chains are held and no partial chain can beat the
// worst of them (steps are added along a chain and reliability only falls, so the order is
// exact). Cost: at most node_budget matching queries plus, per query, one goal check per
// match (<= max_length elements x goal masks x W/64 words) and a heap push.
//
// Included by sequence_library.hpp (SequenceLibrary::chains); it can be included first too.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "becca/core/goal.hpp"
#include "becca/core/state.hpp"

namespace becca {

template <std::size_t W>
class SequenceLibrary;

// Bounds of one chain search (defaults: docs/algorithm.md, "Chained plans").
struct ChainLimits {
  // Most sequences in a chain (hops). >= 1; 1 = direct plans only. Default 3.
  std::size_t max_hops = 3;
  // Most expansions (matching queries) per search, the root included. >= 1; 1 = direct plans
  // only. Default 2000: a few hundred microseconds at 10^5 sequences (docs/benchmarks.md).
  std::size_t node_budget = 2000;
  // Most chains returned. >= 1. Default 8.
  std::size_t max_chains = 8;

  void validate() const {
    if (max_hops < 1) throw std::invalid_argument("max_hops must be >= 1, got " + std::to_string(max_hops));
    if (node_budget < 1) throw std::invalid_argument("node_budget must be >= 1, got " + std::to_string(node_budget));
    if (max_chains < 1) throw std::invalid_argument("max_chains must be >= 1, got " + std::to_string(max_chains));
  }
};

// What a search did (for tests and benchmarks).
struct ChainSearchStats {
  std::size_t expanded = 0;        // matching queries run (<= node_budget)
  std::size_t generated = 0;       // partial chains pushed on the frontier
  bool budget_exhausted = false;   // stopped by node_budget with work left
};

template <std::size_t W>
struct Chain {
  std::vector<std::uint64_t> ids;      // s1 .. sh
  std::vector<std::size_t> hop_steps;  // steps each contributes: length - 1, and k for the last
  std::size_t steps_to_goal = 0;       // sum of hop_steps
  double reliability = 0.0;            // product of weight / (weight + 1)
  std::vector<State<W>> junctions;     // last element of s1 .. s(h-1): the sub-goals
  State<W> next_state;                 // element 1 of s1
  std::size_t hops() const { return ids.size(); }
};

namespace detail {

// Runs one search over a library's private storage (a friend of SequenceLibrary).
template <std::size_t W>
class ChainSearcher {
 public:
  static std::vector<Chain<W>> run(const SequenceLibrary<W>& lib, const State<W>& state, const Goal<W>& goal,
                                   const ChainLimits& limits, ChainSearchStats* stats_out) {
    limits.validate();
    ChainSearcher searcher(lib, goal, limits);
    const auto root_words = to_words<W>(state);
    searcher.search(root_words.data());
    if (stats_out) *stats_out = searcher.stats_;
    return searcher.chains();
  }

 private:
  static constexpr std::size_t kWords = kWordsPerState<W>;
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);

  struct Node {
    std::size_t parent;      // kNone for the root
    std::size_t slot;        // the node's last sequence (kNone for the root)
    std::size_t hops;        // sequences in the chain
    std::size_t steps;       // steps of the chain (to its junction, or to the goal if complete)
    double reliability;
  };

  ChainSearcher(const SequenceLibrary<W>& lib, const Goal<W>& goal, const ChainLimits& limits)
      : lib_(lib), goal_(goal), limits_(limits) {}

  // a before b in the frontier and in the results: fewer steps, then higher reliability, then
  // found earlier (deterministic).
  bool better(std::size_t a, std::size_t b) const {
    const Node &x = nodes_[a], &y = nodes_[b];
    if (x.steps != y.steps) return x.steps < y.steps;
    if (x.reliability != y.reliability) return x.reliability > y.reliability;
    return a < b;
  }

  // Whether a chain with `steps` and `reliability` would enter a full result list.
  bool beats_worst(std::size_t steps, double reliability) const {
    if (results_.size() < limits_.max_chains) return true;
    const Node& worst = nodes_[results_.back()];
    return steps < worst.steps || (steps == worst.steps && reliability > worst.reliability);
  }

  bool in_chain(std::size_t node, std::size_t slot) const {
    for (; node != kNone; node = nodes_[node].parent)
      if (nodes_[node].slot == slot) return true;
    return false;
  }

  // Index (>= 1) of the first goal element of the sequence in `slot`, or 0.
  std::size_t goal_index(std::size_t slot) const {
    for (std::size_t i = 1; i < lib_.lengths_[slot]; ++i)
      if (goal_.satisfied_words(lib_.rest_element(slot, i))) return i;
    return 0;
  }

  // Matching slots of `junction`, ascending id; queries the library once per distinct junction.
  const std::vector<std::size_t>& matches(const std::uint64_t* junction) {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (std::size_t j = 0; j < kWords; ++j) h = mix64(h ^ junction[j]);
    auto& bucket = cache_[h];
    for (const std::size_t entry : bucket)
      if (std::equal(junction, junction + kWords, cached_[entry].junction.begin())) return cached_[entry].slots;
    CachedMatch m;
    std::copy(junction, junction + kWords, m.junction.begin());
    lib_.matching_slots(junction, SequenceLibrary<W>::Strategy::automatic, m.slots);
    lib_.sort_slots_by_id(m.slots);
    bucket.push_back(cached_.size());
    cached_.push_back(std::move(m));
    return cached_.back().slots;
  }

  void offer_result(std::size_t node) {
    if (!beats_worst(nodes_[node].steps, nodes_[node].reliability)) return;
    if (results_.size() == limits_.max_chains) results_.pop_back();
    const auto at = std::upper_bound(results_.begin(), results_.end(), node,
                                     [this](std::size_t a, std::size_t b) { return better(a, b); });
    results_.insert(at, node);
  }

  void search(const std::uint64_t* root) {
    auto worse = [this](std::size_t a, std::size_t b) { return better(b, a); };
    std::priority_queue<std::size_t, std::vector<std::size_t>, decltype(worse)> frontier(worse);
    nodes_.push_back(Node{kNone, kNone, 0, 0, 1.0});
    frontier.push(0);
    while (!frontier.empty()) {
      const std::size_t top = frontier.top();
      const Node node = nodes_[top];
      // Any completion of `node` has at least one more step and no higher reliability.
      if (!beats_worst(node.steps + 1, node.reliability)) break;
      if (stats_.expanded == limits_.node_budget) {
        stats_.budget_exhausted = true;
        break;
      }
      frontier.pop();
      ++stats_.expanded;
      const std::uint64_t* junction =
          node.slot == kNone ? root : lib_.rest_element(node.slot, lib_.lengths_[node.slot] - 1);
      // A reference into the cache: nothing is added to the cache inside the loop.
      const std::vector<std::size_t>& found = matches(junction);
      for (const std::size_t slot : found) {
        if (in_chain(top, slot)) continue;
        const double weight = lib_.weights_[slot];
        const double reliability = node.reliability * (weight / (weight + 1.0));
        const std::size_t k = goal_index(slot);
        if (k != 0) {
          if (!beats_worst(node.steps + k, reliability)) continue;
          nodes_.push_back(Node{top, slot, node.hops + 1, node.steps + k, reliability});
          offer_result(nodes_.size() - 1);
        } else if (node.hops + 1 < limits_.max_hops) {
          const std::size_t steps = node.steps + lib_.lengths_[slot] - 1;
          if (!beats_worst(steps + 1, reliability)) continue;
          nodes_.push_back(Node{top, slot, node.hops + 1, steps, reliability});
          frontier.push(nodes_.size() - 1);
          ++stats_.generated;
        }
      }
    }
  }

  std::vector<Chain<W>> chains() const {
    std::vector<Chain<W>> out;
    out.reserve(results_.size());
    for (const std::size_t end : results_) {
      std::vector<std::size_t> path;
      for (std::size_t n = end; nodes_[n].slot != kNone; n = nodes_[n].parent) path.push_back(n);
      std::reverse(path.begin(), path.end());
      Chain<W> chain;
      chain.steps_to_goal = nodes_[end].steps;
      chain.reliability = nodes_[end].reliability;
      std::size_t previous_steps = 0;
      for (std::size_t i = 0; i < path.size(); ++i) {
        const Node& n = nodes_[path[i]];
        chain.ids.push_back(lib_.ids_[n.slot]);
        chain.hop_steps.push_back(n.steps - previous_steps);
        previous_steps = n.steps;
        if (i + 1 < path.size())
          chain.junctions.push_back(from_words<W>(lib_.rest_element(n.slot, lib_.lengths_[n.slot] - 1)));
      }
      chain.next_state = from_words<W>(lib_.rest_element(nodes_[path.front()].slot, 1));
      out.push_back(std::move(chain));
    }
    return out;
  }

  struct CachedMatch {
    StateWords<W> junction{};
    std::vector<std::size_t> slots;
  };

  const SequenceLibrary<W>& lib_;
  const Goal<W>& goal_;
  const ChainLimits& limits_;
  std::vector<Node> nodes_;
  std::vector<std::size_t> results_;  // complete chains (node indices), best first
  std::vector<CachedMatch> cached_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cache_;  // junction hash -> cached_ entries
  ChainSearchStats stats_;
};

}  // namespace detail

// The chains from `state` to `goal` within `limits`, best first (fewest steps, then highest
// reliability). Throws std::invalid_argument for a bad limit.
template <std::size_t W>
std::vector<Chain<W>> find_chains(const SequenceLibrary<W>& library, const State<W>& state, const Goal<W>& goal,
                                  const ChainLimits& limits = {}, ChainSearchStats* stats = nullptr) {
  return detail::ChainSearcher<W>::run(library, state, goal, limits, stats);
}

extern template class detail::ChainSearcher<64>;
extern template class detail::ChainSearcher<256>;
extern template class detail::ChainSearcher<1024>;

}  // namespace becca

#include "becca/core/sequence_library.hpp"

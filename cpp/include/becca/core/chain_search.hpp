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
// sequence appears twice in a chain. The search stops when node_budget expansions are done
// or work_budget units are spent (ChainLimits), the frontier is empty, or max_chains chains
// are held and no partial chain can beat the worst of them (steps are added along a chain and
// reliability only falls, so the order is exact). Cost: at most node_budget expansions; the matches of a junction are queried, valued
// (weight / (weight + 1), the goal index) and bounded once per search, the goal index of a
// sequence is computed once per search, and an expansion whose junction's bounds (fewest
// steps, highest evidence) cannot beat the worst held chain looks at no match. A search
// toward a goal that no stored sequence reaches (SequenceLibrary::may_reach) returns at once.
//
// Included by sequence_library.hpp (SequenceLibrary::chains); it can be included first too.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "becca/core/goal.hpp"
#include "becca/core/sort_runs.hpp"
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
  // Most work units per search, 0 = no bound. A unit is one match of a junction valued (once
  // per search) or looked at by an expansion, or one partial chain put in heap order; an
  // expansion itself counts kExpansionWork units (about its fixed cost), and a junction's
  // matching query 1 per kReadsPerWork words it reads (SequenceLibrary::matching_slots). A
  // least-squares fit over replayed searches gave about 11 ns per unit and 0.8 ns per read
  // (docs/benchmarks.md). The search stops after the expansion that reaches the bound, as after
  // node_budget expansions, so a search costs at most about work_budget x 11 ns plus one
  // expansion. Default 0: no bound.
  std::size_t work_budget = 0;
  static constexpr std::size_t kExpansionWork = 16;
  static constexpr std::size_t kReadsPerWork = 16;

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
  std::size_t scanned = 0;         // matches looked at over all expansions
  std::size_t work = 0;            // work units (ChainLimits::work_budget)
  std::size_t query_reads = 0;     // the junction queries' cost (SequenceLibrary::matching_slots)
  bool budget_exhausted = false;   // stopped by node_budget or work_budget with work left
  // No stored sequence can reach the goal (SequenceLibrary::may_reach is false), so nothing
  // was searched and no chain exists: the other fields are 0.
  bool goal_unreachable = false;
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
    if (!lib.may_reach(goal)) {  // no sequence reaches the goal, so no chain does
      if (stats_out) {
        *stats_out = ChainSearchStats{};
        stats_out->goal_unreachable = true;
      }
      return {};
    }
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

  // Partial chains are generated lazily. An expansion's partial chains (its batch) go to
  // `children` in the order they are found; its best (fewer steps, higher reliability, found
  // earlier) is moved to its front by one pass. The frontier (a binary heap, best on top)
  // holds one item per batch, its best partial chain not yet expanded; popping it makes that
  // chain a node and puts the batch's next best in its place. The rest of a batch is made a
  // heap of its own only when its first one is popped (a batch never popped costs one pass).
  // The order of expansion is the one of a heap holding every partial chain, with ties broken
  // by the order they were found in (an earlier batch first, then the batch's own order), and
  // the frontier stays as small as the number of expansions, not of partial chains (a
  // measured saving: most partial chains are never expanded).
  struct Child {
    std::size_t steps;
    double reliability;
    std::size_t slot;
    std::size_t order;  // found order within the batch
  };
  struct ChildWorse {  // heap order of a batch: a below b
    bool operator()(const Child& a, const Child& b) const {
      if (a.steps != b.steps) return b.steps < a.steps;
      if (a.reliability != b.reliability) return b.reliability > a.reliability;
      return b.order < a.order;
    }
  };
  struct Batch {
    std::size_t parent;  // the node expanded
    std::size_t hops;    // of its partial chains
    std::size_t begin;   // children[begin, end): the batch's partial chains not yet expanded,
    std::size_t end;     // the best at begin
    bool heap;           // children[begin, end) is a heap (else only its first is the best)
  };
  struct FrontierItem {
    std::size_t steps;
    double reliability;
    std::size_t batch;
  };
  struct FrontierWorse {
    bool operator()(const FrontierItem& a, const FrontierItem& b) const {
      if (a.steps != b.steps) return b.steps < a.steps;
      if (a.reliability != b.reliability) return b.reliability > a.reliability;
      return b.batch < a.batch;
    }
  };

  // What a search knows of a slot: valid when stamp is the search's generation.
  struct SlotMemo {
    std::uint32_t stamp;
    std::uint32_t junction;  // cached_ index of the matches of its last element, or kNoJunction
    std::uint8_t goal;       // goal_index
  };
  static constexpr std::uint32_t kNoJunction = static_cast<std::uint32_t>(-1);

  // Buffers kept from one search to the next on a thread (a search runs on one thread and
  // calls nothing that searches), so a search neither allocates nor clears per-slot arrays:
  // the slot memo is invalidated by a new generation number.
  struct Scratch {
    std::vector<SlotMemo> memo;
    std::uint32_t generation = 0;
    std::vector<Node> nodes;
    std::vector<FrontierItem> frontier;
    std::vector<Child> children;
    std::vector<Batch> batches;
  };
  static Scratch& thread_scratch() {
    thread_local Scratch scratch;
    return scratch;
  }
  static Scratch& begin_search(std::size_t n_slots) {
    Scratch& s = thread_scratch();
    if (s.memo.size() < n_slots) s.memo.resize(n_slots, SlotMemo{0, kNoJunction, 0});
    if (++s.generation == 0) {  // wrapped: no stamp may look current
      for (SlotMemo& m : s.memo) m.stamp = 0;
      s.generation = 1;
    }
    s.nodes.clear();
    s.frontier.clear();
    s.children.clear();
    s.batches.clear();
    return s;
  }

  ChainSearcher(const SequenceLibrary<W>& lib, const Goal<W>& goal, const ChainLimits& limits)
      : lib_(lib),
        goal_(goal),
        limits_(limits),
        scratch_(begin_search(lib.size())),
        generation_(scratch_.generation),
        memo_(scratch_.memo),
        nodes_(scratch_.nodes),
        frontier_(scratch_.frontier),
        children_(scratch_.children),
        batches_(scratch_.batches) {}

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
    return steps < worst_steps_ || (steps == worst_steps_ && reliability > worst_reliability_);
  }

  // Whether `slot` is in the chain being expanded (its slots are in path_, see expand()).
  bool in_chain(std::size_t slot) const {
    for (const std::size_t s : path_)
      if (s == slot) return true;
    return false;
  }

  // Index (>= 1) of the first goal element of the sequence in `slot`, or 0.
  std::size_t goal_index(std::size_t slot) const { return lib_.goal_index(slot, goal_, lib_.records_[slot].length); }

  // One matching sequence of a junction, with what the expansion loop needs of it, so the loop
  // reads one compact array instead of the library's per-slot arrays and elements.
  struct MatchEntry {
    std::uint64_t id;
    std::size_t slot;
    double evidence;     // weight / (weight + 1): the factor it multiplies a reliability by
    std::uint32_t cost;  // fewest steps it adds to any chain through it: k if it reaches the
                         // goal (at index k), else its length (length - 1 steps + at least one more)
    bool reaches;        // k != 0
  };

  // The matches of one junction and bounds over them, computed once per search. The entries
  // are put in ascending id order the first time an expansion scans them (many junctions'
  // lists are only ever skipped by their bounds).
  struct CachedMatch {
    StateWords<W> junction{};
    std::vector<MatchEntry> entries;
    bool sorted = false;
    // Positions in `entries` (once sorted) in ascending cost, ascending position within a
    // cost: with a full result list, the entries that may beat the worst are a prefix.
    std::vector<std::uint32_t> by_cost;
    // Per kind (reaching the goal / not): the smallest cost and the largest evidence, or
    // count 0. A chain through an entry has at least node.steps + cost steps and at most
    // node.reliability * evidence reliability; beats_worst is monotone in both, so when the
    // bound fails no entry of that kind can be kept.
    std::size_t reaching = 0, others = 0;
    std::uint32_t reaching_cost = 0, other_cost = 0;
    double reaching_evidence = 0.0, other_evidence = 0.0;
  };

  // The memo of `slot` for this search (goal_index computed on its first use).
  SlotMemo& slot_memo(std::size_t slot) {
    SlotMemo& m = memo_[slot];
    if (m.stamp != generation_) m = SlotMemo{generation_, kNoJunction, static_cast<std::uint8_t>(goal_index(slot))};
    return m;
  }

  // Index in cached_ of the matches of `junction`; queries the library once per distinct junction.
  std::size_t matches(const std::uint64_t* junction) {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (std::size_t j = 0; j < kWords; ++j) h = mix64(h ^ junction[j]);
    auto& bucket = cache_[h];
    for (const std::size_t entry : bucket)
      if (words_equal(junction, cached_[entry].junction.data(), kWords)) return entry;
    CachedMatch m;
    std::copy(junction, junction + kWords, m.junction.begin());
    std::size_t reads = 0;
    lib_.matching_slots(junction, SequenceLibrary<W>::Strategy::automatic, slots_, &reads);
    stats_.query_reads += reads;
    stats_.work += reads / ChainLimits::kReadsPerWork;
    m.entries.reserve(slots_.size());
    const std::size_t n = slots_.size();
    stats_.work += n;
    for (std::size_t i = 0; i < n; ++i) {
      // As in SequenceLibrary::visit_matches: the memory of the slots a few matches ahead.
      if (i + SequenceLibrary<W>::kPrefetchFields < n) {
        lib_.prefetch_fields(slots_[i + SequenceLibrary<W>::kPrefetchFields]);
        detail::prefetch(memo_.data() + slots_[i + SequenceLibrary<W>::kPrefetchFields]);
      }
      if (i + SequenceLibrary<W>::kPrefetchElements < n) lib_.prefetch_elements(slots_[i + SequenceLibrary<W>::kPrefetchElements]);
      const std::size_t slot = slots_[i];
      const double weight = lib_.records_[slot].weight;
      const std::size_t k = slot_memo(slot).goal;
      const MatchEntry e{lib_.records_[slot].id, slot, weight / (weight + 1.0),
                         static_cast<std::uint32_t>(k != 0 ? k : lib_.records_[slot].length), k != 0};
      if (e.reaches) {
        if (m.reaching++ == 0 || e.cost < m.reaching_cost) m.reaching_cost = e.cost;
        m.reaching_evidence = std::max(m.reaching_evidence, e.evidence);
      } else {
        if (m.others++ == 0 || e.cost < m.other_cost) m.other_cost = e.cost;
        m.other_evidence = std::max(m.other_evidence, e.evidence);
      }
      m.entries.push_back(e);
    }
    slots_.clear();
    bucket.push_back(cached_.size());
    cached_.push_back(std::move(m));
    return cached_.size() - 1;
  }

  void sort_by_id(CachedMatch& m) {
    detail::sort_runs_by_key(m.entries, entry_scratch_, [](const MatchEntry& e) { return e.id; });
    m.sorted = true;
    // Counting sort by cost (1 .. kMaxSequenceLength), stable.
    std::uint32_t count[kCostSlots + 1] = {};
    for (const MatchEntry& e : m.entries) ++count[std::min<std::uint32_t>(e.cost, kCostSlots - 1) + 1];
    for (std::size_t c = 1; c <= kCostSlots; ++c) count[c] += count[c - 1];
    m.by_cost.resize(m.entries.size());
    for (std::uint32_t i = 0; i < m.entries.size(); ++i)
      m.by_cost[count[std::min<std::uint32_t>(m.entries[i].cost, kCostSlots - 1)]++] = i;
  }

  // Keeps match `e` of the expansion of `node` (index `top`) when it passes the tests of
  // expand() (below): a complete chain is offered, a partial one joins the batch (children_
  // from `begin` on). Records are written field by field in place: building one aside and
  // copying it in made the copy wait on the separate stores (a measured hot spot).
  void consider(std::size_t top, const Node& node, bool extend, const MatchEntry& e, std::size_t begin) {
    if (!e.reaches && !extend) return;
    const double reliability = node.reliability * e.evidence;
    if (!beats_worst(node.steps + e.cost, reliability)) return;
    if (in_chain(e.slot)) return;
    if (e.reaches) {
      Node& child = nodes_.emplace_back();
      child.parent = top;
      child.slot = e.slot;
      child.hops = node.hops + 1;
      child.steps = node.steps + e.cost;
      child.reliability = reliability;
      offer_result(nodes_.size() - 1);
    } else {
      Child& child = children_.emplace_back();
      child.steps = node.steps + e.cost - 1;
      child.reliability = reliability;
      child.slot = e.slot;
      child.order = children_.size() - 1 - begin;
      ++stats_.generated;
    }
  }

  // Moves the best of the batch children_[begin, ..) to its front and puts it on the frontier.
  void close_batch(std::size_t top, const Node& node, std::size_t begin) {
    const std::size_t end = children_.size();
    if (begin == end) return;
    std::size_t best = begin;
    for (std::size_t i = begin + 1; i < end; ++i)
      if (ChildWorse{}(children_[best], children_[i])) best = i;
    std::swap(children_[begin], children_[best]);
    batches_.push_back(Batch{top, node.hops + 1, begin, end, false});
    push_item(batches_.size() - 1);
  }

  void push_item(std::size_t batch) {
    const Child& best = children_[batches_[batch].begin];
    FrontierItem& item = frontier_.emplace_back();
    item.steps = best.steps;
    item.reliability = best.reliability;
    item.batch = batch;
    std::push_heap(frontier_.begin(), frontier_.end(), FrontierWorse{});
  }

  void offer_result(std::size_t node) {
    if (!beats_worst(nodes_[node].steps, nodes_[node].reliability)) return;
    if (results_.size() == limits_.max_chains) results_.pop_back();
    const auto at = std::upper_bound(results_.begin(), results_.end(), node,
                                     [this](std::size_t a, std::size_t b) { return better(a, b); });
    results_.insert(at, node);
    const Node& worst = nodes_[results_.back()];
    worst_steps_ = worst.steps;
    worst_reliability_ = worst.reliability;
  }

  // Expanding `node` (index `top`): each match m of its junction, in ascending id order, that is
  // not in the chain already and (results not full, or) may beat the worst result:
  //   reaches the goal at k   -> a complete chain (steps + k, reliability * evidence), offered;
  //   does not, hops allow it -> a partial chain (steps + length - 1), pushed on the frontier.
  // A chain through m has at least node.steps + cost(m) steps (for a partial chain, the step
  // its completion needs at least), so "may beat the worst" is beats_worst(steps + cost, r):
  // for a complete chain that is its own test, for a partial one the test of its completion.
  void expand(std::size_t top, const Node& node, CachedMatch& found) {
    const std::size_t begin = children_.size();
    path_.clear();
    for (std::size_t n = top; n != kNone; n = nodes_[n].parent) path_.push_back(nodes_[n].slot);
    expand_matches(top, node, found, begin);
    close_batch(top, node, begin);
  }

  void expand_matches(std::size_t top, const Node& node, CachedMatch& found, std::size_t begin) {
    const bool extend = node.hops + 1 < limits_.max_hops;
    const bool any_reaching = found.reaching != 0 && beats_worst(node.steps + found.reaching_cost,
                                                                 node.reliability * found.reaching_evidence);
    const bool any_other = extend && found.others != 0 &&
                           beats_worst(node.steps + found.other_cost, node.reliability * found.other_evidence);
    if (!any_reaching && !any_other) return;
    if (!found.sorted) sort_by_id(found);
    if (results_.size() < limits_.max_chains) {
      stats_.work += found.entries.size();
      for (const MatchEntry& e : found.entries) consider(top, node, extend, e, begin);
      return;
    }
    // A full result list only gets stricter while the matches are looked at (a kept chain
    // replaces the worst), so the matches that pass the tests now are a superset of those
    // kept; they are gathered from the cost order (cost <= the worst's steps - node.steps)
    // and then looked at in id order, as the plain loop would.
    const std::size_t worst_steps = nodes_[results_.back()].steps;
    candidates_.clear();
    for (const std::uint32_t position : found.by_cost) {
      const MatchEntry& e = found.entries[position];
      ++stats_.work;
      if (node.steps + e.cost > worst_steps) break;
      if (!e.reaches && !extend) continue;
      if (beats_worst(node.steps + e.cost, node.reliability * e.evidence)) candidates_.push_back(position);
    }
    std::sort(candidates_.begin(), candidates_.end());
    stats_.work += candidates_.size();
    for (const std::uint32_t position : candidates_) consider(top, node, extend, found.entries[position], begin);
  }

  void search(const std::uint64_t* root) {
    // The root is expanded first: with no chain held and node_budget >= 1 nothing stops it.
    nodes_.push_back(Node{kNone, kNone, 0, 0, 1.0});
    std::size_t top = 0;
    for (;;) {
      const Node node = nodes_[top];  // a copy: expand() may grow nodes_
      ++stats_.expanded;
      stats_.work += ChainLimits::kExpansionWork;
      // The junction's matches; a slot's junction is looked up once per search (every
      // expanded slot was met as a match first, so its memo is current).
      std::size_t list;
      if (node.slot == kNone) {
        list = matches(root);
      } else {
        SlotMemo& m = memo_[node.slot];
        if (m.junction == kNoJunction) {
          const std::size_t last = lib_.records_[node.slot].length - 1;
          m.junction = static_cast<std::uint32_t>(matches(lib_.rest_element(node.slot, last)));
        }
        list = m.junction;
      }
      // A reference into the cache: nothing is added to the cache inside expand().
      CachedMatch& found = cached_[list];
      stats_.scanned += found.entries.size();
      expand(top, node, found);

      if (frontier_.empty()) break;
      const FrontierItem best = frontier_.front();
      // Any completion of the best partial chain has at least one more step and no higher
      // reliability.
      if (!beats_worst(best.steps + 1, best.reliability)) break;
      if (stats_.expanded == limits_.node_budget ||
          (limits_.work_budget != 0 && stats_.work >= limits_.work_budget)) {
        stats_.budget_exhausted = true;
        break;
      }
      std::pop_heap(frontier_.begin(), frontier_.end(), FrontierWorse{});
      frontier_.pop_back();
      Batch& batch = batches_[best.batch];
      const Child& child = children_[batch.begin];
      Node& next = nodes_.emplace_back();
      next.parent = batch.parent;
      next.slot = child.slot;
      next.hops = batch.hops;
      next.steps = child.steps;
      next.reliability = child.reliability;
      top = nodes_.size() - 1;
      const auto last = children_.begin() + static_cast<std::ptrdiff_t>(batch.end);
      if (batch.heap) {
        std::pop_heap(children_.begin() + static_cast<std::ptrdiff_t>(batch.begin), last, ChildWorse{});
        --batch.end;
      } else {
        ++batch.begin;
        stats_.work += batch.end - batch.begin;
        std::make_heap(children_.begin() + static_cast<std::ptrdiff_t>(batch.begin), last, ChildWorse{});
        batch.heap = true;
      }
      if (batch.end > batch.begin) push_item(best.batch);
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
        chain.ids.push_back(lib_.records_[n.slot].id);
        chain.hop_steps.push_back(n.steps - previous_steps);
        previous_steps = n.steps;
        if (i + 1 < path.size())
          chain.junctions.push_back(from_words<W>(lib_.rest_element(n.slot, lib_.records_[n.slot].length - 1)));
      }
      chain.next_state = from_words<W>(lib_.rest_element(nodes_[path.front()].slot, 1));
      out.push_back(std::move(chain));
    }
    return out;
  }

  const SequenceLibrary<W>& lib_;
  const Goal<W>& goal_;
  const ChainLimits& limits_;
  Scratch& scratch_;
  const std::uint32_t generation_;
  std::vector<SlotMemo>& memo_;
  std::vector<Node>& nodes_;
  std::vector<FrontierItem>& frontier_;
  std::vector<Child>& children_;
  std::vector<Batch>& batches_;
  std::vector<std::size_t> results_;  // complete chains (node indices), best first
  std::size_t worst_steps_ = 0;       // of results_.back(), when results_ is not empty
  double worst_reliability_ = 0.0;
  std::vector<std::size_t> path_;     // slots of the chain being expanded (the root's is kNone)
  std::vector<CachedMatch> cached_;
  std::vector<std::size_t> slots_;  // scratch for matching queries
  std::vector<MatchEntry> entry_scratch_;  // scratch for sort_by_id
  std::vector<std::uint32_t> candidates_;  // scratch for expand
  // Costs counted apart in by_cost; every cost is <= kMaxSequenceLength < kCostSlots - 1
  // (checked in engine_instantiations.cpp), the cap only keeps the count in bounds.
  static constexpr std::uint32_t kCostSlots = 32;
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

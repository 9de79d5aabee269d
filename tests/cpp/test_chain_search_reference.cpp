// The chain search (chain_search.hpp) against a straightforward reference written here on the
// library's public interface only: the best-first search of docs/algorithm.md ("Chained
// plans") with no cache, no memo and no bounds. On random libraries (small bit spaces, so
// junctions match many sequences; weights changed and sequences dropped, so slot order is not
// id order), every limit and one- or two-mask goals, both must give the same chains (ids,
// steps, reliability, junctions, next state) in the same order and the same search statistics;
// where the search ends at once because no sequence can reach the goal (stats.goal_unreachable),
// the reference must find no chain.
// Also: the run-merging sort the matching queries use (sort_runs.hpp) gives std::sort's order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <queue>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "becca/core/chain_search.hpp"
#include "becca/core/sequence_library.hpp"
#include "becca/core/sort_runs.hpp"

#include "test_states.hpp"

namespace {

using becca::Chain;
using becca::ChainLimits;
using becca::ChainSearchStats;
using becca::Goal;

template <std::size_t W>
struct Reference {
  std::vector<Chain<W>> chains;
  ChainSearchStats stats;
};

// The search as specified, step by step: expand the best partial chain (fewest steps, then
// highest reliability, then created first), look at its junction's matches in ascending id
// order, skip one already in the chain, complete a chain at the first goal element or extend
// it while the hop limit allows, keep at most max_chains, stop at the budget or when no
// partial chain can beat the worst kept one.
template <std::size_t W>
Reference<W> reference_chains(const becca::SequenceLibrary<W>& lib, const becca::State<W>& start, const Goal<W>& goal,
                              const ChainLimits& limits) {
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  struct Node {
    std::size_t parent;
    std::uint64_t id;
    std::size_t hops, steps;
    double reliability;
  };
  std::vector<Node> nodes{Node{kNone, 0, 0, 0, 1.0}};
  std::vector<std::size_t> results;
  Reference<W> out;
  auto better = [&](std::size_t a, std::size_t b) {
    if (nodes[a].steps != nodes[b].steps) return nodes[a].steps < nodes[b].steps;
    if (nodes[a].reliability != nodes[b].reliability) return nodes[a].reliability > nodes[b].reliability;
    return a < b;
  };
  auto beats_worst = [&](std::size_t steps, double reliability) {
    if (results.size() < limits.max_chains) return true;
    const Node& worst = nodes[results.back()];
    return steps < worst.steps || (steps == worst.steps && reliability > worst.reliability);
  };
  auto worse = [&](std::size_t a, std::size_t b) { return better(b, a); };
  std::priority_queue<std::size_t, std::vector<std::size_t>, decltype(worse)> frontier(worse);
  frontier.push(0);
  while (!frontier.empty()) {
    const std::size_t top = frontier.top();
    const Node node = nodes[top];
    if (!beats_worst(node.steps + 1, node.reliability)) break;
    if (out.stats.expanded == limits.node_budget) {
      out.stats.budget_exhausted = true;
      break;
    }
    frontier.pop();
    ++out.stats.expanded;
    const becca::State<W> junction = top == 0 ? start : lib.sequence(node.id).back();
    const std::vector<std::uint64_t> found = lib.matching(junction);
    out.stats.scanned += found.size();
    for (const std::uint64_t id : found) {
      bool in_chain = false;
      for (std::size_t n = top; n != 0; n = nodes[n].parent) in_chain = in_chain || nodes[n].id == id;
      if (in_chain) continue;
      const auto seq = lib.sequence(id);
      const double weight = lib.weight(id);
      const double reliability = node.reliability * (weight / (weight + 1.0));
      std::size_t k = 0;
      for (std::size_t i = 1; i < seq.size() && k == 0; ++i)
        if (goal.satisfied(seq[i])) k = i;
      if (k != 0) {
        if (!beats_worst(node.steps + k, reliability)) continue;
        nodes.push_back(Node{top, id, node.hops + 1, node.steps + k, reliability});
        const std::size_t added = nodes.size() - 1;
        if (results.size() == limits.max_chains) results.pop_back();
        results.insert(std::upper_bound(results.begin(), results.end(), added, better), added);
      } else if (node.hops + 1 < limits.max_hops) {
        const std::size_t steps = node.steps + seq.size() - 1;
        if (!beats_worst(steps + 1, reliability)) continue;
        nodes.push_back(Node{top, id, node.hops + 1, steps, reliability});
        frontier.push(nodes.size() - 1);
        ++out.stats.generated;
      }
    }
  }
  for (const std::size_t end : results) {
    std::vector<std::size_t> path;
    for (std::size_t n = end; n != 0; n = nodes[n].parent) path.push_back(n);
    std::reverse(path.begin(), path.end());
    Chain<W> chain;
    chain.steps_to_goal = nodes[end].steps;
    chain.reliability = nodes[end].reliability;
    std::size_t previous = 0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      const Node& n = nodes[path[i]];
      chain.ids.push_back(n.id);
      chain.hop_steps.push_back(n.steps - previous);
      previous = n.steps;
      if (i + 1 < path.size()) chain.junctions.push_back(lib.sequence(n.id).back());
    }
    chain.next_state = lib.sequence(nodes[path.front()].id)[1];
    out.chains.push_back(std::move(chain));
  }
  return out;
}

using becca_test::random_state;

// What the compared searches went through: the cases the bounds and the memo are for.
struct Coverage {
  int compared = 0, budget_exhausted = 0, full_results = 0, multi_hop = 0, unreachable = 0;
};

// Random libraries and queries, each search compared with the reference.
template <std::size_t W>
Coverage compare_on_random_libraries(std::uint64_t seed, int trials, std::size_t max_budget = 120) {
  std::mt19937_64 rng(seed);
  Coverage coverage;
  for (int trial = 0; trial < trials; ++trial) {
    const std::size_t n_bits = std::uniform_int_distribution<std::size_t>(6, 14)(rng);
    becca::LearningParams params;
    params.max_length = std::uniform_int_distribution<std::size_t>(2, 6)(rng);
    becca::SequenceLibrary<W> lib(params, n_bits);
    const int size = std::uniform_int_distribution<int>(5, 400)(rng);
    const std::size_t later_bits = trial % 3 == 0 ? n_bits - 1 : n_bits;
    std::vector<std::uint64_t> ids;
    for (int i = 0; i < size; ++i) {
      std::vector<becca::State<W>> seq;
      const std::size_t length = std::uniform_int_distribution<std::size_t>(2, params.max_length)(rng);
      seq.push_back(random_state<W>(rng, n_bits, 2));  // small first elements: many matches
      // In every third library the last bit is never after a first element, so goals on it are
      // unreachable (the search's early exit) while states still hold it.
      for (std::size_t k = 1; k < length; ++k) seq.push_back(random_state<W>(rng, later_bits, 4));
      ids.push_back(lib.add(seq).id);
    }
    // Reinforce some, weaken (and so drop) others: weights differ and slots move.
    for (const std::uint64_t id : ids) {
      if (!lib.contains(id)) continue;
      const int change = std::uniform_int_distribution<int>(0, 5)(rng);
      if (change == 0) lib.reinforce(id);
      if (change == 1) lib.reinforce(id), lib.reinforce(id);
      if (change >= 4) lib.weaken(id);
      if (change == 5 && lib.contains(id)) lib.weaken(id), lib.contains(id) && lib.weaken(id);
    }
    for (int query = 0; query < 6; ++query) {
      std::vector<becca::State<W>> masks;
      const int n_masks = std::uniform_int_distribution<int>(1, 2)(rng);
      for (int m = 0; m < n_masks; ++m) {
        // One or two bits: two-bit masks are rarely met, so searches run into their budget.
        becca::State<W> mask;
        const int mask_bits = std::uniform_int_distribution<int>(1, 2)(rng);
        for (int b = 0; b < mask_bits; ++b) mask.set(std::uniform_int_distribution<std::size_t>(0, n_bits - 1)(rng));
        masks.push_back(mask);
      }
      const Goal<W> goal(masks);
      const becca::State<W> start = random_state<W>(rng, n_bits, 5);
      ChainLimits limits;
      limits.max_hops = std::uniform_int_distribution<std::size_t>(1, 4)(rng);
      limits.node_budget = std::uniform_int_distribution<std::size_t>(1, max_budget)(rng);
      limits.max_chains = std::uniform_int_distribution<std::size_t>(1, 10)(rng);
      ChainSearchStats stats;
      const auto found = lib.chains(start, goal, limits, &stats);
      const auto expected = reference_chains(lib, start, goal, limits);
      const std::string where = "seed " + std::to_string(seed) + " trial " + std::to_string(trial) + " query " +
                                std::to_string(query);
      if (stats.goal_unreachable) {
        // Nothing searched: no stored sequence reaches the goal, so the reference found nothing.
        EXPECT_TRUE(expected.chains.empty()) << where;
        EXPECT_EQ(stats.expanded + stats.generated + stats.scanned, 0u) << where;
        EXPECT_FALSE(stats.budget_exhausted) << where;
        ++coverage.unreachable;
      } else {
        EXPECT_EQ(stats.expanded, expected.stats.expanded) << where;
        EXPECT_EQ(stats.generated, expected.stats.generated) << where;
        EXPECT_EQ(stats.scanned, expected.stats.scanned) << where;
        EXPECT_EQ(stats.budget_exhausted, expected.stats.budget_exhausted) << where;
      }
      EXPECT_EQ(found.size(), expected.chains.size()) << where;
      for (std::size_t i = 0; i < std::min(found.size(), expected.chains.size()); ++i) {
        EXPECT_EQ(found[i].ids, expected.chains[i].ids) << where << " chain " << i;
        EXPECT_EQ(found[i].hop_steps, expected.chains[i].hop_steps) << where << " chain " << i;
        EXPECT_EQ(found[i].steps_to_goal, expected.chains[i].steps_to_goal) << where << " chain " << i;
        EXPECT_EQ(found[i].reliability, expected.chains[i].reliability) << where << " chain " << i;
        EXPECT_EQ(found[i].junctions, expected.chains[i].junctions) << where << " chain " << i;
        EXPECT_EQ(found[i].next_state, expected.chains[i].next_state) << where << " chain " << i;
      }
      ++coverage.compared;
      coverage.budget_exhausted += stats.budget_exhausted;
      coverage.full_results += found.size() == limits.max_chains;
      coverage.multi_hop += std::any_of(found.begin(), found.end(), [](const Chain<W>& c) { return c.hops() >= 2; });
    }
  }
  return coverage;
}

TEST(ChainSearchReference, SameChainsAndStatisticsAsTheStraightforwardSearch64) {
  const Coverage c = compare_on_random_libraries<64>(1, 150);
  EXPECT_EQ(c.compared, 900);
  // Enough of each case to mean something (counts of this seed's 900 searches).
  EXPECT_GT(c.budget_exhausted, 20);
  EXPECT_GT(c.full_results, 50);
  EXPECT_GT(c.multi_hop, 50);
  EXPECT_GT(c.unreachable, 10);
}

// Budgets of up to 300 expansions on the same kind of libraries, more of them: longer searches,
// with frontiers of hundreds of partial chains when the budget stops them.
TEST(ChainSearchReference, SameChainsAndStatisticsWithLargerBudgets) {
  const Coverage c = compare_on_random_libraries<64>(3, 600, 300);
  EXPECT_EQ(c.compared, 3600);
  EXPECT_GT(c.budget_exhausted, 10);
  EXPECT_GT(c.unreachable, 50);
}

TEST(ChainSearchReference, SameChainsAndStatisticsAsTheStraightforwardSearch256) {
  const Coverage c = compare_on_random_libraries<256>(2, 40);
  EXPECT_EQ(c.compared, 240);
  EXPECT_GT(c.budget_exhausted, 0);
  EXPECT_GT(c.multi_hop, 0);
}

// A search keeps per-thread buffers between calls: searches on several threads at once, and
// searches alternating between libraries of different sizes on one thread, give the results
// of the reference.
TEST(ChainSearchReference, ConcurrentAndAlternatingSearchesKeepTheirResults) {
  std::mt19937_64 rng(5);
  std::vector<becca::SequenceLibrary<64>> libraries;
  for (const int size : {300, 20, 150}) {
    becca::LearningParams params;
    params.max_length = 5;
    becca::SequenceLibrary<64> lib(params, 10);
    for (int i = 0; i < size; ++i) {
      std::vector<becca::State<64>> seq{random_state<64>(rng, 10, 2)};
      for (int k = 1; k < 4; ++k) seq.push_back(random_state<64>(rng, 10, 4));
      lib.add(seq);
    }
    libraries.push_back(std::move(lib));
  }
  becca::State<64> mask;
  mask.set(3);
  const Goal<64> goal(mask);
  ChainLimits limits;
  limits.node_budget = 200;
  std::vector<becca::State<64>> starts;
  for (int q = 0; q < 20; ++q) starts.push_back(random_state<64>(rng, 10, 5));
  std::vector<std::vector<std::vector<std::uint64_t>>> expected(libraries.size());
  for (std::size_t l = 0; l < libraries.size(); ++l)
    for (const auto& start : starts) {
      std::vector<std::uint64_t> flat;
      for (const auto& c : reference_chains(libraries[l], start, goal, limits).chains)
        flat.insert(flat.end(), c.ids.begin(), c.ids.end()), flat.push_back(0);
      expected[l].push_back(flat);
    }
  int with_chains = 0;
  for (const auto& per_library : expected)
    for (const auto& flat : per_library) with_chains += !flat.empty();
  EXPECT_GT(with_chains, 20);  // of 60 searches: the comparison is not between empty results
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 5; ++round)
        for (std::size_t q = 0; q < starts.size(); ++q)
          for (std::size_t l = 0; l < libraries.size(); ++l) {
            const std::size_t which = (l + static_cast<std::size_t>(t)) % libraries.size();
            std::vector<std::uint64_t> flat;
            for (const auto& c : libraries[which].chains(starts[q], goal, limits))
              flat.insert(flat.end(), c.ids.begin(), c.ids.end()), flat.push_back(0);
            mismatches[static_cast<std::size_t>(t)] += flat != expected[which][q];
          }
    });
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

TEST(SortRuns, GivesTheOrderOfStdSortOnRunsAndOnShuffledInput) {
  std::mt19937_64 rng(4);
  using Item = std::pair<std::uint64_t, int>;
  std::vector<Item> scratch;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = std::uniform_int_distribution<std::size_t>(0, 300)(rng);
    std::vector<std::uint64_t> keys(n);
    for (std::size_t i = 0; i < n; ++i) keys[i] = i * 3 + 1;
    std::shuffle(keys.begin(), keys.end(), rng);
    const int runs = std::uniform_int_distribution<int>(0, 40)(rng);  // 0: fully shuffled
    if (runs > 0) {
      // Cut into `runs` pieces, each sorted: the shape of bucket-by-bucket matches.
      std::vector<std::size_t> cuts{0, n};
      for (int r = 1; r < runs && n > 0; ++r) cuts.push_back(std::uniform_int_distribution<std::size_t>(0, n)(rng));
      std::sort(cuts.begin(), cuts.end());
      for (std::size_t c = 0; c + 1 < cuts.size(); ++c) std::sort(keys.begin() + cuts[c], keys.begin() + cuts[c + 1]);
    }
    std::vector<Item> items;
    for (std::size_t i = 0; i < n; ++i) items.emplace_back(keys[i], static_cast<int>(i));
    std::vector<Item> expected = items;
    std::sort(expected.begin(), expected.end());
    becca::detail::sort_runs_by_key(items, scratch, [](const Item& item) { return item.first; });
    EXPECT_EQ(items, expected) << "trial " << trial;
  }
}

}  // namespace

// Specification of chained plans (docs/algorithm.md, "Chained plans"): on small hand-built
// libraries, a chain that exists is found with its steps, junctions and reliability, one that
// does not is not, the limits (hops, node budget, work budget, chain count) are respected, and the result
// agrees with a brute-force enumeration on random libraries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "becca/core/chain_search.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/sequence_library.hpp"

#include "test_states.hpp"

namespace {

using becca::Chain;
using becca::ChainLimits;
using becca::ChainSearchStats;
using becca::Goal;
using becca::SequenceLibrary;
using S = becca::State<64>;
using Library = SequenceLibrary<64>;

using becca_test::bits;

const int kGoalBit = 60;
const Goal<64> kGoal(bits({kGoalBit}));

ChainLimits limits(std::size_t hops, std::size_t budget = 2000, std::size_t chains = 8) {
  ChainLimits l;
  l.max_hops = hops;
  l.node_budget = budget;
  l.max_chains = chains;
  return l;
}

double evidence(double weight) { return weight / (weight + 1.0); }

// A -> B -> C -> goal through three sequences; junctions carry extra bits (first elements are
// subsets of them, not equal).
struct ThreeHops {
  Library lib;
  std::uint64_t first, second, third;
  ThreeHops() {
    first = lib.add({bits({1}), bits({2}), bits({3, 20})});           // ends in {3, 20}
    second = lib.add({bits({3}), bits({4, 21})});                      // from {3} ⊆ {3, 20}
    third = lib.add({bits({4}), bits({5}), bits({6, kGoalBit})});      // from {4} ⊆ {4, 21}
  }
};

TEST(ChainSearch, AThreeHopChainIsFoundWithItsStepsJunctionsAndReliability) {
  ThreeHops t;
  t.lib.reinforce(t.second);  // weight 2
  const auto chains = t.lib.chains(bits({1, 7}), kGoal, limits(3));
  ASSERT_EQ(chains.size(), 1u);
  const Chain<64>& c = chains[0];
  EXPECT_EQ(c.ids, (std::vector<std::uint64_t>{t.first, t.second, t.third}));
  EXPECT_EQ(c.hops(), 3u);
  EXPECT_EQ(c.hop_steps, (std::vector<std::size_t>{2, 1, 2}));
  EXPECT_EQ(c.steps_to_goal, 5u);
  EXPECT_DOUBLE_EQ(c.reliability, evidence(1) * evidence(2) * evidence(1));
  EXPECT_EQ(c.junctions, (std::vector<S>{bits({3, 20}), bits({4, 21})}));
  EXPECT_EQ(c.next_state, bits({2}));
}

TEST(ChainSearch, AChainLongerThanMaxHopsIsNotFound) {
  ThreeHops t;
  EXPECT_TRUE(t.lib.chains(bits({1}), kGoal, limits(2)).empty());
  EXPECT_EQ(t.lib.chains(bits({1}), kGoal, limits(3)).size(), 1u);
}

TEST(ChainSearch, AMissingLinkMeansNoChain) {
  Library lib;
  lib.add({bits({1}), bits({3})});
  lib.add({bits({4}), bits({kGoalBit})});  // needs {4}; the first ends in {3}
  EXPECT_TRUE(lib.chains(bits({1}), kGoal, limits(3)).empty());
}

TEST(ChainSearch, AJunctionMustContainTheNextFirstElement) {
  Library lib;
  lib.add({bits({1}), bits({3})});
  lib.add({bits({3, 4}), bits({kGoalBit})});  // {3, 4} is not a subset of {3}
  EXPECT_TRUE(lib.chains(bits({1}), kGoal, limits(3)).empty());
}

TEST(ChainSearch, ADirectPlanIsAOneHopChainAndComesFirstWhenShorter) {
  Library lib;
  const auto direct = lib.add({bits({1}), bits({kGoalBit})});
  const auto a = lib.add({bits({1}), bits({2})});
  const auto b = lib.add({bits({2}), bits({kGoalBit})});
  const auto chains = lib.chains(bits({1}), kGoal, limits(3));
  ASSERT_EQ(chains.size(), 2u);
  EXPECT_EQ(chains[0].ids, (std::vector<std::uint64_t>{direct}));
  EXPECT_TRUE(chains[0].junctions.empty());
  EXPECT_EQ(chains[0].steps_to_goal, 1u);
  EXPECT_EQ(chains[1].ids, (std::vector<std::uint64_t>{a, b}));
  EXPECT_EQ(chains[1].steps_to_goal, 2u);
}

TEST(ChainSearch, EqualStepsAreOrderedByReliability) {
  Library lib;
  const auto weak = lib.add({bits({1}), bits({kGoalBit})});
  const auto strong = lib.add({bits({1, 2}), bits({kGoalBit, 3})});
  lib.reinforce(strong);
  const auto chains = lib.chains(bits({1, 2}), kGoal, limits(1));
  ASSERT_EQ(chains.size(), 2u);
  EXPECT_EQ(chains[0].ids[0], strong);
  EXPECT_EQ(chains[1].ids[0], weak);
}

TEST(ChainSearch, NoSequenceAppearsTwiceInAChain) {
  Library lib;
  // A loop 1 -> 2 -> 1 that could be traversed forever, and an exit from 2 to the goal.
  const auto loop_a = lib.add({bits({1}), bits({2})});
  lib.add({bits({2}), bits({1})});
  lib.add({bits({2}), bits({5}), bits({kGoalBit})});
  for (const auto& chain : lib.chains(bits({1}), kGoal, limits(6, 2000, 50))) {
    auto ids = chain.ids;
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
    EXPECT_EQ(chain.ids.front(), loop_a);
  }
}

TEST(ChainSearch, NodeBudgetBoundsTheExpansions) {
  ThreeHops t;
  ChainSearchStats stats;
  // The 3-hop chain needs 3 expansions: the state, then the two junctions.
  EXPECT_TRUE(t.lib.chains(bits({1}), kGoal, limits(3, 2), &stats).empty());
  EXPECT_EQ(stats.expanded, 2u);
  EXPECT_TRUE(stats.budget_exhausted);
  EXPECT_EQ(t.lib.chains(bits({1}), kGoal, limits(3, 3), &stats).size(), 1u);
  EXPECT_LE(stats.expanded, 3u);
}

TEST(ChainSearch, ExpansionsNeverExceedTheBudgetOnABranchyLibrary) {
  Library lib;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> bit(0, 11);
  for (int i = 0; i < 400; ++i) lib.add({bits({bit(rng)}), bits({bit(rng)}), bits({bit(rng)})});
  // The goal only after a first element no junction holds: unreachable, but only a search finds out.
  lib.add({bits({20}), bits({kGoalBit})});
  for (const std::size_t budget : {1u, 5u, 37u}) {
    ChainSearchStats stats;
    lib.chains(bits({0}), kGoal, limits(8, budget), &stats);  // searches until stopped
    EXPECT_EQ(stats.expanded, budget);
    EXPECT_TRUE(stats.budget_exhausted);
  }
}

// The library of ExpansionsNeverExceedTheBudgetOnABranchyLibrary, with a reachable goal too.
Library branchy_library(std::uint64_t seed) {
  Library lib;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> bit(0, 11);
  std::bernoulli_distribution reaches(0.05);
  for (int i = 0; i < 400; ++i) {
    S last = bits({bit(rng)});
    if (reaches(rng)) last.set(kGoalBit);
    lib.add({bits({bit(rng)}), bits({bit(rng)}), last});
  }
  return lib;
}

TEST(ChainSearch, WorkBudgetStopsAfterTheExpansionThatReachesIt) {
  for (const std::uint64_t seed : {3u, 4u, 5u}) {
    const Library lib = branchy_library(seed);
    ChainSearchStats unbounded;
    const auto all = lib.chains(bits({0}), kGoal, limits(3, 2000), &unbounded);
    ASSERT_GT(unbounded.expanded, 3u);
    for (const std::size_t work : {std::size_t{1}, std::size_t{500}, unbounded.work / 2}) {
      ChainLimits bounded = limits(3, 2000);
      bounded.work_budget = work;
      ChainSearchStats stats;
      const auto found = lib.chains(bits({0}), kGoal, bounded, &stats);
      EXPECT_TRUE(stats.budget_exhausted);
      EXPECT_GE(stats.work, work);
      EXPECT_LT(stats.expanded, unbounded.expanded);
      // The same search cut after the same number of expansions: the same chains, and the
      // expansions before the last had spent less than the bound.
      ChainSearchStats cut;
      const auto same = lib.chains(bits({0}), kGoal, limits(3, stats.expanded), &cut);
      EXPECT_EQ(cut.work, stats.work);
      ASSERT_EQ(same.size(), found.size());
      for (std::size_t i = 0; i < found.size(); ++i) EXPECT_EQ(same[i].ids, found[i].ids);
      if (stats.expanded > 1) {
        ChainSearchStats before;
        lib.chains(bits({0}), kGoal, limits(3, stats.expanded - 1), &before);
        EXPECT_LT(before.work, work);
      }
    }
    // A bound the search never reaches, and 0 (no bound), change nothing.
    for (const std::size_t work : {std::size_t{0}, unbounded.work + 1}) {
      ChainLimits l = limits(3, 2000);
      l.work_budget = work;
      ChainSearchStats stats;
      const auto found = lib.chains(bits({0}), kGoal, l, &stats);
      EXPECT_EQ(stats.expanded, unbounded.expanded);
      EXPECT_EQ(stats.work, unbounded.work);
      EXPECT_EQ(stats.budget_exhausted, unbounded.budget_exhausted);
      ASSERT_EQ(found.size(), all.size());
      for (std::size_t i = 0; i < found.size(); ++i) EXPECT_EQ(found[i].ids, all[i].ids);
    }
  }
}

TEST(ChainSearch, WorkCountsMatchesAndExpansions) {
  // The root's expansion over n matches: n valued, n looked at (no chain held yet), the
  // expansion's own units and its query's reads.
  Library lib;
  for (int i = 0; i < 5; ++i) lib.add({bits({1}), bits({2 + i})});
  lib.add({bits({30}), bits({kGoalBit})});  // the goal is reachable, from nowhere the root leads
  ChainSearchStats stats;
  EXPECT_TRUE(lib.chains(bits({1}), kGoal, limits(2, 1), &stats).empty());
  EXPECT_EQ(stats.expanded, 1u);
  EXPECT_GT(stats.query_reads, 0u);
  EXPECT_EQ(stats.work, ChainLimits::kExpansionWork + 2 * 5 + stats.query_reads / ChainLimits::kReadsPerWork);
  // A junction query counts what it reads, matches or not: 500 sequences indexed under bits the
  // state holds, none matching (each also needs bit 59, which it lacks), cost units and give
  // nothing.
  Library wide;
  for (int k = 0; k < 50; ++k)
    for (int j = 0; j < 10; ++j) wide.add({bits({k, 59}), bits({kGoalBit, 50 + j})});
  S state;
  for (std::size_t k = 0; k < 50; ++k) state.set(k);
  EXPECT_TRUE(wide.chains(state, kGoal, limits(2, 1), &stats).empty());
  EXPECT_GE(stats.query_reads, 500u);
  EXPECT_EQ(stats.work, ChainLimits::kExpansionWork + stats.query_reads / ChainLimits::kReadsPerWork);
  ThreeHops t;
  ChainLimits one = limits(3);
  one.work_budget = 1;  // any expansion reaches it: the root only, so the direct plans only
  const auto direct = t.lib.add({bits({1}), bits({kGoalBit})});
  const auto chains = t.lib.chains(bits({1}), kGoal, one, &stats);
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].ids, (std::vector<std::uint64_t>{direct}));
  EXPECT_EQ(stats.expanded, 1u);
}

TEST(ChainSearch, AGoalNoSequenceReachesEndsTheSearchAtOnce) {
  ThreeHops t;
  const int elsewhere = kGoalBit + 1;
  t.lib.add({bits({elsewhere}), bits({1})});  // that goal's bit only in a first element
  ChainSearchStats stats;
  stats.expanded = 99;
  EXPECT_TRUE(t.lib.chains(bits({1}), Goal<64>(bits({elsewhere})), limits(3, 2000), &stats).empty());
  EXPECT_TRUE(stats.goal_unreachable);
  EXPECT_EQ(stats.expanded, 0u);
  EXPECT_FALSE(stats.budget_exhausted);
  // A reachable goal is searched as before.
  EXPECT_EQ(t.lib.chains(bits({1}), kGoal, limits(3, 2000), &stats).size(), 1u);
  EXPECT_FALSE(stats.goal_unreachable);
  EXPECT_GE(stats.expanded, 3u);
}

TEST(ChainSearch, BudgetOneGivesExactlyTheDirectPlans) {
  ThreeHops t;
  const auto direct = t.lib.add({bits({1}), bits({kGoalBit})});
  const auto chains = t.lib.chains(bits({1}), kGoal, limits(3, 1));
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].ids, (std::vector<std::uint64_t>{direct}));
}

TEST(ChainSearch, MaxChainsKeepsTheBest) {
  Library lib;
  for (int i = 1; i <= 4; ++i) {  // steps to goal 1..4
    std::vector<S> seq = {bits({1})};
    for (int k = 1; k < i; ++k) seq.push_back(bits({10 + k}));
    seq.push_back(bits({kGoalBit, 30 + i}));
    lib.add(seq);
  }
  const auto chains = lib.chains(bits({1}), kGoal, limits(1, 10, 3));
  ASSERT_EQ(chains.size(), 3u);
  EXPECT_EQ(chains[0].steps_to_goal, 1u);
  EXPECT_EQ(chains[1].steps_to_goal, 2u);
  EXPECT_EQ(chains[2].steps_to_goal, 3u);
}

TEST(ChainSearch, AChainEndsAtItsFirstGoalReachingSequence) {
  Library lib;
  const auto reach = lib.add({bits({1}), bits({kGoalBit, 2})});
  lib.add({bits({2}), bits({kGoalBit})});
  const auto chains = lib.chains(bits({1}), kGoal, limits(3));
  ASSERT_EQ(chains.size(), 1u);
  EXPECT_EQ(chains[0].ids, (std::vector<std::uint64_t>{reach}));
}

TEST(ChainSearch, BadLimitsAreRejected) {
  Library lib;
  EXPECT_THROW(lib.chains(bits({1}), kGoal, limits(0)), std::invalid_argument);
  EXPECT_THROW(lib.chains(bits({1}), kGoal, limits(1, 0)), std::invalid_argument);
  EXPECT_THROW(lib.chains(bits({1}), kGoal, limits(1, 1, 0)), std::invalid_argument);
}

TEST(ChainSearch, EngineChainsStartFromTheLastObservedState) {
  becca::Engine<64> engine;
  EXPECT_THROW(engine.chains(kGoal), std::logic_error);
  engine.library().add({bits({1}), bits({2})});
  engine.library().add({bits({2}), bits({kGoalBit})});
  engine.observe(bits({1, 9}));
  EXPECT_EQ(engine.chains(kGoal).size(), 1u);
  engine.observe(bits({9}));
  EXPECT_TRUE(engine.chains(kGoal).empty());
}

// --- Against brute force -----------------------------------------------------------------

// Every chain within max_hops (no repeated sequence, ending at the first goal-reaching one),
// sorted by (steps, -reliability).
std::vector<std::tuple<std::size_t, double, std::vector<std::uint64_t>>> all_chains(const Library& lib, const S& state,
                                                                                   std::size_t max_hops) {
  std::vector<std::tuple<std::size_t, double, std::vector<std::uint64_t>>> out;
  std::vector<std::uint64_t> path;
  std::function<void(const S&, std::size_t, double)> walk = [&](const S& from, std::size_t steps, double rel) {
    if (path.size() == max_hops) return;
    for (const auto id : lib.matching(from)) {
      if (std::find(path.begin(), path.end(), id) != path.end()) continue;
      const auto seq = lib.sequence(id);
      const double r = rel * evidence(lib.weight(id));
      path.push_back(id);
      std::size_t k = 0;
      for (std::size_t i = 1; i < seq.size() && k == 0; ++i)
        if (kGoal.satisfied(seq[i])) k = i;
      if (k) out.emplace_back(steps + k, r, path);
      else walk(seq.back(), steps + seq.size() - 1, r);
      path.pop_back();
    }
  };
  walk(state, 0, 1.0);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) < std::get<0>(b);
    return std::get<1>(a) > std::get<1>(b);
  });
  return out;
}

TEST(ChainSearch, BestChainsAgreeWithBruteForceOnRandomLibraries) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> bit(0, 9), length(2, 4);
  std::bernoulli_distribution goal(0.15), second_bit(0.5);
  for (int trial = 0; trial < 40; ++trial) {
    Library lib;
    for (int i = 0; i < 30; ++i) {
      std::vector<S> seq;
      const int n = length(rng);
      for (int k = 0; k < n; ++k) {
        S s = bits({bit(rng)});
        if (second_bit(rng)) s.set(static_cast<std::size_t>(bit(rng)));
        if (k > 0 && goal(rng)) s.set(kGoalBit);
        seq.push_back(s);
      }
      const auto id = lib.add(seq);
      if (second_bit(rng)) lib.reinforce(id);
    }
    const S start = bits({bit(rng), bit(rng), bit(rng)});
    const auto expected = all_chains(lib, start, 3);
    const auto found = lib.chains(start, kGoal, limits(3, 1000000, 5));
    ASSERT_EQ(found.size(), std::min<std::size_t>(5, expected.size())) << "trial " << trial;
    for (std::size_t i = 0; i < found.size(); ++i) {
      // Same (steps, reliability) sequence; ids may differ only between exact ties.
      EXPECT_EQ(found[i].steps_to_goal, std::get<0>(expected[i])) << "trial " << trial << " chain " << i;
      EXPECT_DOUBLE_EQ(found[i].reliability, std::get<1>(expected[i])) << "trial " << trial << " chain " << i;
    }
  }
}

}  // namespace

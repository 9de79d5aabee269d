// The Planner's choice in one pass over the library (plan_choice.hpp, choose_plan(library,
// ...), what Engine::plan_choice uses) against its definition, choose_plan over the Plan list
// of SequenceLibrary::plans(state, goal, true): on random libraries (sequences dropped, so slot
// order is not id order; weights of every size; several commands; bounds on steps), every field
// of the result is the same, bit for bit, and so is the exception for a short discount table.
// With PlanWeighing::counts = false the choice is the same too, and the counts are skipped only
// when no plan is eligible (SequenceLibrary::has_plan_within, checked against the plan list).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "becca/core/goal.hpp"
#include "becca/core/plan_choice.hpp"
#include "becca/core/sequence_library.hpp"

#include "test_states.hpp"

namespace {

using becca_test::random_state;

// The choice's fields, the doubles bit-identical (memcmp also tells -0.0 from +0.0).
template <std::size_t W>
void expect_same_choice(const becca::PlanChoice<W>& found, const becca::PlanChoice<W>& expected) {
  EXPECT_EQ(found.chosen, expected.chosen);
  EXPECT_EQ(found.command, expected.command);
  EXPECT_EQ(std::memcmp(&found.score, &expected.score, sizeof(double)), 0);
  EXPECT_EQ(found.id, expected.id);
  EXPECT_EQ(found.steps_to_goal, expected.steps_to_goal);
  EXPECT_EQ(std::memcmp(&found.value, &expected.value, sizeof(double)), 0);
}

template <std::size_t W>
void compare(std::uint64_t seed, int trials) {
  std::mt19937_64 rng(seed);
  int chosen = 0, compared = 0, unreachable = 0, skipped = 0, bounded_chosen = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const std::size_t n_bits = std::uniform_int_distribution<std::size_t>(8, 20)(rng);
    becca::LearningParams params;
    params.max_length = std::uniform_int_distribution<std::size_t>(2, 8)(rng);
    becca::SequenceLibrary<W> lib(params, n_bits);
    std::vector<std::uint64_t> ids;
    const int size = std::uniform_int_distribution<int>(0, 300)(rng);
    for (int i = 0; i < size; ++i) {
      std::vector<becca::State<W>> seq{random_state<W>(rng, n_bits, 2)};
      const std::size_t length = std::uniform_int_distribution<std::size_t>(2, params.max_length)(rng);
      for (std::size_t k = 1; k < length; ++k) seq.push_back(random_state<W>(rng, n_bits, 4));
      ids.push_back(lib.add(seq).id);
    }
    for (const std::uint64_t id : ids) {
      const int change = std::uniform_int_distribution<int>(0, 4)(rng);
      if (!lib.contains(id)) continue;
      if (change == 0) lib.reinforce(id);
      if (change >= 3) lib.weaken(id);
    }
    // Command mask: the top 2-3 bits.
    becca::State<W> mask;
    for (std::size_t b = n_bits - std::uniform_int_distribution<std::size_t>(2, 3)(rng); b < n_bits; ++b) mask.set(b);
    for (int query = 0; query < 8; ++query) {
      becca::State<W> goal_mask;
      goal_mask.set(std::uniform_int_distribution<std::size_t>(0, n_bits - 1)(rng));
      const becca::Goal<W> goal(goal_mask);
      const becca::State<W> state = random_state<W>(rng, n_bits, 6);
      becca::PlanWeighing weighing;
      weighing.failure_weight = std::uniform_real_distribution<double>(0.0, 2.0)(rng);
      // Sometimes one entry short of the longest steps_to_goal: both must throw alike.
      const std::size_t entries = params.max_length - (query == 7 ? 1 : 0);
      for (std::size_t k = 0; k < entries; ++k) weighing.discount_power.push_back(std::pow(0.9, double(k) - 1.0));
      if (query % 3 == 1) weighing.max_steps = std::uniform_int_distribution<std::size_t>(0, params.max_length)(rng);
      bool reference_threw = false, one_pass_threw = false, uncounted_threw = false;
      becca::PlanChoice<W> expected, found, uncounted;
      try {
        expected = becca::choose_plan(lib.plans(state, goal, true), mask, weighing);
      } catch (const std::invalid_argument&) {
        reference_threw = true;
      }
      try {
        found = becca::choose_plan(lib, state, goal, mask, weighing);
      } catch (const std::invalid_argument&) {
        one_pass_threw = true;
      }
      becca::PlanWeighing choice_only = weighing;
      choice_only.counts = false;
      try {
        uncounted = becca::choose_plan(lib, state, goal, mask, choice_only);
      } catch (const std::invalid_argument&) {
        uncounted_threw = true;
      }
      ASSERT_EQ(one_pass_threw, reference_threw) << "trial " << trial << " query " << query;
      ASSERT_EQ(uncounted_threw, reference_threw) << "trial " << trial << " query " << query;
      if (reference_threw) continue;
      EXPECT_EQ(found.matches, expected.matches);
      EXPECT_EQ(found.reaching, expected.reaching);
      EXPECT_EQ(found.eligible, expected.eligible);
      // When no stored sequence can reach the goal the one pass only counts the matches.
      const bool reachable = lib.may_reach(goal);
      EXPECT_EQ(found.commands, reachable ? expected.commands : 0u);
      unreachable += !reachable && expected.matches > 0;
      expect_same_choice(found, expected);
      // counts = false: the same choice; the counts are skipped only when nothing is eligible.
      EXPECT_EQ(uncounted.matches, expected.matches);
      expect_same_choice(uncounted, expected);
      if (uncounted.counted) {
        EXPECT_EQ(uncounted.reaching, expected.reaching);
        EXPECT_EQ(uncounted.eligible, expected.eligible);
      } else {
        EXPECT_NE(weighing.max_steps, std::numeric_limits<std::size_t>::max());
        EXPECT_EQ(expected.eligible, 0u);
        EXPECT_EQ(uncounted.reaching, 0u);
        ++skipped;
      }
      // has_plan_within against the plan list: a plan reaching the goal in fewer steps.
      const std::size_t bound = weighing.max_steps == std::numeric_limits<std::size_t>::max()
                                    ? params.max_length
                                    : weighing.max_steps;
      bool within = false;
      for (const auto& plan : lib.plans(state, goal, true)) within |= plan.reaches_goal && plan.steps_to_goal < bound;
      EXPECT_EQ(lib.has_plan_within(state, goal, bound), within) << "trial " << trial << " query " << query;
      bounded_chosen += expected.chosen && weighing.max_steps != std::numeric_limits<std::size_t>::max();
      chosen += expected.chosen;
      ++compared;
    }
  }
  // The comparisons covered choices made, not only empty ones, and the shortcut with matches.
  EXPECT_GT(chosen, compared / 5);
  EXPECT_GT(unreachable, 0);
  // counts = false took its shortcut, and also chose under a bound.
  EXPECT_GT(skipped, 0);
  EXPECT_GT(bounded_chosen, 0);
}

TEST(PlanChoiceOnePass, SameChoiceAsOverThePlanList64) { compare<64>(21, 120); }
TEST(PlanChoiceOnePass, SameChoiceAsOverThePlanList256) { compare<256>(22, 40); }

}  // namespace

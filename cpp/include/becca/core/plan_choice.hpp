// The Planner's choice among the plans from a state (python/becca_cpp/planner.py, steps 3-4
// of its rule; docs/agent.md), computed in one pass over the plans instead of as NumPy
// columns. It is the same arithmetic as the Planner's reference path, in the same order, so
// the results are bit-identical with it:
//
//   value of a plan reaching the goal in k steps = weight * discount_power[k]
//   value of a sequence that does not reach it  = (-failure_weight) * weight
//   score of a command = the sum of the values of the sequences whose element 1 holds that
//     command (its bits under the command mask), added in ascending id order starting from
//     +0.0 (what numpy.bincount does with the plan_table rows);
//   eligible plans = the plans reaching the goal, with steps_to_goal < max_steps;
//   chosen command = the highest-scoring command some eligible plan starts with, taken in
//     the order of the eligible plans (numpy.argmax: the first maximum; a NaN wins at once);
//   chosen plan = that command's most valuable eligible plan (numpy.argmax again: ties go to
//     the lowest id).
//
// The products and sums are written as separate statements and the library is built with
// -std=c++17 (no GNU extensions), where GCC does not contract a * b + c into a fused
// multiply-add; a fused one would round differently from NumPy.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/core/sequence_library.hpp"
#include "becca/core/state.hpp"

namespace becca {

// How plans are weighed (the Planner's parameters).
struct PlanWeighing {
  // Value per unit weight of a plan reaching the goal in k steps, indexed by k (the Planner's
  // discount ** (k - 1)). Must have an entry for every steps_to_goal met (also for the
  // sequences that do not reach the goal, whose steps_to_goal is length - 1).
  std::vector<double> discount_power;
  // A sequence that does not reach the goal is worth -failure_weight * weight.
  double failure_weight = 1.0;
  // Only plans with steps_to_goal < max_steps are eligible (re-planning: shorter than what
  // the followed plan still needs). The scores still count every sequence.
  std::size_t max_steps = std::numeric_limits<std::size_t>::max();
  // False: the caller wants only the choice. With a max_steps bound, the library's matches are
  // then first searched for an eligible plan (SequenceLibrary::has_plan_within), and when there
  // is none the weighing pass is skipped: `matches` is set, `counted` is false and the other
  // counts are left 0. The choice is the same either way.
  bool counts = true;
};

// The outcome of choose_plan.
template <std::size_t W>
struct PlanChoice {
  std::size_t matches = 0;   // matching sequences (the plans given)
  std::size_t reaching = 0;  // of them, those reaching the goal
  std::size_t eligible = 0;  // of those, the ones with steps_to_goal < max_steps
  std::size_t commands = 0;  // distinct commands the weighed sequences start with (see below)
  bool counted = true;       // false: reaching, eligible and commands were not counted (PlanWeighing::counts)
  bool chosen = false;       // eligible > 0: the fields below are set
  State<W> command;          // the chosen command: element 1 of its plans & command mask
  double score = 0.0;        // its score (sum of its sequences' values)
  std::uint64_t id = 0;      // its most valuable eligible plan
  std::size_t steps_to_goal = 0;
  double value = 0.0;        // that plan's value
};

namespace detail {
// numpy.argmax's rule for "candidate replaces the maximum so far": strictly greater, or NaN
// (a NaN maximum is never replaced, as NumPy stops at the first NaN).
inline bool argmax_replaces(double candidate, double best) {
  return !std::isnan(best) && !(candidate <= best);
}

// The library's private steps over one list of matches, for choose_plan below: the list is
// made once and serves both the search for an eligible plan and the weighing.
template <std::size_t W>
struct PlanQuery {
  static void matches(const SequenceLibrary<W>& library, const State<W>& state, std::vector<std::size_t>& slots) {
    library.matching_slots_of(state, slots);
  }
  static bool has_plan_within(const SequenceLibrary<W>& library, const std::vector<std::size_t>& slots,
                              const Goal<W>& goal, std::size_t max_steps) {
    return library.has_plan_within(slots, goal, max_steps);
  }
  template <class Visit>
  static void visit_plans(const SequenceLibrary<W>& library, std::vector<std::size_t>& slots, const Goal<W>& goal,
                          Visit&& visit) {
    library.visit_plans_in(slots, goal, visit);
  }
};
}  // namespace detail

// Applies the rule above to `plans` (SequenceLibrary::plans with include_failures = true, in
// ascending id order). Throws std::invalid_argument when a steps_to_goal has no entry in
// weighing.discount_power.
template <std::size_t W>
PlanChoice<W> choose_plan(const std::vector<Plan<W>>& plans, const State<W>& command_mask,
                          const PlanWeighing& weighing) {
  PlanChoice<W> out;
  out.matches = plans.size();
  const std::size_t n = plans.size();
  const double neg_failure = -weighing.failure_weight;
  std::vector<double> values(n);
  std::vector<std::size_t> group(n);  // index of the command in `bits` / `scores`
  std::vector<State<W>> bits;
  std::vector<double> scores;
  for (std::size_t i = 0; i < n; ++i) {
    const Plan<W>& p = plans[i];
    if (p.steps_to_goal >= weighing.discount_power.size())
      throw std::invalid_argument("discount_power has " + std::to_string(weighing.discount_power.size()) +
                                  " entries, a plan needs index " + std::to_string(p.steps_to_goal));
    double value;
    if (p.reaches_goal) {
      value = p.weight * weighing.discount_power[p.steps_to_goal];
    } else {
      value = neg_failure * p.weight;
    }
    values[i] = value;
    const State<W> command = p.next_state & command_mask;
    std::size_t g = 0;
    while (g < bits.size() && bits[g] != command) ++g;
    if (g == bits.size()) {
      bits.push_back(command);
      scores.push_back(0.0);
    }
    group[i] = g;
    const double sum = scores[g] + value;
    scores[g] = sum;
  }
  out.commands = bits.size();

  // The command: first maximum of the scores, over the eligible plans in order.
  bool found = false;
  std::size_t best_group = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Plan<W>& p = plans[i];
    if (!p.reaches_goal) continue;
    ++out.reaching;
    if (p.steps_to_goal >= weighing.max_steps) continue;
    ++out.eligible;
    if (!found || detail::argmax_replaces(scores[group[i]], scores[best_group])) best_group = group[i];
    found = true;
  }
  if (!found) return out;

  // Its plan: first maximum of the values of its eligible plans.
  std::size_t best_row = n;
  for (std::size_t i = 0; i < n; ++i) {
    const Plan<W>& p = plans[i];
    if (group[i] != best_group || !p.reaches_goal || p.steps_to_goal >= weighing.max_steps) continue;
    if (best_row == n || detail::argmax_replaces(values[i], values[best_row])) best_row = i;
  }
  out.chosen = true;
  out.command = bits[best_group];
  out.score = scores[best_group];
  out.id = plans[best_row].id;
  out.steps_to_goal = plans[best_row].steps_to_goal;
  out.value = values[best_row];
  return out;
}

// Known danger of each command from a state (beyond the paper; docs/algorithm.md, "Hazards"):
// for every matching sequence that reaches the hazard in k steps (an element after the first
// satisfies it), weight * discount_power[k] is added to the danger of the command its element 1
// holds, in ascending id order from +0.0. Commands in the order first met; a command with no
// such sequence is not listed (danger 0).
template <std::size_t W>
struct HazardDanger {
  std::vector<State<W>> commands;
  std::vector<double> danger;
  // The danger of `command` (0.0 when it is not listed).
  double of(const State<W>& command) const {
    for (std::size_t i = 0; i < commands.size(); ++i)
      if (commands[i] == command) return danger[i];
    return 0.0;
  }
  bool empty() const { return commands.empty(); }
};

// Throws std::invalid_argument when a steps_to_goal has no entry in discount_power.
template <std::size_t W>
HazardDanger<W> hazard_danger(const SequenceLibrary<W>& library, const State<W>& state, const Goal<W>& hazard,
                              const State<W>& command_mask, const std::vector<double>& discount_power) {
  HazardDanger<W> out;
  if (!library.may_reach(hazard)) return out;
  std::vector<std::size_t> slots;
  detail::PlanQuery<W>::matches(library, state, slots);
  const auto mask = to_words<W>(command_mask);
  constexpr std::size_t kWords = kWordsPerState<W>;
  detail::PlanQuery<W>::visit_plans(library, slots, hazard, [&](std::uint64_t, bool reaches, std::size_t steps,
                                                                 double weight, const std::uint64_t* next_state) {
    if (!reaches) return;
    if (steps >= discount_power.size())
      throw std::invalid_argument("discount_power has " + std::to_string(discount_power.size()) +
                                  " entries, a plan needs index " + std::to_string(steps));
    StateWords<W> words;
    for (std::size_t j = 0; j < kWords; ++j) words[j] = next_state[j] & mask[j];
    const State<W> command = from_words<W>(words.data());
    std::size_t g = 0;
    while (g < out.commands.size() && out.commands[g] != command) ++g;
    if (g == out.commands.size()) {
      out.commands.push_back(command);
      out.danger.push_back(0.0);
    }
    const double value = weight * discount_power[steps];
    const double sum = out.danger[g] + value;
    out.danger[g] = sum;
  });
  return out;
}

// choose_plan(library.plans(state, goal, true), command_mask, weighing) in one pass over the
// matching sequences, without building the Plan list: the same values, scores, order and
// exceptions (tests/cpp/test_plan_choice_one_pass.cpp compares the two). One shortcut: when no
// stored sequence holds every bit of a goal mask after its first element
// (SequenceLibrary::may_reach), no match can reach the goal and nothing can be chosen, so the
// matches are only counted; nothing is weighed and `commands` is 0. (Only when discount_power
// covers every length the library holds, so that the full pass could not have thrown.)
//
// With `danger` (hazards, beyond the paper): each command's score is lowered by hazard_weight *
// its danger (HazardDanger::of) after the sum, before the choice.
template <std::size_t W>
PlanChoice<W> choose_plan(const SequenceLibrary<W>& library, const State<W>& state, const Goal<W>& goal,
                          const State<W>& command_mask, const PlanWeighing& weighing,
                          const HazardDanger<W>* danger = nullptr, double hazard_weight = 1.0) {
  if (weighing.discount_power.size() >= library.max_length() && !library.may_reach(goal)) {
    PlanChoice<W> out;
    out.matches = library.count_matching(state);
    return out;
  }
  struct Row {
    std::uint64_t id;
    double value;
    std::size_t group;
    std::size_t steps_to_goal;
    bool reaches_goal;
  };
  // Kept between calls on a thread (a call runs on one thread and calls nothing that chooses).
  // Reached through one reference: each use of a thread_local in a shared library is a call.
  struct Scratch {
    std::vector<std::size_t> slots;
    std::vector<Row> rows;
    std::vector<StateWords<W>> bits;  // the distinct commands, as words
    std::vector<double> scores;
  };
  thread_local Scratch thread_scratch;
  Scratch& scratch = thread_scratch;
  std::vector<Row>& rows = scratch.rows;
  std::vector<StateWords<W>>& bits = scratch.bits;
  std::vector<double>& scores = scratch.scores;
  PlanChoice<W> out;
  using Query = detail::PlanQuery<W>;
  Query::matches(library, state, scratch.slots);
  if (!weighing.counts && weighing.max_steps != std::numeric_limits<std::size_t>::max() &&
      weighing.discount_power.size() >= library.max_length() &&
      !Query::has_plan_within(library, scratch.slots, goal, weighing.max_steps)) {
    // Nothing eligible, and (as above) the full pass could not have thrown: only the count.
    out.matches = scratch.slots.size();
    out.counted = false;
    return out;
  }
  const double neg_failure = -weighing.failure_weight;
  const auto mask = to_words<W>(command_mask);
  constexpr std::size_t kWords = kWordsPerState<W>;
  rows.clear();
  bits.clear();
  scores.clear();
  Query::visit_plans(library, scratch.slots, goal, [&](std::uint64_t id, bool reaches_goal, std::size_t steps_to_goal,
                                                       double weight, const std::uint64_t* next_state) {
    if (steps_to_goal >= weighing.discount_power.size())
      throw std::invalid_argument("discount_power has " + std::to_string(weighing.discount_power.size()) +
                                  " entries, a plan needs index " + std::to_string(steps_to_goal));
    double value;
    if (reaches_goal) {
      value = weight * weighing.discount_power[steps_to_goal];
    } else {
      value = neg_failure * weight;
    }
    StateWords<W> command;
    for (std::size_t j = 0; j < kWords; ++j) command[j] = next_state[j] & mask[j];
    std::size_t g = 0;
    while (g < bits.size() && !words_equal(bits[g].data(), command.data(), kWords)) ++g;
    if (g == bits.size()) {
      bits.push_back(command);
      scores.push_back(0.0);
    }
    const double sum = scores[g] + value;
    scores[g] = sum;
    rows.push_back(Row{id, value, g, steps_to_goal, reaches_goal});
  });
  const std::size_t n = rows.size();
  out.matches = n;
  out.commands = bits.size();
  if (danger != nullptr && !danger->empty()) {
    for (std::size_t g = 0; g < bits.size(); ++g) {
      const double penalty = hazard_weight * danger->of(from_words<W>(bits[g].data()));
      const double lowered = scores[g] - penalty;
      scores[g] = lowered;
    }
  }

  // The command: first maximum of the scores, over the eligible plans in order.
  bool found = false;
  std::size_t best_group = 0;
  for (const Row& r : rows) {
    if (!r.reaches_goal) continue;
    ++out.reaching;
    if (r.steps_to_goal >= weighing.max_steps) continue;
    ++out.eligible;
    if (!found || detail::argmax_replaces(scores[r.group], scores[best_group])) best_group = r.group;
    found = true;
  }
  if (!found) return out;

  // Its plan: first maximum of the values of its eligible plans.
  std::size_t best_row = n;
  for (std::size_t i = 0; i < n; ++i) {
    const Row& r = rows[i];
    if (r.group != best_group || !r.reaches_goal || r.steps_to_goal >= weighing.max_steps) continue;
    if (best_row == n || detail::argmax_replaces(r.value, rows[best_row].value)) best_row = i;
  }
  out.chosen = true;
  out.command = from_words<W>(bits[best_group].data());
  out.score = scores[best_group];
  out.id = rows[best_row].id;
  out.steps_to_goal = rows[best_row].steps_to_goal;
  out.value = rows[best_row].value;
  return out;
}

}  // namespace becca

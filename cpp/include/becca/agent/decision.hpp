// What the Planner decided at one step (python/becca_cpp/planner.py, Decision and the decision
// kinds; docs/agent.md, "The Planner"). The Agent carries a decision out: it alone tells the
// Engine to follow or to cancel a plan; the Planner only reads the Engine.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/core/goal.hpp"
#include "becca/core/state.hpp"

namespace becca::agent {

// The kinds of decision, in Python's order (planner.DECISIONS). Their names (decision_name)
// are Python's strings, which the agent file and Planner.last_decision hold.
enum class DecisionKind {
  follow,              // started following a new plan
  continue_plan,       // issued the next command of the plan being followed ("continue")
  follow_chain,        // started following one sequence of a chained plan
  explore_unfamiliar,  // no stored sequence starts with the current state
  explore_no_plan,     // sequences match, but no plan (nor chain) is good enough
  explore_epsilon,     // a good plan exists; the exploration schedule chose to explore
};

inline constexpr std::size_t kDecisionKinds = 6;

inline const char* decision_name(DecisionKind kind) {
  switch (kind) {
    case DecisionKind::follow: return "follow";
    case DecisionKind::continue_plan: return "continue";
    case DecisionKind::follow_chain: return "follow_chain";
    case DecisionKind::explore_unfamiliar: return "explore_unfamiliar";
    case DecisionKind::explore_no_plan: return "explore_no_plan";
    case DecisionKind::explore_epsilon: return "explore_epsilon";
  }
  return "follow";
}

// The kind named `name` (one of Python's strings), std::invalid_argument otherwise.
inline DecisionKind decision_kind(const std::string& name) {
  for (std::size_t i = 0; i < kDecisionKinds; ++i) {
    const auto kind = static_cast<DecisionKind>(i);
    if (name == decision_name(kind)) return kind;
  }
  throw std::invalid_argument("unknown decision kind '" + name +
                              "' (expected follow, continue, follow_chain, explore_unfamiliar, explore_no_plan or "
                              "explore_epsilon)");
}

template <std::size_t W>
struct Decision {
  // The command to issue now (only command bits set).
  State<W> command;
  DecisionKind kind = DecisionKind::explore_unfamiliar;
  // The sequence started (follow, follow_chain) or continued (continue); none when exploring.
  std::optional<std::uint64_t> plan;
  // follow / follow_chain: the horizon to give engine.follow(plan, steps_to_goal).
  std::optional<std::size_t> steps_to_goal;
  // On a chain segment (follow_chain, or continue along one): the junction the Engine judges
  // the segment against instead of the goal.
  std::optional<Goal<W>> subgoal;
  // Ids of the chain's sequences still to come after `plan` (empty off a chain).
  std::vector<std::uint64_t> chain;
  // The plan the Engine follows is to be cancelled first (evicted, or replaced by re-planning).
  bool cancel = false;
  // Index of `command` in the action set when exploring (the row drawn), else none.
  std::optional<std::size_t> action_index;

  bool starts_plan() const { return kind == DecisionKind::follow || kind == DecisionKind::follow_chain; }
};

}  // namespace becca::agent

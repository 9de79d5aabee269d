// The rules of the Agent's learned parts, from the dicts Python gives to their C++ configs:
// shared by the parts' own bindings (bind_learned_projection.cpp, bind_goal_replay.cpp) and the
// C++ Agent's (bind_agent.cpp), so each rule is read one way.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>

#include "becca/agent/goal_replay.hpp"
#include "becca/agent/learned_projection.hpp"
#include "rule.hpp"

namespace becca_bindings {

namespace py = pybind11;

// A learned_context rule as LearnedProjection.checked_rule returns it (every key but
// max_frequency present and of its type) as the C++ config; validate() checks the ranges.
inline becca::agent::LearnedContextConfig learned_config_of(const py::dict& rule) {
  becca::agent::LearnedContextConfig c;
  c.min_frequency = rule["min_frequency"].cast<double>();
  c.min_recurrence = rule["min_recurrence"].cast<double>();
  c.min_lift = rule["min_lift"].cast<double>();
  c.by_lift = rule["by_lift"].cast<bool>();
  c.tails_on_success = rule["tails_on_success"].cast<bool>();
  c.erase_loops = rule["erase_loops"].cast<bool>();
  if (rule.contains("max_frequency")) c.max_frequency = rule["max_frequency"].cast<double>();
  c.per_goal = rule["per_goal"].cast<bool>();
  c.narrow_after = rule["narrow_after"].cast<std::int64_t>();
  c.narrow_slow = rule["narrow_slow"].cast<bool>();
  c.validate();
  return c;
}

// A goal_replay rule (any subset of its keys, over the defaults), checked as the Python Agent
// checked it: unknown keys, then each key's type and range (ValueError naming it).
inline becca::agent::GoalReplayConfig goal_replay_config_of(const py::dict& value) {
  constexpr const char* kKeyword = "goal_replay";
  using becca::agent::GoalReplayConfig;
  refuse_unknown_keys(kKeyword, value, {"history", "node_budget", "set_view", "hold_view", "scoped"});
  GoalReplayConfig c;
  if (value.contains("history"))
    c.history = rule_int(kKeyword, "history", value["history"], 1, GoalReplayConfig::kMaxHistory);
  if (value.contains("node_budget")) c.node_budget = rule_int(kKeyword, "node_budget", value["node_budget"], 1, 2147483647);
  if (value.contains("set_view")) c.set_view = rule_bool(kKeyword, "set_view", value["set_view"]);
  if (value.contains("hold_view")) c.hold_view = rule_bool(kKeyword, "hold_view", value["hold_view"]);
  if (value.contains("scoped")) c.scoped = rule_bool(kKeyword, "scoped", value["scoped"]);
  c.validate();
  return c;
}

}  // namespace becca_bindings

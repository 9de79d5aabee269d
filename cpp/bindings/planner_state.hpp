// The Planner's saved state (becca::agent::PlannerState) to and from the dict bc.Planner's
// get_state returns and the keywords its set_state passes, shared by _core.Planner
// (bind_planner.cpp) and NativeAgent's Planner (bind_agent.cpp). Bounds are Planner::set_state's.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "becca/agent/decision.hpp"
#include "becca/agent/planner.hpp"

namespace becca_bindings {

namespace py = pybind11;

inline py::object optional_int(const std::optional<std::uint64_t>& v) {
  return v ? py::object(py::int_(*v)) : py::object(py::none());
}

inline py::object kind_object(const std::optional<becca::agent::DecisionKind>& kind) {
  return kind ? py::object(py::str(becca::agent::decision_name(*kind))) : py::object(py::none());
}

inline py::tuple ids_tuple(const std::vector<std::uint64_t>& ids) {
  py::tuple out(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) out[i] = py::int_(ids[i]);
  return out;
}

// get_state's dict, in its key order; `subgoal` is the sub-goal's masks (an array) or None.
inline py::dict planner_state_dict(const becca::agent::PlannerState& st, const py::object& subgoal) {
  py::dict d;
  d["steps"] = py::int_(st.steps);
  d["last_decision"] = kind_object(st.last_decision);
  d["last_plan_id"] = optional_int(st.last_plan_id);
  d["subgoal"] = subgoal;
  py::list rest;
  for (const auto id : st.chain_rest) rest.append(py::int_(id));
  d["chain_rest"] = rest;
  d["chain_final_steps"] = py::int_(st.chain_final_steps);
  d["chains_started"] = py::int_(st.chains_started);
  d["junctions_reached"] = py::int_(st.junctions_reached);
  d["follow_steps"] = py::int_(st.follow_steps);
  d["replans"] = py::int_(st.replans);
  d["empty_searches"] = py::int_(st.empty_searches);
  d["skip_searches"] = py::int_(st.skip_searches);
  d["next_search"] = py::int_(st.next_search);
  return d;
}

// set_state's keywords (all but the sub-goal) as a PlannerState.
inline becca::agent::PlannerState planner_state_of(std::uint64_t steps, const std::optional<std::string>& last_decision,
                                                   const std::optional<std::uint64_t>& last_plan_id,
                                                   const std::vector<std::uint64_t>& chain_rest,
                                                   std::uint64_t chain_final_steps, std::uint64_t chains_started,
                                                   std::uint64_t junctions_reached, std::uint64_t follow_steps,
                                                   std::uint64_t replans, std::uint64_t empty_searches,
                                                   std::uint64_t skip_searches, std::uint64_t next_search) {
  becca::agent::PlannerState st;
  st.steps = steps;
  if (last_decision) st.last_decision = becca::agent::decision_kind(*last_decision);
  st.last_plan_id = last_plan_id;
  st.chain_rest = chain_rest;
  st.chain_final_steps = chain_final_steps;
  st.chains_started = chains_started;
  st.junctions_reached = junctions_reached;
  st.follow_steps = follow_steps;
  st.replans = replans;
  st.empty_searches = empty_searches;
  st.skip_searches = skip_searches;
  st.next_search = next_search;
  return st;
}

}  // namespace becca_bindings

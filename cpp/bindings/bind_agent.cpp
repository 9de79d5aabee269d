// NativeAgent: becca::agent::Agent (agent.hpp) for Python, the whole learner in C++. The
// binding translates only: the masks, goals and states from NumPy, the preset by name, the
// results back (the command as a bool array, the event and the decision by Python's names);
// the step runs in C++ with the GIL released (a mutex of the binding serialises the calls, the
// Agent's own mutex the C++ ones). The width
// is the smallest of 64, 256, 1024 that holds n_bits, as the Engine's binding chooses it.
// bc.Agent is still the Python class (agent.py); this is the C++ Agent beside it, so a test can
// run the two side by side (tests/python/agent/test_native_agent.py).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "becca/agent/agent.hpp"
#include "becca/agent/agent_file.hpp"
#include "becca/core/persistence.hpp"
#include "checked.hpp"
#include "common.hpp"
#include "goal.hpp"
#include "random_state.hpp"
#include "rule.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;
namespace ba = becca::agent;
using becca_bindings::kMaxBits;

namespace {

using AnyAgent = std::variant<std::unique_ptr<ba::Agent<64>>, std::unique_ptr<ba::Agent<256>>,
                              std::unique_ptr<ba::Agent<1024>>>;

py::dict config_dict(const ba::AgentConfig& c) {
  py::dict engine;
  engine["max_length"] = c.engine.max_length;
  engine["initial_weight"] = c.engine.initial_weight;
  engine["reinforce_amount"] = c.engine.reinforce_amount;
  engine["weaken_factor"] = c.engine.weaken_factor;
  engine["drop_threshold"] = c.engine.drop_threshold;
  engine["capacity"] = c.engine.capacity;
  py::dict recording;
  recording["record"] = c.recording.enabled;
  recording["recurrence_threshold"] = c.recording.recurrence_threshold;
  recording["candidate_capacity"] = c.recording.candidate_capacity;
  recording["forget_after"] = c.recording.forget_after;
  recording["max_window"] = c.recording.max_window;
  py::dict planner;
  planner["exploration"] = py::make_tuple(c.planner.exploration.start, c.planner.exploration.end,
                                          c.planner.exploration.half_life);
  planner["discount"] = c.planner.discount;
  planner["failure_weight"] = c.planner.failure_weight;
  planner["min_score"] = c.planner.min_score;
  planner["chains"] = c.planner.chains;
  planner["max_hops"] = c.planner.max_hops;
  planner["node_budget"] = c.planner.node_budget;
  planner["max_chains"] = c.planner.max_chains;
  planner["replan"] = c.planner.replan;
  planner["chain_cache"] = c.planner.chain_cache;
  planner["chain_backoff"] = c.planner.chain_backoff;
  planner["chain_interval"] = c.planner.chain_interval;
  planner["work_budget"] = c.planner.work_budget;
  planner["discount_power"] = c.planner.discount_power;
  // (the hazard keys only when set, as bc.Planner.get_config gives them)
  if (c.planner.hazard_weight != 1.0) planner["hazard_weight"] = c.planner.hazard_weight;
  if (!c.planner.hazard_explore_with_goal) planner["hazard_explore_with_goal"] = false;
  if (c.planner.hazard_goal_explore_horizon != 0)
    planner["hazard_goal_explore_horizon"] = c.planner.hazard_goal_explore_horizon;
  py::dict out;
  out["engine"] = engine;
  out["recording"] = recording;
  out["planner"] = planner;
  if (c.learned_context) {
    const auto& l = *c.learned_context;
    py::dict d;
    d["min_frequency"] = l.min_frequency;
    d["min_recurrence"] = l.min_recurrence;
    d["min_lift"] = l.min_lift;
    d["by_lift"] = l.by_lift;
    d["tails_on_success"] = l.tails_on_success;
    d["erase_loops"] = l.erase_loops;
    d["max_frequency"] = l.max_frequency;
    d["per_goal"] = l.per_goal;
    d["narrow_after"] = l.narrow_after;
    d["narrow_slow"] = l.narrow_slow;
    out["learned_context"] = d;
  } else {
    out["learned_context"] = py::none();
  }
  if (c.coarse_record_view) {
    const auto& v = *c.coarse_record_view;
    py::dict d;
    d["min_support"] = v.min_support;
    d["max_frequency"] = v.max_frequency;
    d["first_update"] = v.first_update;
    d["require_cover"] = v.require_cover;
    d["only_if_refined"] = v.only_if_refined;
    out["coarse_record_view"] = d;
  } else {
    out["coarse_record_view"] = py::none();
  }
  if (c.goal_replay) {
    const auto& g = *c.goal_replay;
    py::dict d;
    d["history"] = g.history;
    d["node_budget"] = g.node_budget;
    d["set_view"] = g.set_view;
    d["hold_view"] = g.hold_view;
    d["scoped"] = g.scoped;
    out["goal_replay"] = d;
  } else {
    out["goal_replay"] = py::none();
  }
  return out;
}

ba::AgentConfig preset_or_error(const std::string& name) {
  try {
    return ba::AgentConfig::preset(name);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}


// The engine and planner groups as dicts of Python's names (bc.Agent's engine= / planner=
// keywords), over the preset's values: only the types are checked here, the ranges by
// AgentConfig::validate (ValueError naming the parameter).
void apply_engine(ba::AgentConfig& c, const py::dict& d) {
  becca_bindings::refuse_unknown_keys("engine", d,
                                      {"max_length", "initial_weight", "reinforce_amount", "weaken_factor",
                                       "drop_threshold", "capacity", "record", "recurrence_threshold",
                                       "candidate_capacity", "forget_after", "max_window"});
  constexpr std::int64_t kBig = INT64_MAX;
  const auto size = [&](const char* key) {
    return static_cast<std::size_t>(becca_bindings::rule_int("engine", key, d[key], 0, kBig));
  };
  const auto number = [&](const char* key) {
    return becca_bindings::rule_number("engine", key, d[key], -INFINITY, INFINITY, "(-inf, inf)");
  };
  if (d.contains("max_length")) c.engine.max_length = size("max_length");
  if (d.contains("initial_weight")) c.engine.initial_weight = number("initial_weight");
  if (d.contains("reinforce_amount")) c.engine.reinforce_amount = number("reinforce_amount");
  if (d.contains("weaken_factor")) c.engine.weaken_factor = number("weaken_factor");
  if (d.contains("drop_threshold")) c.engine.drop_threshold = number("drop_threshold");
  if (d.contains("capacity")) c.engine.capacity = size("capacity");
  if (d.contains("record")) c.recording.enabled = becca_bindings::rule_bool("engine", "record", d["record"]);
  if (d.contains("recurrence_threshold")) c.recording.recurrence_threshold = size("recurrence_threshold");
  if (d.contains("candidate_capacity")) c.recording.candidate_capacity = size("candidate_capacity");
  if (d.contains("forget_after")) c.recording.forget_after = size("forget_after");
  if (d.contains("max_window")) c.recording.max_window = size("max_window");
}

void apply_planner(ba::AgentConfig& c, const py::dict& d) {
  becca_bindings::refuse_unknown_keys("planner", d,
                                      {"exploration", "discount", "failure_weight", "min_score", "chains", "max_hops",
                                       "node_budget", "max_chains", "replan", "chain_cache", "chain_backoff",
                                       "chain_interval", "work_budget", "hazard_weight", "hazard_explore_with_goal",
                                       "hazard_goal_explore_horizon"});
  constexpr std::int64_t kBig = INT64_MAX;
  const auto size = [&](const char* key) {
    return static_cast<std::size_t>(becca_bindings::rule_int("planner", key, d[key], 0, kBig));
  };
  const auto number = [&](const char* key) {
    return becca_bindings::rule_number("planner", key, d[key], -INFINITY, INFINITY, "(-inf, inf)");
  };
  const auto flag = [&](const char* key) { return becca_bindings::rule_bool("planner", key, d[key]); };
  if (d.contains("exploration")) {
    const auto t = d["exploration"].cast<std::vector<double>>();
    if (t.size() != 3) throw py::value_error("planner['exploration']: expected (start, end, half_life)");
    c.planner.exploration = ba::ExplorationSchedule{t[0], t[1], t[2]};
  }
  if (d.contains("discount")) {
    c.planner.discount = number("discount");
    c.planner.discount_power.clear();  // std::pow's table for another discount (see discount_power=)
  }
  if (d.contains("failure_weight")) c.planner.failure_weight = number("failure_weight");
  if (d.contains("min_score")) c.planner.min_score = number("min_score");
  if (d.contains("chains")) c.planner.chains = flag("chains");
  if (d.contains("max_hops")) c.planner.max_hops = size("max_hops");
  if (d.contains("node_budget")) c.planner.node_budget = size("node_budget");
  if (d.contains("max_chains")) c.planner.max_chains = size("max_chains");
  if (d.contains("replan")) c.planner.replan = flag("replan");
  if (d.contains("chain_cache")) c.planner.chain_cache = flag("chain_cache");
  if (d.contains("chain_backoff")) c.planner.chain_backoff = size("chain_backoff");
  if (d.contains("chain_interval")) c.planner.chain_interval = size("chain_interval");
  if (d.contains("work_budget")) c.planner.work_budget = size("work_budget");
  if (d.contains("hazard_weight")) c.planner.hazard_weight = number("hazard_weight");
  if (d.contains("hazard_explore_with_goal"))
    c.planner.hazard_explore_with_goal = flag("hazard_explore_with_goal");
  if (d.contains("hazard_goal_explore_horizon"))
    c.planner.hazard_goal_explore_horizon = static_cast<std::size_t>(becca_bindings::rule_int(
        "planner", "hazard_goal_explore_horizon", d["hazard_goal_explore_horizon"], 0,
        static_cast<std::int64_t>(becca::kMaxSequenceLength)));
}

std::optional<ba::Bits> mask_or_none(const py::object& mask, std::size_t n_bits, const char* what) {
  if (mask.is_none()) return std::nullopt;
  return becca_bindings::to_bools(mask, n_bits, what);
}

// A goal-like value at width W, or none; a mask-size error names `what` ("goal", "hazard").
template <std::size_t W>
std::optional<becca::Goal<W>> goal_at(const std::shared_ptr<becca_bindings::PyGoal>& g, std::size_t n_bits,
                                      const char* what) {
  if (!g) return std::nullopt;
  try {
    return g->template get<W>(n_bits);
  } catch (const py::value_error& e) {
    if (std::string(what) == "goal") throw;
    throw py::value_error(std::string(what) + ": " + e.what());
  }
}

py::object optional_name(const char* name, bool has) { return has ? py::object(py::str(name)) : py::object(py::none()); }

class PyNativeAgent {
 public:
  PyNativeAgent(std::int64_t n_bits, const py::handle& command_mask, const py::handle& goal,
                const py::object& seed, const std::string& preset, const py::object& commands,
                const py::object& discount_power, const py::object& engine, const py::object& planner,
                const py::object& context_mask, const py::object& record_view, const py::object& observation_mask,
                const py::object& hazard)
      : n_bits_(becca_bindings::checked_n_bits(n_bits)) {
    std::optional<std::uint64_t> s;
    if (!seed.is_none()) {
      if (!becca_bindings::is_python_int(seed) || seed.cast<py::int_>() < py::int_(0))
        throw py::value_error("seed: expected an int >= 0 or None, got " + becca_bindings::repr_of(seed));
      s = seed.cast<std::uint64_t>();
    }
    ba::AgentConfig config = preset_or_error(preset);
    if (!commands.is_none()) {
      auto rows = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(commands);
      if (!rows || rows.ndim() != 2 || static_cast<std::size_t>(rows.shape(1)) != n_bits_ || rows.shape(0) < 1)
        throw py::value_error("commands: expected a bool array (n_commands >= 1, " + std::to_string(n_bits_) + ")");
      for (py::ssize_t i = 0; i < rows.shape(0); ++i) {
        ba::Bits row(n_bits_);
        for (std::size_t b = 0; b < n_bits_; ++b) row[b] = rows.at(i, static_cast<py::ssize_t>(b));
        config.commands.push_back(std::move(row));
      }
    }
    for (const auto& [group, what] : {std::pair<const py::object*, const char*>{&engine, "engine"}, {&planner, "planner"}}) {
      if (group->is_none()) continue;
      if (!py::isinstance<py::dict>(*group)) throw py::value_error(std::string(what) + ": expected a dict or None");
      if (group == &engine) apply_engine(config, group->cast<py::dict>());
      else apply_planner(config, group->cast<py::dict>());
    }
    if (!discount_power.is_none()) config.planner.discount_power = discount_power.cast<std::vector<double>>();
    config.context_mask = mask_or_none(context_mask, n_bits_, "context_mask");
    config.record_view = mask_or_none(record_view, n_bits_, "record_view");
    config.observation_mask = mask_or_none(observation_mask, n_bits_, "observation_mask");
    const auto g = goal.is_none() ? nullptr : becca_bindings::as_goal(goal);
    const auto h = hazard.is_none() ? nullptr : becca_bindings::as_goal(hazard);
    if (!g && !h) throw py::value_error("goal: None and no hazard (an agent needs a goal, a hazard or both)");
    becca_bindings::at_width(n_bits_, [&](auto width) {
      constexpr std::size_t W = decltype(width)::value;
      const auto mask = becca_bindings::to_bitset<W>(command_mask, n_bits_, "command_mask");
      std::optional<becca::Goal<W>> goal_w = goal_at<W>(g, n_bits_, "goal");
      std::optional<becca::Goal<W>> hazard_w = goal_at<W>(h, n_bits_, "hazard");
      try {
        agent_ = std::make_unique<ba::Agent<W>>(n_bits_, mask, std::move(goal_w), std::move(hazard_w), s,
                                                std::move(config));
      } catch (const std::invalid_argument& e) {
        throw py::value_error(e.what());
      }
    });
  }

  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit([&](const auto& a) -> decltype(auto) { return f(*a); }, agent_);
  }

  py::array_t<bool> step(const py::handle& state) {
    becca_bindings::Locked lock(mutex_);
    return std::visit(
        [&](auto& a) {
          constexpr std::size_t W = std::decay_t<decltype(*a)>::width;
          const auto s = becca_bindings::to_bitset<W>(state, n_bits_, "state");
          becca::State<W> command;
          {
            py::gil_scoped_release release;
            command = a->step(s);
          }
          return becca_bindings::to_numpy<W>(command, n_bits_);
        },
        agent_);
  }

  // A goal-like value (goal or hazard) as a new bc.Goal, or None.
  template <std::size_t W>
  py::object goal_object(const std::optional<becca::Goal<W>>& goal) const {
    if (!goal) return py::none();
    return py::module_::import("becca_cpp._core").attr("Goal")(becca_bindings::states_to_numpy(goal->masks(), n_bits_));
  }

  py::object goal() const {
    becca_bindings::Locked lock(mutex_);
    return visit([&](const auto& a) { return goal_object(a.goal()); });
  }

  py::object hazard() const {
    becca_bindings::Locked lock(mutex_);
    return visit([&](const auto& a) { return goal_object(a.hazard()); });
  }

  void set_goal(const py::handle& goal) { set_goal_like(goal, false); }
  void set_hazard(const py::handle& hazard) { set_goal_like(hazard, true); }

  void set_goal_like(const py::handle& value, bool is_hazard) {
    const auto g = value.is_none() ? nullptr : becca_bindings::as_goal(value);
    becca_bindings::Locked lock(mutex_);
    std::visit(
        [&](auto& a) {
          constexpr std::size_t W = std::decay_t<decltype(*a)>::width;
          std::optional<becca::Goal<W>> copy = goal_at<W>(g, n_bits_, is_hazard ? "hazard" : "goal");
          try {
            py::gil_scoped_release release;
            if (is_hazard) a->set_hazard(std::move(copy));
            else a->set_goal(std::move(copy));
          } catch (const std::invalid_argument& e) {
            throw py::value_error(e.what());
          }
        },
        agent_);
  }

  py::bytes engine_bytes() const {
    becca_bindings::Locked lock(mutex_);
    std::vector<std::uint8_t> bytes;
    {
      py::gil_scoped_release release;
      bytes = std::visit([](const auto& a) { return becca::serialize(a->engine()); }, agent_);
    }
    return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }

  py::dict rng_state() const {
    becca_bindings::Locked lock(mutex_);
    return std::visit([](const auto& a) { return becca_bindings::pcg64_state_dict(a->rng()); }, agent_);
  }

  void set_rng_state(const py::handle& state) {
    const ba::PCG64State s = becca_bindings::pcg64_state_from_dict(state);
    becca_bindings::Locked lock(mutex_);
    std::visit([&](auto& a) { a->rng().set_state(s); }, agent_);
  }

  void reset() {
    becca_bindings::Locked lock(mutex_);
    std::visit([](auto& a) { a->reset(); }, agent_);
  }

  std::size_t n_bits() const { return n_bits_; }
  std::uint64_t steps() const {
    becca_bindings::Locked lock(mutex_);
    return visit([](const auto& a) { return a.steps(); });
  }
  py::object last_event() const {
    becca_bindings::Locked lock(mutex_);
    return visit([](const auto& a) {
      const auto e = a.last_event();
      return e ? py::object(py::str(becca::event_name(*e))) : py::object(py::none());
    });
  }
  py::object last_decision() const {
    becca_bindings::Locked lock(mutex_);
    return visit([](const auto& a) {
      const auto k = a.last_decision();
      return k ? py::object(py::str(ba::decision_name(*k))) : py::object(py::none());
    });
  }
  py::object last_plan_id() const {
    becca_bindings::Locked lock(mutex_);
    return visit([](const auto& a) {
      const auto& id = a.planner().state().last_plan_id;
      return id ? py::object(py::int_(*id)) : py::object(py::none());
    });
  }
  std::uint64_t projections_added() const {
    becca_bindings::Locked lock(mutex_);
    return visit([](const auto& a) { return a.projections_added(); });
  }
  std::size_t library_size() const {
    becca_bindings::Locked lock(mutex_);
    return visit([](const auto& a) { return a.engine().library().size(); });
  }
  py::dict config() const {
    becca_bindings::Locked lock(mutex_);
    return visit([](const auto& a) { return config_dict(a.config()); });
  }

  // --- The agent file (becca/agent/agent_file.hpp, version 2) ---------------------------
  explicit PyNativeAgent(ba::LoadedAgent loaded)
      : n_bits_(std::visit([](const auto& a) { return a->n_bits(); }, loaded.agent)),
        agent_(std::move(loaded.agent)),
        file_extras_(std::move(loaded.extras)) {}

  static ba::AgentFileExtras extras_from(const py::object& extras) {
    ba::AgentFileExtras out;
    if (extras.is_none()) return out;
    if (!py::isinstance<py::dict>(extras)) throw py::value_error("extras: expected a dict of str -> bytes, or None");
    for (const auto& [key, value] : extras.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) throw py::value_error("extras: the keys must be str");
      if (!py::isinstance<py::bytes>(value))
        throw py::value_error("extras['" + key.cast<std::string>() + "']: expected bytes");
      const std::string v = value.cast<std::string>();
      out[key.cast<std::string>()] = std::vector<std::uint8_t>(v.begin(), v.end());
    }
    return out;
  }

  py::bytes to_bytes(const py::object& extras) const {
    const ba::AgentFileExtras e = extras_from(extras);
    becca_bindings::Locked lock(mutex_);
    std::vector<std::uint8_t> bytes;
    {
      py::gil_scoped_release release;
      bytes = std::visit([&](const auto& a) { return ba::to_bytes(*a, e); }, agent_);
    }
    return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }

  void save(const std::string& path, const py::object& extras) const {
    const ba::AgentFileExtras e = extras_from(extras);
    becca_bindings::Locked lock(mutex_);
    py::gil_scoped_release release;
    std::visit([&](const auto& a) { ba::save(*a, path, e); }, agent_);
  }

  static std::unique_ptr<PyNativeAgent> from_bytes(const py::bytes& data) {
    const std::string_view view(data);
    py::gil_scoped_release release;
    return std::make_unique<PyNativeAgent>(
        ba::from_bytes(reinterpret_cast<const std::uint8_t*>(view.data()), view.size()));
  }

  static std::unique_ptr<PyNativeAgent> load(const std::string& path) {
    py::gil_scoped_release release;
    return std::make_unique<PyNativeAgent>(ba::load(path));
  }

  py::dict file_extras() const {
    py::dict out;
    for (const auto& [key, value] : file_extras_)
      out[py::str(key)] = py::bytes(reinterpret_cast<const char*>(value.data()), value.size());
    return out;
  }

 private:
  std::size_t n_bits_;
  AnyAgent agent_;
  ba::AgentFileExtras file_extras_;  // those of the file it was loaded from (none if constructed)
  // Serialises the calls from Python threads (a step runs with the GIL released); Locked waits
  // for it with the GIL released.
  mutable std::mutex mutex_;
};

}  // namespace

void bind_agent(py::module_& m) {
  using becca_bindings::checked;
  constexpr const char* kName = "NativeAgent";
  py::class_<PyNativeAgent> c(
      m, "NativeAgent",
      "The S-Learning Agent in C++ (becca::agent::Agent, cpp/include/becca/agent/agent.hpp): the step, the goal\n"
      "and the reset of bc.Agent with its built-in Planner, for a preset (\"learned\", the default, or \"paper\").\n"
      "For the same seed and states it returns the commands bc.Agent.for_world(world, seed=seed, preset=preset)\n"
      "returns (tests/python/agent/test_native_agent.py). Saving, pickling and other Planners are bc.Agent's.");
  c.def(py::init<std::int64_t, const py::handle&, const py::handle&, const py::object&, const std::string&,
                    const py::object&, const py::object&, const py::object&, const py::object&, const py::object&,
                    const py::object&, const py::object&, const py::object&>(),
           py::arg("n_bits"), py::arg("command_mask"), py::arg("goal"), py::arg("seed") = py::none(),
           py::arg("preset") = "learned", py::arg("commands") = py::none(), py::arg("discount_power") = py::none(),
           py::kw_only(), py::arg("engine") = py::none(), py::arg("planner") = py::none(),
           py::arg("context_mask") = py::none(), py::arg("record_view") = py::none(),
           py::arg("observation_mask") = py::none(), py::arg("hazard") = py::none(),
           "n_bits: 1..MAX_BITS; command_mask: bool (n_bits,); goal: a bc.Goal or masks; seed: int >= 0 (numpy's\n"
           "default_rng(seed) stream) or None; preset: \"learned\" (also \"default\", \"auto\") or \"paper\";\n"
           "commands: the action set (n_commands, n_bits) or None (the no-op and each command bit);\n"
           "discount_power: 17 floats replacing the preset's discount table (AgentConfig's planner.discount_power),\n"
           "or None. Keywords over the preset: engine, planner (dicts of bc.Agent's engine and Planner parameters;\n"
           "record_view needs engine={'record': True}; a planner discount drops the preset's NumPy table),\n"
           "context_mask, record_view, observation_mask (bool masks of n_bits, or None); hazard: the states to\n"
           "avoid (a bc.Goal or masks, or None; goal may then be None). ValueError naming the parameter for bad\n"
           "input.")
      .def("step", checked(kName, &PyNativeAgent::step), py::arg("state"),
           "One step: observe state (bool, n_bits), learn, plan; returns the command (a new bool array).")
      .def_property("goal", checked(kName, &PyNativeAgent::goal),
                    py::cpp_function(checked(kName, &PyNativeAgent::set_goal), py::is_method(c), py::arg("goal")),
                    "The goal (a new bc.Goal); setting masks that differ cancels the plan, drops the chain,\n"
                    "switches the per-goal counts and runs the goal replay, as bc.Agent's setter. None: no goal\n"
                    "(only with a hazard).")
      .def_property("hazard", checked(kName, &PyNativeAgent::hazard),
                    py::cpp_function(checked(kName, &PyNativeAgent::set_hazard), py::is_method(c), py::arg("hazard")),
                    "The states to avoid (a new bc.Goal), or None; as bc.Agent.hazard (changing it cancels\n"
                    "nothing; None only with a goal).")
      .def("reset", checked(kName, &PyNativeAgent::reset), "A new episode (as bc.Agent.reset).")
      .def("engine_bytes", checked(kName, &PyNativeAgent::engine_bytes),
           "The Agent's engine as the bytes _core.Engine.to_bytes() writes (the engine part of an agent\n"
           "file; Engine.from_bytes reads them).")
      .def_property("rng_state", checked(kName, &PyNativeAgent::rng_state),
                    py::cpp_function(checked(kName, &PyNativeAgent::set_rng_state), py::is_method(c),
                                     py::arg("state")),
                    "The Agent's PCG64 state as numpy's dict (bc.Agent.rng.bit_generator.state's form; the\n"
                    "same stream: after the same steps it equals the Python Agent's). Settable from such a dict.")
      .def_property_readonly("n_bits", checked(kName, &PyNativeAgent::n_bits), "Bits per state.")
      .def_property_readonly("steps", checked(kName, &PyNativeAgent::steps), "Number of step calls.")
      .def_property_readonly("last_event", checked(kName, &PyNativeAgent::last_event),
                             "The engine's event for the last state (\"none\", \"stored\", ...), or None.")
      .def_property_readonly("last_decision", checked(kName, &PyNativeAgent::last_decision),
                             "The Planner's last decision (\"follow\", \"continue\", ...), or None.")
      .def_property_readonly("last_plan_id", checked(kName, &PyNativeAgent::last_plan_id),
                             "Id of the plan the last decision started or continued, or None.")
      .def_property_readonly("projections_added", checked(kName, &PyNativeAgent::projections_added),
                             "Projected tails passed to the library (as bc.Agent.projections_added).")
      .def_property_readonly("library_size", checked(kName, &PyNativeAgent::library_size), "Sequences in the engine's library.")
      .def_property_readonly("config", checked(kName, &PyNativeAgent::config),
                             "The configuration in effect (engine, recording, planner, learned_context,\n"
                             "coarse_record_view, goal_replay), as a dict.")
      .def_static(
          "preset_config", [](const std::string& name) { return config_dict(preset_or_error(name)); },
          py::arg("name"), "A preset's configuration (AgentConfig::paper() / learned()), as the config dict.");
  // The agent file (becca/agent/agent_file.hpp, version 2; docs/file-formats.md, "Agent files").
  c.def("to_bytes", checked(kName, &PyNativeAgent::to_bytes), py::arg("extras") = py::none(),
        "The agent file (version 2) of this agent: everything to continue exactly (the arguments, the\n"
        "state, the engine). extras: a dict of str -> bytes kept in the file and given back unread by\n"
        "from_bytes / load (file_extras), or None. ValueError for extras beyond the limits.")
      .def("save", checked(kName, &PyNativeAgent::save), py::arg("path"), py::arg("extras") = py::none(),
           "Writes to_bytes(extras) to path through a temporary file and a rename (OSError if it cannot).")
      .def_static("from_bytes", &PyNativeAgent::from_bytes, py::arg("data"),
                  "The agent of an agent file (version 2) given as bytes; ValueError naming what is wrong for\n"
                  "anything else (a damaged file, version 1 or a newer version, another kind of file).")
      .def_static("load", &PyNativeAgent::load, py::arg("path"),
                  "The agent of the agent file at path (as from_bytes; OSError if it cannot be read).")
      .def_property_readonly("file_extras", checked(kName, &PyNativeAgent::file_extras),
                             "The extras of the file this agent was loaded from (a dict of str -> bytes;\n"
                             "empty for an agent made by the constructor).");
}

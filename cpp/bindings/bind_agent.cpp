// NativeAgent: becca::agent::Agent (agent.hpp) for Python, the whole learner in C++. The
// binding translates only: the masks, goals and states from NumPy, the preset by name, the
// results back (the command as a bool array, the event and the decision by Python's names);
// the step runs in C++ with the GIL released (a mutex of the binding serialises the calls, the
// Agent's own mutex the C++ ones). The width
// is the smallest of 64, 256, 1024 that holds n_bits, as the Engine's binding chooses it.
// bc.Agent (agent.py) runs on it when its Planner is the built-in one: the Agent's engine is
// then a view of this Agent's (a bc.Engine sharing its lock and keeping it alive), its Planner's
// state is this Agent's Planner's, and the parts' saved states pass as opaque C++ values
// (_saved / _restore) to the Python part objects, whose get_state / set_state give the agent
// file's dicts (tests/python/agent/test_native_agent.py compares it with the Python reference).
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
#include "agent_rules.hpp"
#include "goal.hpp"
#include "library.hpp"
#include "planner_state.hpp"
#include "py_coarse_record_view.hpp"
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
    std::vector<double> t;
    try {
      t = d["exploration"].cast<std::vector<double>>();
    } catch (const py::cast_error&) {
      t.clear();
    }
    if (t.size() != 3)
      throw py::value_error("planner['exploration']: expected (start, end, half_life), three numbers, got " +
                            becca_bindings::repr_of(d["exploration"]));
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

class PyNativeAgent : public std::enable_shared_from_this<PyNativeAgent> {
 public:
  PyNativeAgent(std::int64_t n_bits, const py::handle& command_mask, const py::handle& goal,
                const py::object& seed, const std::string& preset, const py::object& commands,
                const py::object& discount_power, const py::object& engine, const py::object& planner,
                const py::object& context_mask, const py::object& record_view, const py::object& observation_mask,
                const py::object& hazard, const py::object& learned_context, const py::object& learned_within,
                const py::object& coarse_record_view, const py::object& goal_replay)
      : n_bits_(becca_bindings::checked_n_bits(n_bits)) {
    std::optional<std::uint64_t> s;
    if (!seed.is_none()) {
      if (!becca_bindings::is_python_int(seed) || seed.cast<py::int_>() < py::int_(0))
        throw py::value_error("seed: expected an int >= 0 or None, got " + becca_bindings::repr_of(seed));
      if (seed.cast<py::int_>() >= py::int_(py::module_::import("builtins").attr("pow")(2, 64)))
        throw py::value_error("seed: expected an int from 0 to 2**64 - 1 or None, got " + becca_bindings::repr_of(seed));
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
    if (!discount_power.is_none()) {
      try {
        config.planner.discount_power = discount_power.cast<std::vector<double>>();
      } catch (const py::cast_error&) {
        throw py::type_error("discount_power: expected a list of 17 floats or None, got " +
                             becca_bindings::repr_of(discount_power));
      }
    }
    // The learned parts' rules over the preset's (None keeps the preset's, False turns it off).
    const auto rule = [](const py::object& value, const char* what) -> std::optional<py::dict> {
      if (py::isinstance<py::bool_>(value) && !value.cast<bool>()) return std::nullopt;
      if (!py::isinstance<py::dict>(value))
        throw py::value_error(std::string(what) + ": expected a dict, False or None, got " + becca_bindings::repr_of(value));
      return value.cast<py::dict>();
    };
    if (!learned_context.is_none()) {
      const auto d = rule(learned_context, "learned_context");
      config.learned_context.reset();
      if (d) config.learned_context = becca_bindings::learned_config_of(*d);
    }
    config.learned_within = mask_or_none(learned_within, n_bits_, "learned_context['within']");
    if (!coarse_record_view.is_none()) {
      const auto d = rule(coarse_record_view, "coarse_record_view");
      config.coarse_record_view.reset();
      if (d) config.coarse_record_view = becca_bindings::coarse_rule_from_dict(*d);
    }
    if (!goal_replay.is_none()) {
      const auto d = rule(goal_replay, "goal_replay");
      config.goal_replay.reset();
      if (d) config.goal_replay = becca_bindings::goal_replay_config_of(*d);
    }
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

  // A str or os.PathLike path (TypeError otherwise, as open() raises).
  static std::string path_from(const py::object& path) {
    const py::object p = py::module_::import("os").attr("fspath")(path);
    if (!py::isinstance<py::str>(p)) throw py::type_error("path: expected a str or os.PathLike of str");
    return p.cast<std::string>();
  }

  void save(const py::object& path_object, const py::object& extras) const {
    const std::string path = path_from(path_object);
    const ba::AgentFileExtras e = extras_from(extras);
    becca_bindings::Locked lock(mutex_);
    py::gil_scoped_release release;
    std::visit([&](const auto& a) { ba::save(*a, path, e); }, agent_);
  }

  static std::shared_ptr<PyNativeAgent> from_bytes(const py::bytes& data) {
    const std::string_view view(data);
    py::gil_scoped_release release;
    return std::make_shared<PyNativeAgent>(
        ba::from_bytes(reinterpret_cast<const std::uint8_t*>(view.data()), view.size()));
  }

  static std::shared_ptr<PyNativeAgent> load(const py::object& path_object) {
    const std::string path = path_from(path_object);
    py::gil_scoped_release release;
    return std::make_shared<PyNativeAgent>(ba::load(path));
  }

  py::dict file_extras() const {
    py::dict out;
    for (const auto& [key, value] : file_extras_)
      out[py::str(key)] = py::bytes(reinterpret_cast<const char*>(value.data()), value.size());
    return out;
  }

  // The Agent's engine as a bc.Engine: a view that keeps this Agent alive and shares its lock.
  std::shared_ptr<becca_bindings::PyEngine> engine() {
    return std::visit(
        [&](auto& a) {
          constexpr std::size_t W = std::decay_t<decltype(*a)>::width;
          becca_bindings::EngineSlot<W> slot{shared_from_this(), &a->engine(), &mutex_};
          return std::make_shared<becca_bindings::PyEngine>(becca_bindings::PyEngine{std::move(slot)});
        },
        agent_);
  }

  // Replace the engine by `engine`'s (of this Agent's n_bits; an engine read from a file, or one
  // a test built): its content is copied in, and `engine` itself becomes a view of the Agent's
  // engine, so whoever holds it sees and changes the engine the Agent learns with (as with the
  // Python Agent, whose engine it would have become).
  void set_engine(becca_bindings::PyEngine& engine) {
    if (engine.n_bits() != n_bits_)
      throw py::value_error("engine: has " + std::to_string(engine.n_bits()) + " bits per state, the agent " +
                            std::to_string(n_bits_));
    std::visit(
        [&](auto& a) {
          using E = std::decay_t<decltype(a->engine())>;
          std::optional<E> copy;
          engine.visit([&](const auto& slot) {
            if constexpr (std::is_same_v<std::decay_t<decltype(slot.engine())>, E>) {
              becca_bindings::Locked lock(slot.mutex());
              copy.emplace(slot.engine());
            }
          });
          if (!copy) throw py::value_error("engine: a state width other than the agent's");
          constexpr std::size_t W = std::decay_t<decltype(*a)>::width;
          {
            becca_bindings::Locked lock(mutex_);
            a->set_engine(std::move(*copy));
          }
          engine.slot = becca_bindings::EngineSlot<W>{shared_from_this(), &a->engine(), &mutex_};
        },
        agent_);
  }

  // The goal, the hazard and the counters as saved (bc.Agent.set_state): no goal change's effects.
  void restore(const py::handle& goal, const py::handle& hazard, std::uint64_t steps, std::uint64_t projections_added,
               const py::object& last_event) {
    const auto g = goal.is_none() ? nullptr : becca_bindings::as_goal(goal);
    const auto h = hazard.is_none() ? nullptr : becca_bindings::as_goal(hazard);
    std::optional<becca::Event> event;
    if (!last_event.is_none()) {
      const std::string name = last_event.cast<std::string>();
      for (const becca::Event e : {becca::Event::none, becca::Event::stored, becca::Event::following,
                                   becca::Event::success, becca::Event::failure, becca::Event::hazard})
        if (name == becca::event_name(e)) event = e;
      if (!event) throw py::value_error("last_event: not an engine event: " + name);
    }
    becca_bindings::Locked lock(mutex_);
    std::visit(
        [&](auto& a) {
          constexpr std::size_t W = std::decay_t<decltype(*a)>::width;
          a->restore(goal_at<W>(g, n_bits_, "goal"), goal_at<W>(h, n_bits_, "hazard"), steps, projections_added, event);
        },
        agent_);
  }

  // The Planner's state, as bc.Planner.get_state returns it, and its set_state.
  py::dict planner_state() const {
    becca_bindings::Locked lock(mutex_);
    return visit([&](const auto& a) {
      const auto& subgoal = a.planner().subgoal();
      py::object masks = py::none();
      if (subgoal) masks = becca_bindings::states_to_numpy(subgoal->masks(), n_bits_);
      return becca_bindings::planner_state_dict(a.planner().state(), masks);
    });
  }

  void set_planner_state(std::uint64_t steps, const std::optional<std::string>& last_decision,
                         const std::optional<std::uint64_t>& last_plan_id, const py::object& subgoal,
                         const std::vector<std::uint64_t>& chain_rest, std::uint64_t chain_final_steps,
                         std::uint64_t chains_started, std::uint64_t junctions_reached, std::uint64_t follow_steps,
                         std::uint64_t replans, std::uint64_t empty_searches, std::uint64_t skip_searches,
                         std::uint64_t next_search) {
    const ba::PlannerState st = becca_bindings::planner_state_of(
        steps, last_decision, last_plan_id, chain_rest, chain_final_steps, chains_started, junctions_reached,
        follow_steps, replans, empty_searches, skip_searches, next_search);
    const auto g = subgoal.is_none() ? nullptr : becca_bindings::as_goal(subgoal);
    becca_bindings::Locked lock(mutex_);
    std::visit(
        [&](auto& a) {
          constexpr std::size_t W = std::decay_t<decltype(*a)>::width;
          a->mutable_planner().set_state(st, goal_at<W>(g, n_bits_, "subgoal"));
        },
        agent_);
  }

  py::object subgoal() const {
    becca_bindings::Locked lock(mutex_);
    return visit([&](const auto& a) { return goal_object(a.planner().subgoal()); });
  }
  py::tuple chain_rest() const {
    becca_bindings::Locked lock(mutex_);
    return visit([&](const auto& a) { return becca_bindings::ids_tuple(a.planner().state().chain_rest); });
  }
  void drop_chain() {
    becca_bindings::Locked lock(mutex_);
    std::visit([](auto& a) { a->mutable_planner().drop_chain(); }, agent_);
  }
  void reset_planner() {
    becca_bindings::Locked lock(mutex_);
    std::visit([](auto& a) { a->mutable_planner().reset(); }, agent_);
  }
  void set_exploration(double start, double end, double half_life) {
    becca_bindings::Locked lock(mutex_);
    std::visit([&](auto& a) { a->mutable_planner().set_exploration(ba::ExplorationSchedule{start, end, half_life}); },
               agent_);
  }
  std::size_t cached_sequences() const {
    becca_bindings::Locked lock(mutex_);
    return visit([](const auto& a) { return a.planner().cached_sequences(); });
  }
  std::vector<double> discount_power() const {
    becca_bindings::Locked lock(mutex_);
    return visit([](const auto& a) { return a.planner().discount_power(); });
  }

  // A part's saved state as an opaque C++ value (for the Python part object's _restore), by the
  // agent file's part name; "coarse_record_view" gives the coarse view's held flag. None: off.
  py::object saved(const std::string& name) const {
    becca_bindings::Locked lock(mutex_);
    return visit([&](const auto& a) -> py::object {
      if (name == "bit_statistics") return a.bit_statistics() ? py::cast(a.bit_statistics()->saved()) : py::none();
      if (name == "co_activation") return a.co_activation() ? py::cast(a.co_activation()->saved()) : py::none();
      if (name == "learned_projection")
        return a.learned_projection() ? py::cast(a.learned_projection()->saved()) : py::none();
      if (name == "goal_replay") {
        if (!a.goal_replay()) return py::none();
        const bool held = a.coarse_record_view() != nullptr && a.coarse_record_view()->held();
        return py::cast(a.goal_replay()->saved(held));
      }
      if (name == "coarse_record_view")
        return a.coarse_record_view() ? py::object(py::bool_(a.coarse_record_view()->held())) : py::none();
      throw py::value_error("part: unknown name '" + name + "'");
    });
  }

  // Restore a part from an opaque saved state (a Python part object's _saved, which checked it).
  void restore_part(const std::string& name, const py::object& value) {
    becca_bindings::Locked lock(mutex_);
    std::visit(
        [&](auto& a) {
          const auto missing = [&]() { throw py::value_error("part '" + name + "': this agent has none"); };
          if (name == "bit_statistics") {
            auto* p = a->mutable_bit_statistics();
            if (!p) missing();
            p->restore(value.cast<const becca::BitStatisticsState&>());
          } else if (name == "co_activation") {
            auto* p = a->mutable_co_activation();
            if (!p) missing();
            p->restore(value.cast<const becca::CoActivationState&>());
          } else if (name == "learned_projection") {
            auto* p = a->mutable_learned_projection();
            if (!p) missing();
            p->restore(value.cast<const ba::LearnedProjectionState&>());
          } else if (name == "goal_replay") {
            auto* p = a->mutable_goal_replay();
            if (!p) missing();
            const auto& saved = value.cast<const ba::GoalReplayState&>();
            auto* coarse = a->mutable_coarse_record_view();
            p->restore(saved, coarse != nullptr);
            if (coarse != nullptr) coarse->set_held(saved.coarse_held);
          } else if (name == "coarse_record_view") {
            auto* p = a->mutable_coarse_record_view();
            if (!p) missing();
            p->set_held(value.cast<bool>());
          } else {
            throw py::value_error("part: unknown name '" + name + "'");
          }
        },
        agent_);
  }

  // Replace the action set (rows of n_bits with only command bits set; bc.Agent.commands's setter).
  void set_commands(const py::handle& commands) {
    auto rows = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(commands);
    if (!rows || rows.ndim() != 2 || static_cast<std::size_t>(rows.shape(1)) != n_bits_ || rows.shape(0) < 1)
      throw py::value_error("commands: expected a bool array (n_commands >= 1, " + std::to_string(n_bits_) + ")");
    becca_bindings::Locked lock(mutex_);
    std::visit(
        [&](auto& a) {
          constexpr std::size_t W = std::decay_t<decltype(*a)>::width;
          std::vector<becca::State<W>> out(static_cast<std::size_t>(rows.shape(0)));
          for (py::ssize_t i = 0; i < rows.shape(0); ++i)
            for (std::size_t b = 0; b < n_bits_; ++b)
              if (rows.at(i, static_cast<py::ssize_t>(b))) out[static_cast<std::size_t>(i)].set(b);
          a->set_commands(std::move(out));
        },
        agent_);
  }

  void set_max_goals(std::int64_t n) {
    if (n < 1) throw py::value_error("learned_projection: MAX_GOALS must be an int >= 1");
    becca_bindings::Locked lock(mutex_);
    std::visit(
        [&](auto& a) {
          auto* p = a->mutable_learned_projection();
          if (!p) throw py::value_error("learned_projection: this agent has none");
          p->set_max_goals(static_cast<std::size_t>(n));
        },
        agent_);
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

// The parts' saved states, opaque to Python: they pass between the C++ Agent and the Python part
// objects (_saved / _restore), whose get_state / set_state give and check the dicts. Registered
// before the parts' classes, whose signatures name them.
void bind_saved_states(py::module_& m) {
  py::class_<becca::BitStatisticsState>(m, "_SavedBitStatistics", "A BitStatistics' saved state (opaque).");
  py::class_<becca::CoActivationState>(m, "_SavedCoActivation", "A CoActivation's saved state (opaque).");
  py::class_<ba::LearnedProjectionState>(m, "_SavedLearnedProjection", "A LearnedProjection's saved state (opaque).");
  py::class_<ba::GoalReplayState>(m, "_SavedGoalReplay", "A GoalReplay's saved state (opaque).");
}

void bind_agent(py::module_& m) {
  using becca_bindings::checked;
  constexpr const char* kName = "NativeAgent";
  py::class_<PyNativeAgent, std::shared_ptr<PyNativeAgent>> c(
      m, "NativeAgent",
      "The S-Learning Agent in C++ (becca::agent::Agent, cpp/include/becca/agent/agent.hpp): the step, the goal\n"
      "and the reset of bc.Agent with its built-in Planner, for a preset (\"learned\", the default, or \"paper\").\n"
      "For the same seed and states it returns the commands bc.Agent.for_world(world, seed=seed, preset=preset)\n"
      "returns (tests/python/agent/test_native_agent.py). Saving, pickling and other Planners are bc.Agent's.");
  c.def(py::init<std::int64_t, const py::handle&, const py::handle&, const py::object&, const std::string&,
                    const py::object&, const py::object&, const py::object&, const py::object&, const py::object&,
                    const py::object&, const py::object&, const py::object&, const py::object&, const py::object&,
                    const py::object&, const py::object&>(),
           py::arg("n_bits"), py::arg("command_mask"), py::arg("goal"), py::arg("seed") = py::none(),
           py::arg("preset") = "learned", py::arg("commands") = py::none(), py::arg("discount_power") = py::none(),
           py::kw_only(), py::arg("engine") = py::none(), py::arg("planner") = py::none(),
           py::arg("context_mask") = py::none(), py::arg("record_view") = py::none(),
           py::arg("observation_mask") = py::none(), py::arg("hazard") = py::none(),
           py::arg("learned_context") = py::none(), py::arg("learned_within") = py::none(),
           py::arg("coarse_record_view") = py::none(), py::arg("goal_replay") = py::none(),
           "n_bits: 1..MAX_BITS; command_mask: bool (n_bits,); goal: a bc.Goal or masks; seed: int >= 0 (numpy's\n"
           "default_rng(seed) stream) or None; preset: \"learned\" (also \"default\", \"auto\") or \"paper\";\n"
           "commands: the action set (n_commands, n_bits) or None (the no-op and each command bit);\n"
           "discount_power: 17 floats replacing the preset's discount table (AgentConfig's planner.discount_power),\n"
           "or None. Keywords over the preset: engine, planner (dicts of bc.Agent's engine and Planner parameters;\n"
           "record_view needs engine={'record': True}; a planner discount drops the preset's NumPy table),\n"
           "context_mask, record_view, observation_mask (bool masks of n_bits, or None); hazard: the states to\n"
           "avoid (a bc.Goal or masks, or None; goal may then be None); learned_context, coarse_record_view,\n"
           "goal_replay: the parts' rules (dicts as bc.Agent checks them), False (off) or None (the preset's);\n"
           "learned_within: learned_context's within mask or None. ValueError naming the parameter for bad input.")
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
      .def_property("engine", checked(kName, &PyNativeAgent::engine),
                    py::cpp_function(checked(kName, &PyNativeAgent::set_engine), py::is_method(c), py::arg("engine")),
                    "The Agent's engine: a bc.Engine that is a view of it (live; it keeps the Agent alive and\n"
                    "shares its lock). Setting a bc.Engine of the same n_bits copies it in (the Planner's caches\n"
                    "restart).")
      .def("restore", checked(kName, &PyNativeAgent::restore), py::arg("goal"), py::arg("hazard"), py::arg("steps"),
           py::arg("projections_added"), py::arg("last_event"),
           "Put back the goal, the hazard and the counters as saved (bc.Agent.set_state): nothing is cancelled.")
      .def("planner_state", checked(kName, &PyNativeAgent::planner_state),
           "The Planner's state as bc.Planner.get_state returns it.")
      .def("set_planner_state", checked(kName, &PyNativeAgent::set_planner_state), py::kw_only(), py::arg("steps"),
           py::arg("last_decision"), py::arg("last_plan_id"), py::arg("subgoal"), py::arg("chain_rest"),
           py::arg("chain_final_steps"), py::arg("chains_started"), py::arg("junctions_reached"),
           py::arg("follow_steps"), py::arg("replans"), py::arg("empty_searches"), py::arg("skip_searches"),
           py::arg("next_search"), "Restore the Planner's state (bc.Planner.set_state's fields).")
      .def_property_readonly("subgoal", checked(kName, &PyNativeAgent::subgoal),
                             "The Planner's sub-goal on a chain segment (a new bc.Goal), or None.")
      .def_property_readonly("chain_rest", checked(kName, &PyNativeAgent::chain_rest),
                             "Ids of the chain's sequences still to come (a tuple).")
      .def("drop_chain", checked(kName, &PyNativeAgent::drop_chain), "The Planner's drop_chain.")
      .def("reset_planner", checked(kName, &PyNativeAgent::reset_planner), "The Planner's reset alone.")
      .def("set_exploration", checked(kName, &PyNativeAgent::set_exploration), py::arg("start"), py::arg("end"),
           py::arg("half_life"), "Replace the Planner's exploration schedule (the clock is kept).")
      .def_property_readonly("cached_sequences", checked(kName, &PyNativeAgent::cached_sequences),
                             "Sequences whose copy the Planner holds.")
      .def_property_readonly("discount_power", checked(kName, &PyNativeAgent::discount_power),
                             "The Planner's discount table, discount ** (k - 1) for k = 0..16.")
      .def("_saved", checked(kName, &PyNativeAgent::saved), py::arg("name"),
           "A part's saved state, opaque (bit_statistics, co_activation, learned_projection, goal_replay;\n"
           "coarse_record_view: its held flag), or None when the part is off.")
      .def("_restore", checked(kName, &PyNativeAgent::restore_part), py::arg("name"), py::arg("saved"),
           "Restore a part from an opaque saved state (a Python part object's _saved).")
      .def("set_commands", checked(kName, &PyNativeAgent::set_commands), py::arg("commands"),
           "Replace the action set (bool (n_commands >= 1, n_bits), only command bits; ValueError otherwise).")
      .def("_set_max_goals", checked(kName, &PyNativeAgent::set_max_goals), py::arg("n"),
           "The learned projection's MAX_GOALS.")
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

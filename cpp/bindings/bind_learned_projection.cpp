// LearnedProjection: becca::agent::LearnedProjection (learned_projection.hpp) for Python, the
// Agent's learned_context step. The binding translates: the rule dict to and from
// LearnedContextConfig (with the Python Agent's checks and messages, rule.hpp), goals and states
// from NumPy, and the saved state (the agent file's "learned_projection" part: the goals set
// aside and the narrowing's bookkeeping, bits packed as numpy.packbits) to and from
// becca::agent::LearnedProjectionState, whose checks are C++'s (LearnedProjection::restore);
// only the Python types are checked here. Its bit counts are a
// bc.BitStatistics (the agent's "bit_statistics" part); the hooks run in C++ with the GIL
// released, holding the statistics' mutex (which also guards this object) and the engine's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "becca/agent/learned_projection.hpp"
#include "checked.hpp"
#include "common.hpp"
#include "library.hpp"
#include "py_bit_statistics.hpp"
#include "agent_rules.hpp"
#include "rule.hpp"
#include "saved_conversion.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;

namespace {

using becca::agent::LearnedContextConfig;
using becca_bindings::kMaxBits;
using becca_bindings::PyBitStatistics;
using State = becca::State<kMaxBits>;
using Core = becca::agent::LearnedProjection<kMaxBits>;

constexpr const char* kKeyword = "learned_context";
constexpr const char* kOwner = "learned_projection";
constexpr std::int64_t kMaxCount = 2147483647;                 // 2**31 - 1: a rule's ints
constexpr std::int64_t kMaxStateInt = INT64_MAX;               // a saved plan id

py::dict to_dict(const LearnedContextConfig& c) {
  py::dict d;  // LEARNED_CONTEXT's order
  d["min_frequency"] = c.min_frequency;
  d["min_recurrence"] = c.min_recurrence;
  d["min_lift"] = c.min_lift;
  d["by_lift"] = c.by_lift;
  d["tails_on_success"] = c.tails_on_success;
  d["erase_loops"] = c.erase_loops;
  d["max_frequency"] = c.max_frequency;
  d["per_goal"] = c.per_goal;
  d["narrow_after"] = c.narrow_after;
  d["narrow_slow"] = c.narrow_slow;
  return d;
}

// `value` over the off defaults (LearnedContextConfig{}), checked as the Python Agent checked it,
// as the rule dict the agent keeps and saves: max_frequency only when given (1 = off), by_lift
// min_lift > 0 unless given, `within` as given (the Agent validates the mask).
py::dict checked_rule(const py::dict& value) {
  becca_bindings::refuse_unknown_keys(kKeyword, value,
                                      {"by_lift", "erase_loops", "max_frequency", "min_frequency", "min_lift",
                                       "min_recurrence", "narrow_after", "narrow_slow", "per_goal", "tails_on_success",
                                       "within"});
  const LearnedContextConfig off;
  py::dict rule;
  rule["min_frequency"] = off.min_frequency;
  rule["min_recurrence"] = off.min_recurrence;
  rule["min_lift"] = off.min_lift;
  rule["tails_on_success"] = off.tails_on_success;
  rule["erase_loops"] = off.erase_loops;
  rule["per_goal"] = off.per_goal;
  rule["narrow_after"] = off.narrow_after;
  rule["narrow_slow"] = off.narrow_slow;
  for (const auto& item : value) rule[item.first] = item.second;
  for (const char* key : {"min_frequency", "min_recurrence", "min_lift", "max_frequency"}) {
    if (!rule.contains(key)) continue;
    const bool lift = std::string(key) == "min_lift";
    rule[key] = becca_bindings::rule_number(kKeyword, key, rule[key], 0.0, lift ? INFINITY : 1.0,
                                            lift ? "[0, inf)" : "[0, 1]");
    if (lift && std::isinf(rule[key].cast<double>()))
      throw py::value_error("learned_context['min_lift']: expected a number in [0, inf), got inf");
  }
  if (!rule.contains("by_lift")) rule["by_lift"] = rule["min_lift"].cast<double>() > 0.0;
  for (const char* key : {"tails_on_success", "erase_loops", "per_goal", "narrow_slow", "by_lift"})
    rule[key] = becca_bindings::rule_bool(kKeyword, key, rule[key]);
  rule["narrow_after"] = becca_bindings::rule_int(kKeyword, "narrow_after", rule["narrow_after"], 0, kMaxCount,
                                                  "from 0 (off) to 2,147,483,647");
  return rule;
}

std::string error(const std::string& what) { return std::string(kOwner) + ": " + what; }

bool is_array_of(const py::handle& obj, char kind, std::size_t itemsize) {
  if (!py::isinstance<py::array>(obj)) return false;
  const auto a = py::reinterpret_borrow<py::array>(obj);
  return a.dtype().kind() == kind && static_cast<std::size_t>(a.itemsize()) == itemsize;
}

// An int (a Python int or a numpy integer, not a bool) from 0 to `top`, or nullopt.
std::optional<std::uint64_t> counter(const py::handle& v, std::uint64_t top) {
  if (!becca_bindings::is_python_int(v)) return std::nullopt;
  PyObject* index = PyNumber_Index(v.ptr());
  if (!index) {
    PyErr_Clear();
    return std::nullopt;
  }
  int overflow = 0;
  const long long n = PyLong_AsLongLongAndOverflow(index, &overflow);
  Py_DECREF(index);
  if (PyErr_Occurred()) PyErr_Clear();
  if (overflow || n < 0 || static_cast<std::uint64_t>(n) > top) return std::nullopt;
  return static_cast<std::uint64_t>(n);
}

// An int of a saved state (a Python int or a numpy integer, not a bool) that fits in int64, or
// nullopt; its range is checked in C++.
std::optional<std::int64_t> saved_int(const py::handle& v) {
  if (!becca_bindings::is_python_int(v)) return std::nullopt;
  return becca_bindings::int64_of(v);
}

class PyLearnedProjection {
 public:
  PyLearnedProjection(const py::dict& rule, std::int64_t n_bits, const py::handle& command_mask,
                      const py::object& statistics)
      : rule_(checked_rule(rule)), core_(make(rule_, n_bits, command_mask)) {
    // The rule as the agent keeps it: `within` as the bool mask it is.
    if (rule_.contains("within") && !rule_["within"].is_none()) rule_["within"] = within_array();
    statistics_object_ = statistics.is_none() ? py::type::of<PyBitStatistics>()(n_bits) : statistics;
    statistics_ = py::isinstance<PyBitStatistics>(statistics_object_)
                      ? &becca_bindings::initialised<PyBitStatistics>(statistics_object_, "BitStatistics")
                      : &statistics_object_.cast<PyBitStatistics&>();
    if (statistics_->n_bits() != core_.n_bits())
      throw py::value_error(error("the statistics have n_bits = " + std::to_string(statistics_->n_bits()) +
                                  ", the projection " + std::to_string(core_.n_bits())));
  }

  const Core& core() const { return core_; }
  py::dict rule() const { return rule_; }
  py::object statistics() const { return statistics_object_; }

  py::array_t<bool> exclude() const { return becca_bindings::to_numpy<kMaxBits>(core_.exclude(), core_.n_bits()); }
  py::array_t<bool> command_mask() const {
    return becca_bindings::to_numpy<kMaxBits>(core_.command_mask(), core_.n_bits());
  }
  std::uint64_t narrowed() const {
    becca_bindings::Locked lock(statistics_->mutex());
    return core_.narrowed();
  }
  std::size_t max_goals() const {
    becca_bindings::Locked lock(statistics_->mutex());
    return core_.max_goals();
  }
  void set_max_goals(std::int64_t n) {
    if (n < 1) throw py::value_error(error("MAX_GOALS must be an int >= 1"));
    becca_bindings::Locked lock(statistics_->mutex());
    core_.set_max_goals(static_cast<std::size_t>(n));
  }

  void before_observe(const py::handle& state) {
    const State s = becca_bindings::to_bitset<kMaxBits>(state, core_.n_bits(), "state");
    becca_bindings::Locked lock(statistics_->mutex());
    core_.before_observe(statistics_->stats_mut(), s);
  }

  std::size_t after_observe(const becca_bindings::PyEngine& engine, const py::handle& event) {
    if (!py::isinstance<py::str>(event)) return 0;
    const std::string name = event.cast<std::string>();
    const becca::Event e = name == "stored" ? becca::Event::stored : name == "success" ? becca::Event::success
                                                                                        : becca::Event::none;
    if (!Core::acts_on(e)) return 0;
    check_engine(engine);
    return engine.visit([&](const auto& slot) {
      py::gil_scoped_release release;
      std::scoped_lock lock(statistics_->mutex(), slot.mutex());
      return core_.after_observe(statistics_->stats_mut(), slot.engine(), e);
    });
  }

  // `kind`: the decision's kind ("follow": `decision.plan` starts; "follow_chain": a chain
  // segment starts; anything else, None for a bare command: nothing starts).
  bool after_decision(const becca_bindings::PyEngine& engine, const py::object& decision, const py::object& kind) {
    if (core_.narrowing() == nullptr) return false;
    check_engine(engine);
    const std::string k = py::isinstance<py::str>(kind) ? kind.cast<std::string>() : std::string();
    std::optional<std::uint64_t> follow;
    if (k == "follow") {
      const auto id = counter(decision.attr("plan"), static_cast<std::uint64_t>(kMaxStateInt));
      if (!id) throw py::value_error(error("after_decision: the decision's plan must be an id >= 0"));
      follow = *id;
    }
    return engine.visit([&](const auto& slot) {
      py::gil_scoped_release release;
      std::scoped_lock lock(statistics_->mutex(), slot.mutex());
      try {
        return core_.after_decision(statistics_->stats_mut(), slot.engine(), follow, k == "follow_chain");
      } catch (const std::out_of_range& e) {
        throw py::key_error(std::string("after_decision: ") + e.what());
      }
    });
  }

  void on_goal(const py::handle& old_masks, const py::handle& new_masks) {
    if (!core_.config().per_goal) return;
    const auto old_states = masks(old_masks, "old_masks"), new_states = masks(new_masks, "new_masks");
    becca_bindings::Locked lock(statistics_->mutex());
    core_.on_goal(statistics_->stats_mut(), old_states, new_states);
  }

  // The saved state itself, to and from the C++ Agent's projection (bc.Agent's native path).
  becca::agent::LearnedProjectionState saved() const {
    becca_bindings::Locked lock(statistics_->mutex());
    return core_.saved();
  }
  void restore(const becca::agent::LearnedProjectionState& saved) {
    becca_bindings::Locked lock(statistics_->mutex());
    core_.restore(saved);
  }

  // The saved state (becca::agent::LearnedProjectionState) as the dict the agent file holds.
  py::dict get_state() const {
    becca::agent::LearnedProjectionState saved;
    {
      becca_bindings::Locked lock(statistics_->mutex());
      saved = core_.saved();
    }
    py::list goals;
    for (const auto& aside : saved.goals) {
      py::dict goal;
      goal["masks"] = becca_bindings::saved_to_numpy(aside.masks);
      goal["goal_states"] = static_cast<std::uint64_t>(aside.goal_states);
      goal["goal_counts"] = becca_bindings::saved_to_numpy(aside.goal_counts);
      goals.append(goal);
    }
    py::dict state;
    state["goals"] = goals;
    if (const auto& n = saved.narrowing) {
      py::dict part;
      part["plans"] = becca_bindings::saved_to_numpy(n->plans);
      part["successes"] = becca_bindings::saved_to_numpy(n->successes);
      part["starts"] = becca_bindings::saved_to_numpy(n->starts);
      if (n->followed) {
        py::dict followed;
        followed["plan"] = n->followed->plan;
        followed["weight"] = n->followed->weight;
        followed["state"] = becca_bindings::saved_to_numpy(n->followed->state);
        part["followed"] = followed;
      } else {
        part["followed"] = py::none();
      }
      part["narrowed"] = static_cast<std::uint64_t>(n->narrowed);
      state["narrowing"] = part;
    }
    return state;
  }

  // The dict back into a becca::agent::LearnedProjectionState (types only: dicts, lists, ints,
  // arrays of the saved dtypes); LearnedProjection::restore() checks the values.
  void set_state(const py::object& state) {
    const std::size_t n_bits = core_.n_bits(), row = core_.row_bytes();
    py::object goals_object = py::isinstance<py::dict>(state) ? state.cast<py::dict>().attr("get")("goals") : py::none();
    if (!py::isinstance<py::list>(goals_object))
      throw py::value_error(error("'goals' must be a list of at most " + std::to_string(max_goals()) + " goals"));
    becca::agent::LearnedProjectionState saved;
    for (const auto& goal_object : goals_object.cast<py::list>()) {
      if (!py::isinstance<py::dict>(goal_object)) throw py::value_error(error("each goal must be a dict"));
      const auto goal = goal_object.cast<py::dict>();
      const py::object packed = goal.attr("get")("masks"), goal_states = goal.attr("get")("goal_states"),
                       counts = goal.attr("get")("goal_counts");
      if (!is_array_of(packed, 'u', 1))
        throw py::value_error(error("a goal's masks must be a uint8 array (k >= 1, " + std::to_string(row) + ")"));
      const auto total = saved_int(goal_states);
      if (!total)
        throw py::value_error(error("'goal_states' must be an int from 0 to " + std::to_string(Core::kMaxSavedCount) +
                                    ", got " + becca_bindings::repr_of(goal_states)));
      if (!is_array_of(counts, 'u', 8))
        throw py::value_error(error("'goal_counts' must be a uint64 array (" + std::to_string(n_bits) + ",)"));
      saved.goals.push_back({becca_bindings::saved_from_numpy<std::uint8_t>(packed), *total,
                             becca_bindings::saved_from_numpy<std::uint64_t>(counts)});
    }
    const py::object part = state.cast<py::dict>().attr("get")("narrowing");
    if (!part.is_none()) saved.narrowing = narrowing_from(part, row);
    becca_bindings::Locked lock(statistics_->mutex());
    core_.restore(saved);
  }

 private:
  static Core make(const py::dict& rule, std::int64_t n_bits, const py::handle& command_mask) {
    const std::size_t n = becca_bindings::checked_n_bits(n_bits);
    const State commands = becca_bindings::to_bitset<kMaxBits>(command_mask, n, "command_mask");
    std::optional<State> within;
    if (rule.contains("within") && !rule["within"].is_none())
      within = becca_bindings::to_bitset<kMaxBits>(rule["within"], n, "learned_context['within']");
    return Core(becca_bindings::learned_config_of(rule), n, commands, within);
  }

  py::array_t<bool> within_array() const {
    auto a = becca_bindings::to_numpy<kMaxBits>(*core_.within(), core_.n_bits());
    a.attr("setflags")(py::arg("write") = false);
    return a;
  }

  void check_engine(const becca_bindings::PyEngine& engine) const {
    if (engine.n_bits() != core_.n_bits())
      throw py::value_error(error("the engine has n_bits = " + std::to_string(engine.n_bits()) + ", the projection " +
                                  std::to_string(core_.n_bits())));
  }

  std::vector<State> masks(const py::handle& obj, const char* what) const {
    auto a = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(obj);  // C order: read by rows
    if (!a || (a.ndim() != 1 && a.ndim() != 2) || static_cast<std::size_t>(a.shape(a.ndim() - 1)) != core_.n_bits())
      throw py::value_error(std::string(what) + ": expected bool masks (k, " + std::to_string(core_.n_bits()) + ")");
    const py::ssize_t k = a.ndim() == 1 ? 1 : a.shape(0);
    const auto* data = a.data();
    std::vector<State> out(static_cast<std::size_t>(k));
    for (py::ssize_t i = 0; i < k; ++i)
      for (std::size_t b = 0; b < core_.n_bits(); ++b)
        if (data[static_cast<std::size_t>(i) * core_.n_bits() + b]) out[static_cast<std::size_t>(i)].set(b);
    return out;
  }

  // The saved "narrowing" dict as a LearnedProjectionState::Narrowing (types only).
  becca::agent::LearnedProjectionState::Narrowing narrowing_from(const py::object& part, std::size_t row) const {
    if (!py::isinstance<py::dict>(part)) throw py::value_error(error("'narrowing' must be a dict"));
    const auto d = part.cast<py::dict>();
    const py::object plans = d.attr("get")("plans"), successes = d.attr("get")("successes"),
                     packed = d.attr("get")("starts");
    if (!(is_array_of(plans, 'i', 8) && is_array_of(successes, 'i', 8) && is_array_of(packed, 'u', 1)))
      throw py::value_error(error("'narrowing' needs plans and successes (int64, k) and starts (uint8, k x " +
                                  std::to_string(row) + ")"));
    becca::agent::LearnedProjectionState::Narrowing out;
    out.plans = becca_bindings::saved_from_numpy<std::int64_t>(plans);
    out.successes = becca_bindings::saved_from_numpy<std::int64_t>(successes);
    out.starts = becca_bindings::saved_from_numpy<std::uint8_t>(packed);
    const py::object f = d.attr("get")("followed");
    if (!f.is_none()) {
      std::optional<becca::agent::LearnedProjectionState::Followed> followed;
      if (py::isinstance<py::dict>(f)) {
        const auto fd = f.cast<py::dict>();
        const py::object plan = fd.attr("get")("plan"), w = fd.attr("get")("weight"), st = fd.attr("get")("state");
        const auto id = saved_int(plan);
        if (id && !py::isinstance<py::bool_>(w) && (PyLong_Check(w.ptr()) || PyFloat_Check(w.ptr())) &&
            is_array_of(st, 'u', 1)) {
          const double weight = PyFloat_AsDouble(w.ptr());
          if (PyErr_Occurred())
            PyErr_Clear();
          else
            followed = becca::agent::LearnedProjectionState::Followed{
                *id, weight, becca_bindings::saved_from_numpy<std::uint8_t>(st)};
        }
      }
      if (!followed)
        throw py::value_error(error("'followed' must be None or a plan id (0 to " + std::to_string(kMaxStateInt) +
                                    "), a finite weight and a packed state of " + std::to_string(row) + " bytes"));
      out.followed = std::move(followed);
    }
    const py::object n = d.attr("get")("narrowed", 0);
    const auto count = saved_int(n);
    if (!count)
      throw py::value_error(error("'narrowed' must be an int from 0 to " + std::to_string(Core::kMaxSavedCount) +
                                  ", got " + becca_bindings::repr_of(n)));
    out.narrowed = *count;
    return out;
  }

  py::dict rule_;
  Core core_;
  py::object statistics_object_;
  PyBitStatistics* statistics_ = nullptr;  // statistics_object_'s C++ object
};

}  // namespace

void bind_learned_projection(py::module_& m) {
  using becca_bindings::checked;
  constexpr const char* kName = "LearnedProjection";
  py::class_<PyLearnedProjection> c(
      m, "LearnedProjection",
      "The learned projection (the Agent's learned_context; docs/agent.md, \"The default agent\"), in C++\n"
      "(becca::agent::LearnedProjection): counts every state's bits (statistics, a BitStatistics); on\n"
      "\"stored\" and \"success\" counts the judged history as goal-history states and adds its tails with\n"
      "their first element reduced to the bits the projection keeps; with per_goal keeps each goal's\n"
      "goal-history counts apart; with narrow_after narrows plans that fail (PlanNarrowing).");
  // narrow_slow: a slow bit is set in at least this many goal intervals and throughout this share of them
  c.attr("SLOW_MIN_INTERVALS") = becca::agent::kSlowMinIntervals;
  c.attr("SLOW_MIN_SHARE") = becca::agent::kSlowMinShare;
  c.def(py::init<const py::dict&, std::int64_t, const py::handle&, const py::object&>(), py::arg("rule"),
        py::arg("n_bits"), py::arg("command_mask"), py::arg("statistics") = py::none(),
        "rule: a dict of the keys of default_rule() and optionally 'within' (a bool mask: the bits a context\n"
        "may keep); missing keys are off (ValueError naming a bad key); statistics: the BitStatistics to\n"
        "count in (None: new ones).")
      .def_static("default_rule", [] { return to_dict(LearnedContextConfig::learned()); },
                  "The \"learned\" preset's rule (LEARNED_CONTEXT), as a dict.")
      .def_static("checked_rule", &checked_rule, py::arg("rule"),
                  "`rule` over the off defaults, checked (ValueError naming the key), as a new dict: max_frequency\n"
                  "only when given, by_lift min_lift > 0 unless given, 'within' as given.")
      .def_property("MAX_GOALS", checked(kName, &PyLearnedProjection::max_goals),
                    py::cpp_function(checked(kName, [](PyLearnedProjection& p, std::int64_t n) { p.set_max_goals(n); }),
                                     py::is_method(c), py::arg("value")),
                    "The most goals whose counts are set aside (256); beyond, the one left longest ago is forgotten.")
      .def_property_readonly("rule", checked(kName, &PyLearnedProjection::rule), "The rule in effect (a dict).")
      .def_property_readonly(
          "events", checked(kName, [](const PyLearnedProjection&) { return py::make_tuple("stored", "success"); }),
          "The engine events after_observe acts on: (\"stored\", \"success\").")
      .def_property_readonly("statistics", checked(kName, &PyLearnedProjection::statistics), "The bit counts (a BitStatistics).")
      .def_property_readonly("exclude", checked(kName, &PyLearnedProjection::exclude),
                             "The bits a context never keeps: the command bits and those outside 'within'.")
      .def_property_readonly("n_bits", checked(kName, [](const PyLearnedProjection& p) { return p.core().n_bits(); }),
                             "Bits per state.")
      .def_property_readonly("command_mask", checked(kName, &PyLearnedProjection::command_mask), "The command bits (a bool array).")
      .def_property_readonly("narrow_after", checked(kName, [](const PyLearnedProjection& p) { return p.core().config().narrow_after; }),
                             "The rule's narrow_after (0: no narrowing).")
      .def_property_readonly("narrow_slow", checked(kName, [](const PyLearnedProjection& p) { return p.core().config().narrow_slow; }),
                             "The rule's narrow_slow.")
      .def_property_readonly("narrowed", checked(kName, &PyLearnedProjection::narrowed), "Narrowed copies added so far.")
      .def("before_observe", checked(kName, &PyLearnedProjection::before_observe), py::arg("state"), "Counts `state`'s bits.")
      .def("after_observe", checked(kName, &PyLearnedProjection::after_observe), py::arg("engine"), py::arg("event"),
           "Learns from the history the engine has just judged (on \"stored\" and \"success\"); returns how many\n"
           "tails were passed to library.add.")
      .def("after_decision", checked(kName, &PyLearnedProjection::after_decision), py::arg("engine"), py::arg("decision"),
           py::arg("kind"),
           "narrow_after: learns from the plan the engine has just judged, then notes the plan `decision` starts\n"
           "(kind \"follow\": decision.plan; \"follow_chain\": a chain segment). Nothing without narrow_after.")
      .def("on_goal", checked(kName, &PyLearnedProjection::on_goal), py::arg("old_masks"), py::arg("new_masks"),
           "The goal changed (bool masks (k, n_bits)): with per_goal, the goal-history counts switch to the new\n"
           "goal's.")
      .def("_saved", checked(kName, &PyLearnedProjection::saved), "The saved state (an opaque C++ value).")
      .def("_restore", checked(kName, &PyLearnedProjection::restore), py::arg("saved"),
           "Restores an opaque saved state (from _saved or bc.NativeAgent._saved).")
      .def("get_state", checked(kName, &PyLearnedProjection::get_state),
           "The goals set aside (masks packed as numpy.packbits(axis=1), goal_states, goal_counts), oldest first,\n"
           "and with narrow_after the narrowing (plans, successes, starts packed, followed, narrowed).")
      .def("set_state", checked(kName, &PyLearnedProjection::set_state), py::arg("state"),
           "Restores what get_state returned; ValueError (and nothing changed) for anything that does not fit.")
      .def("__repr__", checked(kName, [](const PyLearnedProjection& p) {
        return "LearnedProjection(n_bits=" + std::to_string(p.core().n_bits()) + ")";
      }));
}

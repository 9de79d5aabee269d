// GoalReplay: becca::agent::GoalReplay (goal_replay.hpp) for Python, the Agent's goal_replay
// step. The binding translates: the rule dict to and from GoalReplayConfig (with the Python
// Agent's checks and messages, rule.hpp), goals and states from NumPy, and the saved state (the
// agent file's "goal_replay" part: the kept states packed as numpy.packbits(axis=1), their
// flags, seen, next_starts, view, coarse_held, reached, goal_reached and, with own counts, the
// counts) to and from becca::agent::GoalReplayState, whose checks are C++'s (GoalReplay::check,
// restore); only the Python types are checked here. The bit-pair counts are the coarse
// recording view's (shared, with its mutex) or its own CoActivation's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "becca/agent/goal_replay.hpp"
#include "checked.hpp"
#include "common.hpp"
#include "library.hpp"
#include "py_co_activation.hpp"
#include "py_coarse_record_view.hpp"
#include "rule.hpp"
#include "agent_rules.hpp"
#include "saved_conversion.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;

namespace {

using becca::agent::GoalReplayConfig;
using becca_bindings::kMaxBits;
using becca_bindings::PyCoActivation;
using becca_bindings::PyCoarseRecordingView;
using State = becca::State<kMaxBits>;
using Core = becca::agent::GoalReplay<kMaxBits>;

constexpr const char* kKeyword = "goal_replay";
constexpr std::uint64_t kMaxCounter = std::uint64_t{1} << 62;

py::dict to_dict(const GoalReplayConfig& c) {
  py::dict d;
  d["history"] = c.history;
  d["node_budget"] = c.node_budget;
  d["set_view"] = c.set_view;
  d["hold_view"] = c.hold_view;
  d["scoped"] = c.scoped;
  return d;
}

bool is_bool_flag(const py::handle& v) {
  static const py::handle bool_ = py::object(py::module_::import("numpy").attr("bool_")).release();
  return py::isinstance<py::bool_>(v) || py::isinstance(v, bool_);
}

class PyGoalReplay {
 public:
  PyGoalReplay(const py::dict& rule, std::int64_t n_bits, const py::handle& command_mask, const py::object& coarse)
      : core_(becca_bindings::goal_replay_config_of(rule), becca_bindings::checked_n_bits(n_bits),
              becca_bindings::to_bitset<kMaxBits>(command_mask, becca_bindings::checked_n_bits(n_bits), "command_mask"),
              coarse.is_none()) {
    coarse_object_ = coarse;
    if (!coarse.is_none()) {
      // an uninitialised view (made with __new__): TypeError; another type: the cast's error
      coarse_ = py::isinstance<PyCoarseRecordingView>(coarse)
                    ? &becca_bindings::initialised<PyCoarseRecordingView>(coarse, "CoarseRecordingView")
                    : &coarse.cast<PyCoarseRecordingView&>();
      if (coarse_->core().n_bits() != core_.n_bits())
        throw py::value_error("goal_replay: the coarse recording view has another n_bits");
      counts_object_ = coarse_->counts();
    } else {
      counts_object_ = py::type::of<PyCoActivation>()(n_bits);
    }
    counts_ = &counts_object_.cast<PyCoActivation&>();
  }

  const Core& core() const { return core_; }
  py::dict rule() const { return to_dict(core_.config()); }
  py::object counts() const { return counts_object_; }
  py::object coarse() const { return coarse_object_; }
  py::object base_view() const { return base_view_object_; }
  // A RecordingView (an object with engine_params(): record_view, record_first_view) or None.
  void set_base_view(const py::object& view) {
    std::optional<becca::RecordingView<kMaxBits>> base;
    if (!view.is_none()) {
      const py::dict params = view.attr("engine_params")();
      const std::size_t n = core_.n_bits();
      base = becca::RecordingView<kMaxBits>{
          becca_bindings::to_bitset<kMaxBits>(params["record_first_view"], n, "record_first_view"),
          becca_bindings::to_bitset<kMaxBits>(params["record_view"], n, "record_view")};
    }
    becca_bindings::Locked lock(counts_->mutex());
    core_.set_base_view(base);
    base_view_object_ = view;
  }

  py::object view() const {
    becca_bindings::Locked lock(counts_->mutex());
    if (!core_.view()) return py::none();
    return becca_bindings::to_numpy<kMaxBits>(*core_.view(), core_.n_bits());
  }

  py::list reached() const {
    becca_bindings::Locked lock(counts_->mutex());
    py::list out;
    for (const auto& masks : core_.reached()) out.append(masks_array(masks));
    return out;
  }

  void before_observe(const py::handle& state) {
    const State s = becca_bindings::to_bitset<kMaxBits>(state, core_.n_bits(), "state");
    becca_bindings::Locked lock(counts_->mutex());
    core_.before_observe(counts_->core(), s);
  }

  void reset() {
    becca_bindings::Locked lock(counts_->mutex());
    core_.reset();
  }

  void after_observe(const py::handle& state, const py::handle& goal) {
    if (!core_.config().scoped) return;
    {
      becca_bindings::Locked lock(counts_->mutex());
      if (core_.goal_reached().value_or(false)) return;
    }
    const State s = becca_bindings::to_bitset<kMaxBits>(state, core_.n_bits(), "state");
    const auto masks = goal_masks(goal);
    becca_bindings::Locked lock(counts_->mutex());
    core_.after_observe(s, masks);
  }

  bool was_reached(const py::handle& goal) const {
    const auto masks = goal_masks(goal);
    becca_bindings::Locked lock(counts_->mutex());
    return core_.was_reached(masks);
  }

  py::tuple recent() const {
    becca_bindings::Locked lock(counts_->mutex());
    const auto [states, starts] = core_.recent();
    py::array_t<bool> flags(static_cast<py::ssize_t>(starts.size()));
    for (std::size_t i = 0; i < starts.size(); ++i) flags.mutable_at(static_cast<py::ssize_t>(i)) = starts[i];
    return py::make_tuple(becca_bindings::states_to_numpy<kMaxBits>(states, core_.n_bits()), flags);
  }

  py::array_t<bool> groups(const py::handle& masks) const {
    const auto m = masks_from(masks, "masks");
    becca_bindings::Locked lock(counts_->mutex());
    return becca_bindings::to_numpy<kMaxBits>(core_.groups(counts_->core(), m), core_.n_bits());
  }

  std::size_t on_goal(const py::handle& goal, const becca_bindings::PyEngine& engine) {
    const auto masks = goal_masks(goal);
    if (engine.n_bits() != core_.n_bits())
      throw py::value_error("goal_replay: the engine has n_bits = " + std::to_string(engine.n_bits()) +
                            ", the replay " + std::to_string(core_.n_bits()));
    return engine.visit([&](const auto& slot) {
      py::gil_scoped_release release;
      std::scoped_lock lock(counts_->mutex(), slot.mutex());
      return core_.on_goal(counts_->core(), masks, slot.engine(), coarse_ ? &coarse_->core_mut() : nullptr);
    });
  }

  // The saved state itself (its own counts apart), to and from the C++ Agent's replay (bc.Agent's
  // native path); restore() also sets the coarse view's held flag, as set_state does.
  becca::agent::GoalReplayState saved() const {
    becca_bindings::Locked lock(counts_->mutex());
    return core_.saved(coarse_ != nullptr && coarse_->core().held());
  }
  void restore(const becca::agent::GoalReplayState& saved) {
    becca_bindings::Locked lock(counts_->mutex());
    core_.restore(saved, coarse_ != nullptr);
    if (coarse_ != nullptr) coarse_->core_mut().set_held(saved.coarse_held);
  }

  // The saved state (becca::agent::GoalReplayState) as the dict the agent file holds.
  py::dict get_state() const {
    becca::agent::GoalReplayState saved;
    {
      becca_bindings::Locked lock(counts_->mutex());
      saved = core_.saved(coarse_ != nullptr && coarse_->core().held());
    }
    py::dict state;
    state["states"] = becca_bindings::saved_to_numpy(saved.states);
    state["starts"] = becca_bindings::saved_to_numpy(saved.starts);
    state["seen"] = static_cast<std::uint64_t>(saved.seen);
    state["next_starts"] = saved.next_starts;
    state["view"] = saved.view ? py::object(becca_bindings::saved_to_numpy(becca::SavedArray<bool>(*saved.view)))
                               : py::object(py::none());
    state["coarse_held"] = saved.coarse_held;
    py::list reached;
    for (const auto& masks : saved.reached) reached.append(becca_bindings::saved_to_numpy(masks));
    state["reached"] = reached;
    state["goal_reached"] = saved.goal_reached ? py::object(py::bool_(*saved.goal_reached)) : py::object(py::none());
    if (core_.own_counts()) state["counts"] = counts_object_.attr("get_state")();
    return state;
  }

  // The dict back into a becca::agent::GoalReplayState (types only); GoalReplay::check() and
  // restore() check the values. With own counts, "counts" goes to the CoActivation's set_state
  // once the rest has passed the checks.
  void set_state(const py::dict& state) {
    for (const char* key : {"states", "starts", "seen", "view", "next_starts"})
      if (!state.contains(key)) throw py::value_error(std::string("goal_replay: the state has no '") + key + "'");
    becca::agent::GoalReplayState saved;
    const py::object seen_object = state["seen"];
    const std::optional<std::int64_t> seen =
        becca_bindings::is_python_int(seen_object) ? becca_bindings::int64_of(seen_object) : std::nullopt;
    if (!seen)
      throw py::value_error("goal_replay: 'seen' must be an int from 0 to " + std::to_string(kMaxCounter) + ", got " +
                            becca_bindings::repr_of(seen_object));
    saved.seen = *seen;
    const py::array packed = py::array::ensure(state["states"]), starts = py::array::ensure(state["starts"]);
    // a saved array of the wrong dtype keeps its shape for the message; one that is no array at
    // all gets a shape that fits nothing
    saved.states_typed = packed && packed.dtype().kind() == 'u' && packed.itemsize() == 1;
    saved.states = saved.states_typed ? becca_bindings::saved_from_numpy<std::uint8_t>(packed) : shape_only(packed);
    saved.starts_typed = starts && starts.dtype().kind() == 'b';
    if (saved.starts_typed) {
      saved.starts = becca_bindings::saved_from_numpy<bool>(starts);
    } else {
      const auto s = shape_only(starts);
      saved.starts.shape = s.shape;
    }
    const py::object view_object = state["view"];
    if (!view_object.is_none()) {
      const py::array a = py::array::ensure(view_object);
      if (!a || a.dtype().kind() != 'b' || a.ndim() != 1)
        throw py::value_error("goal_replay: 'view' must be None or a bool array of " + std::to_string(core_.n_bits()));
      saved.view = becca_bindings::saved_from_numpy<bool>(a).values;
    }
    if (!is_bool_flag(state["next_starts"])) throw py::value_error("goal_replay: 'next_starts' must be True or False");
    saved.next_starts = state["next_starts"].cast<bool>();
    const py::object held = state.attr("get")("coarse_held", false);  // absent in files written before hold_view
    if (!is_bool_flag(held))
      throw py::value_error("goal_replay: 'coarse_held' must be True or False (True only with a coarse recording view)");
    saved.coarse_held = held.cast<bool>();
    const py::object reached_object = state.attr("get")("reached", py::list());  // absent before scoped
    bool reached_ok = py::isinstance<py::list>(reached_object);
    if (reached_ok)
      for (const auto& r : reached_object.cast<py::list>()) {
        const py::array a = py::array::ensure(r);
        if (!a || a.dtype().kind() != 'b') {
          reached_ok = false;
          break;
        }
        saved.reached.push_back(becca_bindings::saved_from_numpy<bool>(a));
      }
    if (!reached_ok)
      throw py::value_error("goal_replay: 'reached' must be a list of (masks, " + std::to_string(core_.n_bits()) +
                            ") bool arrays");
    const py::object goal_reached_object = state.attr("get")("goal_reached");
    if (!goal_reached_object.is_none() && !is_bool_flag(goal_reached_object))
      throw py::value_error("goal_replay: 'goal_reached' must be None, True or False");
    if (!goal_reached_object.is_none()) saved.goal_reached = goal_reached_object.cast<bool>();
    {
      becca_bindings::Locked lock(counts_->mutex());
      core_.check(saved, coarse_ != nullptr);
    }
    if (core_.own_counts()) {
      if (!state.contains("counts") || !py::isinstance<py::dict>(state["counts"]))
        throw py::value_error("goal_replay: 'counts' must be the dict CoActivation.get_state returned");
      counts_object_.attr("set_state")(state["counts"]);
    }
    becca_bindings::Locked lock(counts_->mutex());
    core_.restore(saved, coarse_ != nullptr);
    if (coarse_ != nullptr) coarse_->core_mut().set_held(saved.coarse_held);
  }

 private:
  py::array_t<bool> masks_array(const std::vector<State>& masks) const {
    const auto n = core_.n_bits();
    py::array_t<bool> a({static_cast<py::ssize_t>(masks.size()), static_cast<py::ssize_t>(n)});
    auto w = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < masks.size(); ++i)
      for (std::size_t b = 0; b < n; ++b) w(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(b)) = masks[i][b];
    return a;
  }

  std::vector<State> masks_from(const py::handle& obj, const char* what) const {
    auto a = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(obj);  // C order: read by rows
    const std::size_t n = core_.n_bits();
    if (!a || (a.ndim() != 1 && a.ndim() != 2) || static_cast<std::size_t>(a.shape(a.ndim() - 1)) != n)
      throw py::value_error(std::string("goal_replay: ") + what + ": expected bool masks (k, " + std::to_string(n) + ")");
    const py::ssize_t k = a.ndim() == 1 ? 1 : a.shape(0);
    const bool* data = a.data();
    std::vector<State> out(static_cast<std::size_t>(k));
    for (py::ssize_t i = 0; i < k; ++i)
      for (std::size_t b = 0; b < n; ++b)
        if (data[static_cast<std::size_t>(i) * n + b]) out[static_cast<std::size_t>(i)].set(b);
    return out;
  }

  // An array's shape without its values ({kNoArray} for none).
  static becca::SavedArray<std::uint8_t> shape_only(const py::array& a) {
    becca::SavedArray<std::uint8_t> out;
    if (!a) {
      out.shape = {becca::agent::GoalReplayState::kNoArray};
      return out;
    }
    for (py::ssize_t d = 0; d < a.ndim(); ++d) out.shape.push_back(static_cast<std::size_t>(a.shape(d)));
    return out;
  }

  std::vector<State> goal_masks(const py::handle& goal) const { return masks_from(goal.attr("masks"), "goal"); }

  Core core_;
  py::object coarse_object_;
  PyCoarseRecordingView* coarse_ = nullptr;
  py::object counts_object_;
  PyCoActivation* counts_ = nullptr;
  py::object base_view_object_ = py::none();
};

}  // namespace

void bind_goal_replay(py::module_& m) {
  using becca_bindings::checked;
  constexpr const char* kName = "GoalReplay";
  py::class_<PyGoalReplay> c(
      m, "GoalReplay",
      "The goal-group replay (the Agent's goal_replay; docs/algorithm.md, \"Goal-group replay\"), in C++\n"
      "(becca::agent::GoalReplay): keeps the last `history` states; when the goal changes, records them\n"
      "again over the union of the goal bits' one-hot groups and (set_view) records over it from then on.");
  c.attr("MAX_REACHED") = Core::kMaxReached;
  c.attr("MAX_HISTORY") = GoalReplayConfig::kMaxHistory;
  c.def(py::init<const py::dict&, std::int64_t, const py::handle&, const py::object&>(), py::arg("rule"),
        py::arg("n_bits"), py::arg("command_mask"), py::arg("coarse") = py::none(),
        "rule: a dict of the keys of default_rule() (missing ones take its values; ValueError naming the key\n"
        "otherwise); coarse: the CoarseRecordingView whose counts it shares and holds (None: own counts).")
      .def_static("default_rule", [] { return to_dict(GoalReplayConfig{}); },
                  "The rule's keys and defaults (the \"learned\" preset's rule, GOAL_REPLAY), as a dict.")
      .def_static("checked_rule", [](const py::dict& value) { return to_dict(becca_bindings::goal_replay_config_of(value)); }, py::arg("rule"),
                  "`rule` over default_rule(), checked (ValueError naming the key), as a new dict.")
      .def_property_readonly("rule", checked(kName, &PyGoalReplay::rule), "The rule in effect (a new dict).")
      .def_property_readonly("n_bits", checked(kName, [](const PyGoalReplay& r) { return r.core().n_bits(); }), "Bits per state.")
      .def_property_readonly("own_counts", checked(kName, [](const PyGoalReplay& r) { return r.core().own_counts(); }),
                             "True when the replay counts the states itself (no coarse recording view).")
      .def_property_readonly("counts", checked(kName, &PyGoalReplay::counts), "The bit-pair counts (a CoActivation).")
      .def_property_readonly("coarse", checked(kName, &PyGoalReplay::coarse), "The coarse recording view it shares counts with, or None.")
      .def_property("base_view", checked(kName, &PyGoalReplay::base_view),
                    py::cpp_function(checked(kName, [](PyGoalReplay& r, const py::object& v) { r.set_base_view(v); }),
                                     py::is_method(c), py::arg("view")),
                    "The caller's recording view (a RecordingView, or None), restored on leaving a replay's view.")
      .def_property_readonly("view", checked(kName, &PyGoalReplay::view), "The last G replayed (a bool array), or None.")
      .def_property_readonly("reached", checked(kName, &PyGoalReplay::reached),
                             "With scoped: the goals (bool masks (k, n_bits)) an observed state satisfied, oldest first.")
      .def("before_observe", checked(kName, &PyGoalReplay::before_observe), py::arg("state"),
           "Keeps `state` (and counts it, with own counts).")
      .def("reset", checked(kName, &PyGoalReplay::reset), "An episode ends: no replayed window spans this point.")
      .def("after_observe", checked(kName, &PyGoalReplay::after_observe), py::arg("state"), py::arg("goal"),
           "With scoped: notes `goal` (a Goal) as reached once `state` satisfies it.")
      .def("_was_reached", checked(kName, &PyGoalReplay::was_reached), py::arg("goal"),
           "Whether `goal` (a Goal, its masks in order) is among the goals reached.")
      .def("recent", checked(kName, &PyGoalReplay::recent), "The kept states, oldest first, and their episode-start flags (two arrays).")
      .def("groups", checked(kName, &PyGoalReplay::groups), py::arg("masks"),
           "G: the union of the one-hot groups of the bits set in `masks` (a goal bit whose group is not found\n"
           "counts alone), a bool array.")
      .def("on_goal", checked(kName, &PyGoalReplay::on_goal), py::arg("goal"), py::arg("engine"),
           "The replay for a new goal (a Goal); returns the number of windows added.")
      .def("_saved", checked(kName, &PyGoalReplay::saved), "The saved state (an opaque C++ value; its own counts apart).")
      .def("_restore", checked(kName, &PyGoalReplay::restore), py::arg("saved"),
           "Restores an opaque saved state (from _saved or bc.NativeAgent._saved).")
      .def("get_state", checked(kName, &PyGoalReplay::get_state),
           "The kept states (oldest first, packed as numpy.packbits(axis=1)), their flags, seen, next_starts,\n"
           "view, coarse_held, reached, goal_reached and, with own counts, the counts.")
      .def("set_state", checked(kName, &PyGoalReplay::set_state), py::arg("state"),
           "Restores what get_state returned; ValueError for shapes or values that do not fit.")
      .def("__repr__", checked(kName, [](const PyGoalReplay& r) {
        return "GoalReplay(n_bits=" + std::to_string(r.core().n_bits()) + ")";
      }));
}

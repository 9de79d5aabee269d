// Python bindings of the bit statistics (bit_statistics.hpp): bc.BitStatistics; of the
// co-activation counts (co_activation.hpp): bc.CoActivation; and of the narrowing
// (becca/agent/narrowing_trigger.hpp): bc.PlanNarrowing. One width (the widest, kMaxBits: the
// engine's limit) serves every n_bits; the counts are per bit, so the width costs only in the
// state conversions. The projection rule's arguments default to ProjectionRule's defaults and
// are checked by its validate(). The saved states (get_state / set_state) and the narrowing's
// step are C++'s; here they are converted to and from Python values.
//
// Threads: each object has a mutex held for every access; no call waits for the GIL while
// holding it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <mutex>
#include <string>
#include <vector>

#include "becca/core/bit_statistics.hpp"
#include "becca/core/co_activation.hpp"
#include "becca/agent/narrowing_trigger.hpp"
#include "py_bit_statistics.hpp"
#include "py_co_activation.hpp"
#include "checked.hpp"
#include "common.hpp"
#include "library.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;
using becca_bindings::to_bitset;
using becca_bindings::to_numpy;
using becca_bindings::PyCoActivation;
using becca_bindings::PyBitStatistics;
using becca_bindings::checked;

namespace {

constexpr std::size_t kWidth = becca_bindings::kMaxBits;
using S = becca::State<kWidth>;

// bc.PlanNarrowing: becca::agent::NarrowingTrigger at the widest width (narrowing_trigger.hpp,
// which checks the arguments and the saved state and runs the step), with its mutex.
class PyPlanNarrowing {
 public:
  using Core = becca::agent::NarrowingTrigger<kWidth>;

  PyPlanNarrowing(std::int64_t n_bits, std::int64_t after, const py::handle& command_mask, bool slow,
                  std::int64_t min_intervals, double min_share)
      : core_(becca_bindings::checked_n_bits(n_bits), config(after, slow, min_intervals, min_share),
              command_mask.is_none() ? S{}
                                     : to_bitset<kWidth>(command_mask, becca_bindings::checked_n_bits(n_bits),
                                                         "command_mask")) {}

  std::size_t n_bits() const { return core_.n_bits(); }
  std::uint64_t narrowed() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return core_.narrowed();
  }
  bool tracking() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return core_.tracking();
  }

  bool after_step(const becca_bindings::PyEngine& engine, const py::object& statistics, const py::object& follow,
                  bool chain) {
    core_.check_engine(engine.n_bits());
    const PyBitStatistics* stats = statistics.is_none() ? nullptr : &statistics.cast<const PyBitStatistics&>();
    core_.check_statistics(stats != nullptr ? &stats->stats() : nullptr);
    const std::optional<std::int64_t> plan =
        follow.is_none() ? std::nullopt : std::optional<std::int64_t>(follow.cast<std::int64_t>());
    return engine.visit([&](const auto& slot) {
      py::gil_scoped_release release;
      std::mutex dummy;  // when no statistics are given
      std::scoped_lock lock(mutex_, slot.mutex(), stats != nullptr ? stats->mutex() : dummy);
      try {
        return core_.after_step(slot.engine(), stats != nullptr ? &stats->stats() : nullptr, plan, chain);
      } catch (const std::out_of_range& e) {
        throw py::key_error(e.what());
      }
    });
  }

  py::dict get_state() const {
    Core::Saved saved;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      saved = core_.saved();
    }
    py::dict d;
    d["plans"] = becca_bindings::saved_to_numpy(saved.plans);
    d["successes"] = becca_bindings::saved_to_numpy(saved.successes);
    d["starts"] = becca_bindings::saved_to_numpy(saved.starts);
    if (saved.followed) {
      py::dict followed;
      followed["plan"] = saved.followed->plan;
      followed["weight"] = saved.followed->weight;
      followed["state"] = to_numpy<kWidth>(saved.followed->state, n_bits());
      d["followed"] = followed;
    } else {
      d["followed"] = py::none();
    }
    d["narrowed"] = static_cast<std::uint64_t>(saved.narrowed);
    return d;
  }

  void set_state(const py::array_t<std::int64_t, py::array::forcecast>& plans,
                 const py::array_t<std::int64_t, py::array::forcecast>& successes,
                 const py::array_t<bool, py::array::forcecast>& starts, const py::object& followed_plan,
                 double followed_weight, const py::object& followed_state, std::int64_t narrowed) {
    Core::Saved saved;
    saved.plans = becca_bindings::saved_from_numpy(plans);
    saved.successes = becca_bindings::saved_from_numpy(successes);
    saved.starts = becca_bindings::saved_from_numpy(starts);
    saved.narrowed = narrowed;
    if (!followed_plan.is_none()) {
      // An int that fits in int64 (a float, a str, a bool or a huge int is a ValueError naming
      // the argument, not pybind11's cast error); the range is checked in C++.
      const std::optional<std::int64_t> id = becca_bindings::int64_of(followed_plan);
      if (!id)
        throw py::value_error("PlanNarrowing.set_state: the followed plan needs an id >= 0 (an int from 0 to "
                              "2**63 - 1), got " + py::repr(followed_plan).cast<std::string>());
      saved.followed = Core::Saved::Followed{*id, followed_weight, to_bitset<kWidth>(followed_state, n_bits(), "followed state")};
    }
    std::lock_guard<std::mutex> lock(mutex_);
    core_.restore(saved);
  }

 private:
  static becca::agent::NarrowingTriggerConfig config(std::int64_t after, bool slow, std::int64_t min_intervals,
                                                     double min_share) {
    becca::agent::NarrowingTriggerConfig c;
    c.after = after;
    c.slow = slow;
    c.min_intervals = min_intervals;
    c.min_share = min_share;
    return c;
  }

  Core core_;
  mutable std::mutex mutex_;
};

constexpr const char* kRuleDoc =
    "min_frequency: bits set in fewer than this fraction of observed states are dropped (0 = off).\n"
    "min_recurrence: bits are kept, highest lift first with by_lift else most frequent first, while the\n"
    "  product of their frequencies (the context's expected recurrence rate) stays >= this; a bit that would\n"
    "  take it below is skipped (0 = off).\n"
    "min_lift: bits whose lift (frequency among goal-history states / frequency among all) is below this are\n"
    "  dropped (0 = off).\n"
    "exclude: a mask of bits never kept (e.g. the command bits), or None.\n"
    "by_lift: the order in which min_recurrence takes bits: by lift (True) or by frequency (False).\n"
    "max_frequency: bits set in more than this fraction of observed states are dropped (1 = off): a bit\n"
    "  that is nearly always on tells states apart no better than none.";

}  // namespace

void bind_bit_statistics(py::module_& m) {
  const becca::ProjectionRule kRule{};  // the defaults: every bit kept
  py::class_<PyBitStatistics>(
      m, "BitStatistics",
      "How often each state bit is set: over every observed state, and over the states of goal-reaching\n"
      "histories. Its projections keep the bits of a state that recur (and, with min_lift, that are more\n"
      "common before the goal than elsewhere): the learned projection of docs/algorithm.md.")
      .def(py::init<std::int64_t>(), py::arg("n_bits"), "Empty statistics over n_bits bits (1..MAX_BITS).")
      .def_property_readonly("n_bits", checked("BitStatistics", &PyBitStatistics::n_bits), "Bits per state.")
      .def_property_readonly("states", checked("BitStatistics", &PyBitStatistics::states), "States observed so far.")
      .def_property_readonly("goal_states", checked("BitStatistics", &PyBitStatistics::goal_states),
                             "States of goal-reaching histories counted so far.")
      .def("observe", checked("BitStatistics", &PyBitStatistics::observe), py::arg("state"), "Counts one state of the stream.")
      .def("observe_goal_history", checked("BitStatistics", &PyBitStatistics::observe_goal_history), py::arg("states"),
           "Counts the states of a goal-reaching history (2-D, oldest first), all but the last (the goal state).")
      .def("frequencies", checked("BitStatistics", &PyBitStatistics::frequencies),
           "Fraction of observed states with each bit set (float array of n_bits; zeros before any state).")
      .def("lifts", checked("BitStatistics", &PyBitStatistics::lifts),
           "Each bit's frequency among goal-history states over its frequency among all states, with one\n"
           "pseudo-state at the overall frequency (float array; 1 for a bit never seen).")
      .def("project", checked("BitStatistics", &PyBitStatistics::project), py::arg("state"), py::arg("min_frequency") = kRule.min_frequency,
           py::arg("min_recurrence") = kRule.min_recurrence, py::arg("min_lift") = kRule.min_lift, py::arg("exclude") = py::none(),
           py::arg("by_lift") = kRule.by_lift, py::arg("max_frequency") = kRule.max_frequency,
           (std::string("The bits of `state` the rule keeps (bool array; may be empty).\n") + kRuleDoc).c_str())
      .def("projected_tails", checked("BitStatistics", &PyBitStatistics::projected_tails), py::arg("history"), py::arg("min_frequency") = kRule.min_frequency,
           py::arg("min_recurrence") = kRule.min_recurrence, py::arg("min_lift") = kRule.min_lift, py::arg("exclude") = py::none(),
           py::arg("by_lift") = kRule.by_lift, py::arg("max_frequency") = kRule.max_frequency,
           (std::string("Every tail (length >= 2) of a goal-reaching history with its first element projected;\n"
                        "tails whose projection is empty are left out. A list of 2-D bool arrays, longest first.\n") +
            kRuleDoc)
               .c_str())
      .def("erase_loops", checked("BitStatistics", &PyBitStatistics::erase_loops), py::arg("history"), py::arg("min_frequency") = kRule.min_frequency,
           py::arg("min_recurrence") = kRule.min_recurrence, py::arg("min_lift") = kRule.min_lift, py::arg("exclude") = py::none(),
           py::arg("by_lift") = kRule.by_lift, py::arg("max_frequency") = kRule.max_frequency,
           (std::string("Loop erasure of a goal-reaching history (2-D, oldest first): where it returns to a state\n"
                        "with the same projection, the detour is cut (docs/algorithm.md, \"Loop erasure\"). The kept\n"
                        "states as a 2-D bool array; the goal state is never cut.\n") +
            kRuleDoc)
               .c_str())
      .def("learn_from_goal_history", checked("BitStatistics", &PyBitStatistics::learn_from_goal_history), py::arg("engine"),
           py::arg("add_tails") = true, py::arg("erase_loops") = false, py::arg("min_frequency") = kRule.min_frequency,
           py::arg("min_recurrence") = kRule.min_recurrence, py::arg("min_lift") = kRule.min_lift,
           py::arg("exclude") = py::none(), py::arg("by_lift") = kRule.by_lift,
           py::arg("max_frequency") = kRule.max_frequency,
           (std::string("The learned projection's step on the history `engine` has just judged (its history(),\n"
                        "oldest first, the last state the goal state), in one call: a history of fewer than 2\n"
                        "states is ignored (the goal interval ends either way: end_interval); otherwise its states\n"
                        "are counted (observe_goal_history), and with\n"
                        "add_tails it is loop-erased (with erase_loops) and its projected tails are added to\n"
                        "engine.library. Returns the number of tails added (an identical stored sequence is\n"
                        "reinforced instead). Raises ValueError if the engine's n_bits differs.\n") +
            kRuleDoc)
               .c_str())
      .def("end_interval", checked("BitStatistics", &PyBitStatistics::end_interval),
           "Ends the current goal interval (the states observed since the last call): each bit set in one of\n"
           "its states counts an interval, each bit set in all of them an interval throughout. An interval\n"
           "with no state is not counted. learn_from_goal_history calls it first, on every goal event.")
      .def_property_readonly("intervals", checked("BitStatistics", &PyBitStatistics::intervals), "Goal intervals ended so far (non-empty).")
      .def("slow_bits", checked("BitStatistics", &PyBitStatistics::slow_bits), py::arg("min_intervals") = 20, py::arg("min_share") = 0.95,
           "The bits set in at least min_intervals goal intervals and set throughout at least min_share of\n"
           "them (bool array): bits that change between goals but not within them (docs/algorithm.md,\n"
           "\"Slow bits\").")
      .def("_saved", checked("BitStatistics", &PyBitStatistics::saved), "The saved state (an opaque C++ value).")
      .def("_restore", checked("BitStatistics", &PyBitStatistics::restore), py::arg("saved"),
           "Restores an opaque saved state (from _saved or bc.NativeAgent._saved).")
      .def("get_state", checked("BitStatistics", &PyBitStatistics::get_state), "The counts as a dict (for set_state, e.g. in a saved agent).")
      .def("set_state", checked("BitStatistics", &PyBitStatistics::set_state), py::arg("state"),
           "Restores counts written by get_state. Raises ValueError on a mismatch.")
      .def("__repr__", checked("BitStatistics", [](const PyBitStatistics& s) {
        return "BitStatistics(n_bits=" + std::to_string(s.n_bits()) + ", states=" + std::to_string(s.states()) +
               ", goal_states=" + std::to_string(s.goal_states()) + ")";
      }));

  py::class_<PyPlanNarrowing>(
      m, "PlanNarrowing",
      "Narrowing failed plans (docs/algorithm.md, \"Narrowing failed plans\"): for each plan followed, the bits\n"
      "common to every state it succeeded from. When a plan with at least `after` successes fails from a\n"
      "state lacking some of those bits (non-command bits; with slow=True only the slow bits of the bit\n"
      "statistics, BitStatistics.slow_bits(min_intervals, min_share)), a copy whose first element also\n"
      "requires them is added to the engine's library with the weight the plan had when followed.")
      .def(py::init<std::int64_t, std::int64_t, const py::handle&, bool, std::int64_t, double>(), py::arg("n_bits"),
           py::arg("after"), py::arg("command_mask") = py::none(), py::arg("slow") = false,
           py::arg("min_intervals") = 20, py::arg("min_share") = 0.95,
           "Empty bookkeeping over n_bits bits; after >= 1; command_mask: the bits never required (or None).")
      .def_property_readonly("n_bits", checked("PlanNarrowing", &PyPlanNarrowing::n_bits), "Bits per state.")
      .def_property_readonly("narrowed", checked("PlanNarrowing", &PyPlanNarrowing::narrowed), "Narrowed copies added so far.")
      .def_property_readonly("tracking", checked("PlanNarrowing", &PyPlanNarrowing::tracking),
                             "True while a followed plan waits for its judgement.")
      .def("after_step", checked("PlanNarrowing", &PyPlanNarrowing::after_step), py::arg("engine"), py::arg("statistics") = py::none(),
           py::arg("follow") = py::none(), py::arg("chain") = false,
           "One step, after engine.observe and the agent's decision: the plan the engine just judged\n"
           "(engine.last_judgement) updates its record or is narrowed; then `follow` (a plan id in the\n"
           "library) starts being followed from the engine's current state, or with chain=True nothing is\n"
           "followed (a chain segment). `statistics` (a BitStatistics) is needed with slow=True. Returns\n"
           "whether a narrowed copy was added. Raises KeyError if `follow` is not in the library,\n"
           "ValueError for a mismatched engine or statistics.")
      .def("get_state", checked("PlanNarrowing", &PyPlanNarrowing::get_state),
           "The bookkeeping as a dict: plans, successes (int64, k, by plan id), starts (bool, k x n_bits),\n"
           "followed (None or plan, weight, state) and narrowed.")
      .def("set_state", checked("PlanNarrowing", &PyPlanNarrowing::set_state), py::arg("plans"), py::arg("successes"), py::arg("starts"),
           py::arg("followed_plan") = py::none(), py::arg("followed_weight") = 0.0,
           py::arg("followed_state") = py::none(), py::arg("narrowed") = 0,
           "Restores the bookkeeping get_state returned. Raises ValueError on a mismatch.")
      .def("__repr__", checked("PlanNarrowing", [](const PyPlanNarrowing& n) {
        return "PlanNarrowing(n_bits=" + std::to_string(n.n_bits()) + ", narrowed=" + std::to_string(n.narrowed()) + ")";
      }));

  py::class_<PyCoActivation>(
      m, "CoActivation",
      "How often each pair of state bits is set together, over every observed state (n_bits^2 counters).\n"
      "Its coarse_view leaves out the bits that only refine a coarser bit: the coarse recording view of\n"
      "docs/algorithm.md.")
      .def(py::init<std::int64_t>(), py::arg("n_bits"), "Empty counts over n_bits bits (1..MAX_BITS).")
      .def_property_readonly("n_bits", checked("CoActivation", &PyCoActivation::n_bits), "Bits per state.")
      .def_property_readonly("states", checked("CoActivation", &PyCoActivation::states), "States observed so far.")
      .def("observe", checked("CoActivation", &PyCoActivation::observe), py::arg("state"), "Counts one state of the stream.")
      .def("pairs", checked("CoActivation", &PyCoActivation::pairs),
           "The counters as an (n_bits, n_bits) uint64 array: entry [a, b] counts the states with both bits\n"
           "set; the diagonal counts each bit.")
      .def("coarse_view", checked("CoActivation", &PyCoActivation::coarse_view), py::arg("exclude") = py::none(), py::arg("min_support") = 30,
           py::arg("max_frequency") = 0.8, py::arg("require_cover") = true,
           "Every bit outside `exclude` (a mask, e.g. the command bits, or None) except the bits that refine a\n"
           "coarser one: bit a, seen at least min_support times, refines bit b when b is on in every state\n"
           "where a is on and b is exactly the union of such bits (never on together, their counts adding\n"
           "up to b's); b must be outside `exclude` and set in at most max_frequency of the states. With\n"
           "require_cover=False the last condition is dropped: every bit that is only ever on with a coarser\n"
           "bit is left out. A bool array of n_bits.")
      .def("one_hot_group", checked("CoActivation", &PyCoActivation::one_hot_group), py::arg("bit"), py::arg("exclude") = py::none(),
           py::arg("node_budget") = 100000,
           "The one-hot group holding `bit` (a bool array of n_bits; all False if none is found): bits outside\n"
           "`exclude`, `bit` among them, never set together, whose counts add up to the states observed, so\n"
           "that exactly one was set in every state (the bins of one sensor). Found by an exact depth-first\n"
           "search (most counted bits first) of at most node_budget nodes. All False also when `bit` was never\n"
           "seen or is in `exclude`. Raises IndexError for a bit outside 0..n_bits-1.")
      .def("_saved", checked("CoActivation", &PyCoActivation::saved), "The saved state (an opaque C++ value).")
      .def("_restore", checked("CoActivation", &PyCoActivation::restore), py::arg("saved"),
           "Restores an opaque saved state (from _saved or bc.NativeAgent._saved).")
      .def("get_state", checked("CoActivation", &PyCoActivation::get_state), "The counts as a dict (for set_state, e.g. in a saved agent).")
      .def("set_state", checked("CoActivation", &PyCoActivation::set_state), py::arg("state"),
           "Restores counts written by get_state. Raises ValueError on a mismatch or inconsistent counts.")
      .def("__repr__", checked("CoActivation", [](const PyCoActivation& c) {
        return "CoActivation(n_bits=" + std::to_string(c.n_bits()) + ", states=" + std::to_string(c.states()) + ")";
      }));
}

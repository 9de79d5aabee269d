// Python bindings of the bit statistics and the learned projection (bit_statistics.hpp):
// bc.BitStatistics; and of the co-activation counts (co_activation.hpp): bc.CoActivation. One width (the widest, kMaxBits: the engine's limit) serves every n_bits;
// the counts are per bit, so the width costs only in the state conversions. The projection
// rule's arguments default to ProjectionRule's defaults and are checked by its validate().
//
// Threads: each object has a mutex held for every access; no call waits for the GIL while
// holding it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "becca/core/bit_statistics.hpp"
#include "becca/core/co_activation.hpp"
#include "common.hpp"
#include "library.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;
using becca_bindings::to_bitset;
using becca_bindings::to_numpy;

namespace {

constexpr std::size_t kWidth = becca_bindings::kMaxBits;
using Stats = becca::BitStatistics<kWidth>;
using S = becca::State<kWidth>;

becca::ProjectionRule make_rule(double min_frequency, double min_recurrence, double min_lift, bool by_lift,
                                double max_frequency) {
  becca::ProjectionRule rule;
  rule.by_lift = by_lift;
  rule.max_frequency = max_frequency;
  rule.min_frequency = min_frequency;
  rule.min_recurrence = min_recurrence;
  rule.min_lift = min_lift;
  try {
    rule.validate();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  return rule;
}

// An integer field of a set_state dict: an int (or an object with __index__, e.g. a numpy int)
// that fits in int64; anything else (a float, a string, a huge int) raises ValueError.
std::int64_t int_field(const py::dict& d, const char* key, const char* owner) {
  py::object value = d[key];
  if (py::isinstance<py::bool_>(value))
    throw py::value_error(std::string(owner) + ".set_state: '" + key + "' must be an int, got a bool");
  PyObject* index = PyNumber_Index(value.ptr());
  if (!index) {
    PyErr_Clear();
    throw py::value_error(std::string(owner) + ".set_state: '" + key + "' must be an int, got " +
                          py::repr(value).cast<std::string>());
  }
  const long long out = PyLong_AsLongLong(index);
  Py_DECREF(index);
  if (out == -1 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(std::string(owner) + ".set_state: '" + key + "' is out of range");
  }
  return out;
}

// A counts array of a set_state dict, as int64: refused unless its dtype is an integer type (a
// float array would be cut down to integers without a word).
py::array_t<std::int64_t> int_array_field(const py::dict& d, const char* key, const char* owner) {
  py::array a = py::array::ensure(d[key]);
  if (!a || (a.dtype().kind() != 'i' && a.dtype().kind() != 'u'))
    throw py::value_error(std::string(owner) + ".set_state: '" + key + "' must be an array of integer counts");
  return py::array_t<std::int64_t, py::array::forcecast>::ensure(a);
}

class PyBitStatistics {
 public:
  explicit PyBitStatistics(std::int64_t n_bits) : stats_(checked(n_bits)) {}

  std::size_t n_bits() const { return stats_.n_bits(); }

  void observe(const py::handle& state) {
    const S s = to_bitset<kWidth>(state, n_bits(), "state");
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.observe(s);
  }

  void observe_goal_history(const py::handle& states) {
    const std::vector<S> history = to_states(states, "states");
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.observe_goal_history(history.begin(), history.end());
  }

  std::uint64_t states() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_.states();
  }
  std::uint64_t goal_states() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_.goal_states();
  }

  py::array_t<double> frequencies() const {
    py::array_t<double> out(static_cast<py::ssize_t>(n_bits()));
    auto w = out.mutable_unchecked<1>();
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t b = 0; b < n_bits(); ++b) w(b) = stats_.frequency(b);
    return out;
  }
  py::array_t<double> lifts() const {
    py::array_t<double> out(static_cast<py::ssize_t>(n_bits()));
    auto w = out.mutable_unchecked<1>();
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t b = 0; b < n_bits(); ++b) w(b) = stats_.lift(b);
    return out;
  }

  py::array_t<bool> project(const py::handle& state, double min_frequency, double min_recurrence, double min_lift,
                            const py::handle& exclude, bool by_lift, double max_frequency) const {
    const becca::ProjectionRule rule = make_rule(min_frequency, min_recurrence, min_lift, by_lift, max_frequency);
    const S s = to_bitset<kWidth>(state, n_bits(), "state");
    const S x = exclude.is_none() ? S{} : to_bitset<kWidth>(exclude, n_bits(), "exclude");
    S out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      out = stats_.project(s, rule, x);
    }
    return to_numpy<kWidth>(out, n_bits());
  }

  py::list projected_tails(const py::handle& history, double min_frequency, double min_recurrence, double min_lift,
                           const py::handle& exclude, bool by_lift, double max_frequency) const {
    const becca::ProjectionRule rule = make_rule(min_frequency, min_recurrence, min_lift, by_lift, max_frequency);
    const std::vector<S> states = to_states(history, "history");
    const S x = exclude.is_none() ? S{} : to_bitset<kWidth>(exclude, n_bits(), "exclude");
    std::vector<std::vector<S>> tails;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tails = becca::projected_tails<kWidth>(states, stats_, rule, x);
    }
    py::list out;
    for (const auto& tail : tails) {
      py::array_t<bool> a({static_cast<py::ssize_t>(tail.size()), static_cast<py::ssize_t>(n_bits())});
      auto w = a.mutable_unchecked<2>();
      for (std::size_t i = 0; i < tail.size(); ++i)
        for (std::size_t b = 0; b < n_bits(); ++b) w(i, b) = tail[i][b];
      out.append(a);
    }
    return out;
  }

  py::array_t<bool> erase_loops(const py::handle& history, double min_frequency, double min_recurrence,
                                double min_lift, const py::handle& exclude, bool by_lift,
                                double max_frequency) const {
    const becca::ProjectionRule rule = make_rule(min_frequency, min_recurrence, min_lift, by_lift, max_frequency);
    const std::vector<S> states = to_states(history, "history");
    const S x = exclude.is_none() ? S{} : to_bitset<kWidth>(exclude, n_bits(), "exclude");
    std::vector<S> kept;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      kept = becca::erase_loops<kWidth>(states, stats_, rule, x);
    }
    py::array_t<bool> a({static_cast<py::ssize_t>(kept.size()), static_cast<py::ssize_t>(n_bits())});
    auto w = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < kept.size(); ++i)
      for (std::size_t b = 0; b < n_bits(); ++b) w(i, b) = kept[i][b];
    return a;
  }

  // becca::learn_from_goal_history on the engine's history and library. Both mutexes are
  // taken together (std::scoped_lock: no lock-order deadlock) with the GIL released.
  std::size_t learn_from_goal_history(const becca_bindings::PyEngine& engine, bool add_tails, bool erase_loops,
                                      double min_frequency, double min_recurrence, double min_lift,
                                      const py::handle& exclude, bool by_lift, double max_frequency) {
    const becca::ProjectionRule rule = make_rule(min_frequency, min_recurrence, min_lift, by_lift, max_frequency);
    if (engine.n_bits() != n_bits())
      throw py::value_error("the engine has n_bits = " + std::to_string(engine.n_bits()) +
                            ", these statistics " + std::to_string(n_bits()));
    const S x = exclude.is_none() ? S{} : to_bitset<kWidth>(exclude, n_bits(), "exclude");
    return engine.visit([&](const auto& slot) {
      py::gil_scoped_release release;
      std::scoped_lock lock(mutex_, slot.mutex());
      auto& e = slot.engine();
      return becca::learn_from_goal_history(e.library(), e.history().begin(), e.history().end(), stats_, rule, x,
                                            add_tails, erase_loops);
    });
  }

  py::dict get_state() const {
    std::lock_guard<std::mutex> lock(mutex_);
    py::dict d;
    d["n_bits"] = n_bits();
    d["states"] = stats_.states();
    d["goal_states"] = stats_.goal_states();
    d["counts"] = py::array_t<std::uint64_t>(static_cast<py::ssize_t>(n_bits()), stats_.counts().data());
    d["goal_counts"] = py::array_t<std::uint64_t>(static_cast<py::ssize_t>(n_bits()), stats_.goal_counts().data());
    return d;
  }

  void set_state(const py::dict& d) {
    for (const char* key : {"n_bits", "states", "goal_states", "counts", "goal_counts"})
      if (!d.contains(key)) throw py::value_error(std::string("BitStatistics.set_state: missing key '") + key + "'");
    if (int_field(d, "n_bits", "BitStatistics") != static_cast<std::int64_t>(n_bits()))
      throw py::value_error("BitStatistics.set_state: n_bits " + py::str(d["n_bits"]).cast<std::string>() +
                            " differs from this object's " + std::to_string(n_bits()));
    const auto read = [&](const char* key) {
      auto a = int_array_field(d, key, "BitStatistics");
      if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n_bits())
        throw py::value_error(std::string("BitStatistics.set_state: '") + key + "' must be " +
                              std::to_string(n_bits()) + " counts");
      std::vector<std::uint64_t> out(n_bits());
      auto r = a.unchecked<1>();
      for (std::size_t b = 0; b < n_bits(); ++b) {
        if (r(b) < 0) throw py::value_error(std::string("BitStatistics.set_state: negative count in '") + key + "'");
        out[b] = static_cast<std::uint64_t>(r(b));
      }
      return out;
    };
    const std::int64_t states = int_field(d, "states", "BitStatistics"),
                       goal_states = int_field(d, "goal_states", "BitStatistics");
    if (states < 0 || goal_states < 0) throw py::value_error("BitStatistics.set_state: negative total");
    auto counts = read("counts");
    auto goal_counts = read("goal_counts");
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      stats_.set_counts(static_cast<std::uint64_t>(states), std::move(counts), static_cast<std::uint64_t>(goal_states),
                        std::move(goal_counts));
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
  }

 private:
  static std::size_t checked(std::int64_t n_bits) {
    if (n_bits < 1 || n_bits > static_cast<std::int64_t>(kWidth))
      throw py::value_error("n_bits must be between 1 and " + std::to_string(kWidth) + ", got " +
                            std::to_string(n_bits));
    return static_cast<std::size_t>(n_bits);
  }

  std::vector<S> to_states(const py::handle& obj, const char* what) const {
    auto arr = py::array_t<bool, py::array::forcecast>::ensure(obj);
    if (!arr || arr.ndim() != 2 || static_cast<std::size_t>(arr.shape(1)) != n_bits())
      throw py::value_error(std::string(what) + ": expected a 2-D array (states, " + std::to_string(n_bits()) +
                            ") of 0/1");
    std::vector<S> out;
    out.reserve(static_cast<std::size_t>(arr.shape(0)));
    auto r = arr.unchecked<2>();
    for (py::ssize_t i = 0; i < arr.shape(0); ++i) {
      S s;
      for (std::size_t b = 0; b < n_bits(); ++b)
        if (r(i, b)) s.set(b);
      out.push_back(s);
    }
    return out;
  }

  Stats stats_;
  mutable std::mutex mutex_;
};

class PyCoActivation {
 public:
  explicit PyCoActivation(std::int64_t n_bits) : counts_(checked_bits(n_bits)) {}

  std::size_t n_bits() const { return counts_.n_bits(); }

  void observe(const py::handle& state) {
    const S s = to_bitset<kWidth>(state, n_bits(), "state");
    std::lock_guard<std::mutex> lock(mutex_);
    counts_.observe(s);
  }

  std::uint64_t states() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return counts_.states();
  }

  py::array_t<std::uint64_t> pairs() const {
    const auto n = static_cast<py::ssize_t>(n_bits());
    py::array_t<std::uint64_t> out({n, n});
    std::lock_guard<std::mutex> lock(mutex_);
    std::copy(counts_.pairs().begin(), counts_.pairs().end(), out.mutable_data());
    return out;
  }

  py::array_t<bool> coarse_view(const py::handle& exclude, std::int64_t min_support, double max_frequency,
                                bool require_cover) const {
    if (min_support < 1) throw py::value_error("min_support must be an int >= 1, got " + std::to_string(min_support));
    const S x = exclude.is_none() ? S{} : to_bitset<kWidth>(exclude, n_bits(), "exclude");
    S out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      try {
        out = counts_.coarse_view(x, static_cast<std::uint64_t>(min_support), max_frequency, require_cover);
      } catch (const std::invalid_argument& e) {
        throw py::value_error(e.what());
      }
    }
    return to_numpy<kWidth>(out, n_bits());
  }

  py::array_t<bool> one_hot_group(std::int64_t bit, const py::handle& exclude, std::int64_t node_budget) const {
    if (bit < 0 || bit >= static_cast<std::int64_t>(n_bits()))
      throw py::index_error("bit " + std::to_string(bit) + " out of range for n_bits = " + std::to_string(n_bits()));
    if (node_budget < 1) throw py::value_error("node_budget must be an int >= 1, got " + std::to_string(node_budget));
    const S x = exclude.is_none() ? S{} : to_bitset<kWidth>(exclude, n_bits(), "exclude");
    std::vector<std::size_t> group;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      group = counts_.one_hot_group(static_cast<std::size_t>(bit), x, static_cast<std::size_t>(node_budget));
    }
    S out;
    for (std::size_t b : group) out.set(b);
    return to_numpy<kWidth>(out, n_bits());
  }

  py::dict get_state() const {
    const auto n = static_cast<py::ssize_t>(n_bits());
    py::array_t<std::uint64_t> pairs({n, n});
    std::uint64_t states = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);  // one lock: the total and the counters agree
      states = counts_.states();
      std::copy(counts_.pairs().begin(), counts_.pairs().end(), pairs.mutable_data());
    }
    py::dict d;
    d["n_bits"] = n_bits();
    d["states"] = states;
    d["pairs"] = pairs;
    return d;
  }

  void set_state(const py::dict& d) {
    for (const char* key : {"n_bits", "states", "pairs"})
      if (!d.contains(key)) throw py::value_error(std::string("CoActivation.set_state: missing key '") + key + "'");
    if (int_field(d, "n_bits", "CoActivation") != static_cast<std::int64_t>(n_bits()))
      throw py::value_error("CoActivation.set_state: n_bits " + py::str(d["n_bits"]).cast<std::string>() +
                            " differs from this object's " + std::to_string(n_bits()));
    const std::int64_t states = int_field(d, "states", "CoActivation");
    if (states < 0) throw py::value_error("CoActivation.set_state: negative total");
    auto a = int_array_field(d, "pairs", "CoActivation");
    const auto n = static_cast<py::ssize_t>(n_bits());
    if (!a || a.ndim() != 2 || a.shape(0) != n || a.shape(1) != n)
      throw py::value_error("CoActivation.set_state: 'pairs' must be a " + std::to_string(n) + " x " +
                            std::to_string(n) + " array of counts");
    std::vector<std::uint64_t> pairs(static_cast<std::size_t>(n * n));
    auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i)
      for (py::ssize_t j = 0; j < n; ++j) {
        if (r(i, j) < 0) throw py::value_error("CoActivation.set_state: negative count in 'pairs'");
        pairs[static_cast<std::size_t>(i * n + j)] = static_cast<std::uint64_t>(r(i, j));
      }
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      counts_.set_counts(static_cast<std::uint64_t>(states), std::move(pairs));
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
  }

 private:
  static std::size_t checked_bits(std::int64_t n_bits) {
    if (n_bits < 1 || n_bits > static_cast<std::int64_t>(kWidth))
      throw py::value_error("n_bits must be between 1 and " + std::to_string(kWidth) + ", got " +
                            std::to_string(n_bits));
    return static_cast<std::size_t>(n_bits);
  }

  becca::CoActivation<kWidth> counts_;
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
      .def_property_readonly("n_bits", &PyBitStatistics::n_bits, "Bits per state.")
      .def_property_readonly("states", &PyBitStatistics::states, "States observed so far.")
      .def_property_readonly("goal_states", &PyBitStatistics::goal_states,
                             "States of goal-reaching histories counted so far.")
      .def("observe", &PyBitStatistics::observe, py::arg("state"), "Counts one state of the stream.")
      .def("observe_goal_history", &PyBitStatistics::observe_goal_history, py::arg("states"),
           "Counts the states of a goal-reaching history (2-D, oldest first), all but the last (the goal state).")
      .def("frequencies", &PyBitStatistics::frequencies,
           "Fraction of observed states with each bit set (float array of n_bits; zeros before any state).")
      .def("lifts", &PyBitStatistics::lifts,
           "Each bit's frequency among goal-history states over its frequency among all states, with one\n"
           "pseudo-state at the overall frequency (float array; 1 for a bit never seen).")
      .def("project", &PyBitStatistics::project, py::arg("state"), py::arg("min_frequency") = kRule.min_frequency,
           py::arg("min_recurrence") = kRule.min_recurrence, py::arg("min_lift") = kRule.min_lift, py::arg("exclude") = py::none(),
           py::arg("by_lift") = kRule.by_lift, py::arg("max_frequency") = kRule.max_frequency,
           (std::string("The bits of `state` the rule keeps (bool array; may be empty).\n") + kRuleDoc).c_str())
      .def("projected_tails", &PyBitStatistics::projected_tails, py::arg("history"), py::arg("min_frequency") = kRule.min_frequency,
           py::arg("min_recurrence") = kRule.min_recurrence, py::arg("min_lift") = kRule.min_lift, py::arg("exclude") = py::none(),
           py::arg("by_lift") = kRule.by_lift, py::arg("max_frequency") = kRule.max_frequency,
           (std::string("Every tail (length >= 2) of a goal-reaching history with its first element projected;\n"
                        "tails whose projection is empty are left out. A list of 2-D bool arrays, longest first.\n") +
            kRuleDoc)
               .c_str())
      .def("erase_loops", &PyBitStatistics::erase_loops, py::arg("history"), py::arg("min_frequency") = kRule.min_frequency,
           py::arg("min_recurrence") = kRule.min_recurrence, py::arg("min_lift") = kRule.min_lift, py::arg("exclude") = py::none(),
           py::arg("by_lift") = kRule.by_lift, py::arg("max_frequency") = kRule.max_frequency,
           (std::string("Loop erasure of a goal-reaching history (2-D, oldest first): where it returns to a state\n"
                        "with the same projection, the detour is cut (docs/algorithm.md, \"Loop erasure\"). The kept\n"
                        "states as a 2-D bool array; the goal state is never cut.\n") +
            kRuleDoc)
               .c_str())
      .def("learn_from_goal_history", &PyBitStatistics::learn_from_goal_history, py::arg("engine"),
           py::arg("add_tails") = true, py::arg("erase_loops") = false, py::arg("min_frequency") = kRule.min_frequency,
           py::arg("min_recurrence") = kRule.min_recurrence, py::arg("min_lift") = kRule.min_lift,
           py::arg("exclude") = py::none(), py::arg("by_lift") = kRule.by_lift,
           py::arg("max_frequency") = kRule.max_frequency,
           (std::string("The learned projection's step on the history `engine` has just judged (its history(),\n"
                        "oldest first, the last state the goal state), in one call: a history of fewer than 2\n"
                        "states is ignored; otherwise its states are counted (observe_goal_history), and with\n"
                        "add_tails it is loop-erased (with erase_loops) and its projected tails are added to\n"
                        "engine.library. Returns the number of tails added (an identical stored sequence is\n"
                        "reinforced instead). Raises ValueError if the engine's n_bits differs.\n") +
            kRuleDoc)
               .c_str())
      .def("get_state", &PyBitStatistics::get_state, "The counts as a dict (for set_state, e.g. in a saved agent).")
      .def("set_state", &PyBitStatistics::set_state, py::arg("state"),
           "Restores counts written by get_state. Raises ValueError on a mismatch.")
      .def("__repr__", [](const PyBitStatistics& s) {
        return "BitStatistics(n_bits=" + std::to_string(s.n_bits()) + ", states=" + std::to_string(s.states()) +
               ", goal_states=" + std::to_string(s.goal_states()) + ")";
      });

  py::class_<PyCoActivation>(
      m, "CoActivation",
      "How often each pair of state bits is set together, over every observed state (n_bits^2 counters).\n"
      "Its coarse_view leaves out the bits that only refine a coarser bit: the coarse recording view of\n"
      "docs/algorithm.md.")
      .def(py::init<std::int64_t>(), py::arg("n_bits"), "Empty counts over n_bits bits (1..MAX_BITS).")
      .def_property_readonly("n_bits", &PyCoActivation::n_bits, "Bits per state.")
      .def_property_readonly("states", &PyCoActivation::states, "States observed so far.")
      .def("observe", &PyCoActivation::observe, py::arg("state"), "Counts one state of the stream.")
      .def("pairs", &PyCoActivation::pairs,
           "The counters as an (n_bits, n_bits) uint64 array: entry [a, b] counts the states with both bits\n"
           "set; the diagonal counts each bit.")
      .def("coarse_view", &PyCoActivation::coarse_view, py::arg("exclude") = py::none(), py::arg("min_support") = 30,
           py::arg("max_frequency") = 0.8, py::arg("require_cover") = true,
           "Every bit outside `exclude` (a mask, e.g. the command bits, or None) except the bits that refine a\n"
           "coarser one: bit a, seen at least min_support times, refines bit b when b is on in every state\n"
           "where a is on and b is exactly the union of such bits (never on together, their counts adding\n"
           "up to b's); b must be outside `exclude` and set in at most max_frequency of the states. With\n"
           "require_cover=False the last condition is dropped: every bit that is only ever on with a coarser\n"
           "bit is left out. A bool array of n_bits.")
      .def("one_hot_group", &PyCoActivation::one_hot_group, py::arg("bit"), py::arg("exclude") = py::none(),
           py::arg("node_budget") = 100000,
           "The one-hot group holding `bit` (a bool array of n_bits; all False if none is found): bits outside\n"
           "`exclude`, `bit` among them, never set together, whose counts add up to the states observed, so\n"
           "that exactly one was set in every state (the bins of one sensor). Found by an exact depth-first\n"
           "search (most counted bits first) of at most node_budget nodes. All False also when `bit` was never\n"
           "seen or is in `exclude`. Raises IndexError for a bit outside 0..n_bits-1.")
      .def("get_state", &PyCoActivation::get_state, "The counts as a dict (for set_state, e.g. in a saved agent).")
      .def("set_state", &PyCoActivation::set_state, py::arg("state"),
           "Restores counts written by get_state. Raises ValueError on a mismatch or inconsistent counts.")
      .def("__repr__", [](const PyCoActivation& c) {
        return "CoActivation(n_bits=" + std::to_string(c.n_bits()) + ", states=" + std::to_string(c.states()) + ")";
      });
}

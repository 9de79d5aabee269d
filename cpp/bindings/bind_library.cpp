// Python binding of SequenceLibrary and its snapshots (SequenceInfo, Plan, Chain). Saving,
// loading and pickling are in bind_persistence.cpp.
//
// Every method is one lambda over the library's ByWidth view (library.hpp): `W` is the width
// of the view it is given. Objects made with __new__ alone have no C++ part: every method
// takes its object as the holder (held()), which pybind11 refuses to make for them.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "becca/core/recorder.hpp"
#include "common.hpp"
#include "goal.hpp"
#include "library.hpp"
#include "params.hpp"
#include "plans.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;
using namespace becca_bindings;

namespace becca_bindings {

std::string fmt_double(double v) { return py::repr(py::float_(v)).cast<std::string>(); }

std::uint64_t checked_id(std::int64_t id) {
  if (id < 0) throw py::key_error("no sequence with id " + std::to_string(id) + " (ids are >= 0)");
  return static_cast<std::uint64_t>(id);
}

// Runs `f`, turning the core's "unknown id" (std::out_of_range) into KeyError.
template <class F>
auto with_key_error(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::out_of_range& e) {
    throw py::key_error(e.what());
  }
}

std::string learning_repr(const becca::LearningParams& p) {
  static const auto fields = learning_table().fields();
  return fields_repr(fields, p);
}

py::dict learning_dict(const becca::LearningParams& p) {
  static const auto fields = learning_table().fields();
  return fields_dict(fields, p);
}

}  // namespace becca_bindings

namespace {

// The lambda under `f` with the library's lock and the GIL released (for the calls that can
// take long over a big library).
template <std::size_t W, class F>
auto released(const LibraryView<W>& v, F&& f) {
  py::gil_scoped_release release;
  std::lock_guard<std::mutex> lock(*v.mutex);
  return f(*v.library);
}

template <std::size_t W>
std::vector<becca::Plan<W>> compute_plans(const LibraryView<W>& v, const py::handle& state, const PyGoal& goal,
                                          bool include_failures) {
  const auto& g = goal.get<W>(v.library->n_bits());
  const auto s = to_bitset<W>(state, v.library->n_bits(), "state");
  return released(v, [&](const auto& lib) { return lib.plans(s, g, include_failures); });
}

// SequenceLibrary(n_bits, <LearningParams fields>): n_bits is checked first, then the fields.
template <class... M>
auto library_init(const Table<becca::LearningParams, M...>& t) {
  return [t](std::int64_t n_bits, py_type<M>... values) {
    const std::size_t bits = checked_n_bits(n_bits);
    const becca::LearningParams p = t.make(values...);
    return at_width(bits, [&](auto width) { return wrap_library(becca::SequenceLibrary<decltype(width)::value>(p, bits)); });
  };
}

}  // namespace

void bind_library(py::module_& m) {
  py::class_<becca::SequenceInfo, std::shared_ptr<becca::SequenceInfo>>(
      m, "SequenceInfo", "Weight and counters of one stored sequence (a snapshot).")
      .def_property_readonly("id", held_field(&becca::SequenceInfo::id), "The sequence's id.")
      .def_property_readonly("length", held_field(&becca::SequenceInfo::length), "Number of states.")
      .def_property_readonly("weight", held_field(&becca::SequenceInfo::weight), "Current weight.")
      .def_property_readonly("uses", held_field(&becca::SequenceInfo::uses), "Times an engine followed it as a plan.")
      .def_property_readonly("successes", held_field(&becca::SequenceInfo::successes), "Times it was reinforced.")
      .def_property_readonly("failures", held_field(&becca::SequenceInfo::failures), "Times it was weakened.")
      .def("__repr__", held([](const becca::SequenceInfo& i) {
        return "SequenceInfo(id=" + std::to_string(i.id) + ", length=" + std::to_string(i.length) +
               ", weight=" + fmt_double(i.weight) + ", uses=" + std::to_string(i.uses) +
               ", successes=" + std::to_string(i.successes) + ", failures=" + std::to_string(i.failures) + ")";
      }));

  py::class_<PyPlan, std::shared_ptr<PyPlan>>(
      m, "Plan",
      "A matching sequence offered as a plan (a snapshot taken by plans()).\n\n"
      "steps_to_goal is the index (>= 1) of the first element satisfying the goal; for a\n"
      "sequence that does not reach it (reaches_goal False, include_failures=True) it is\n"
      "length - 1, the horizon over which the sequence predicts no goal.")
      .def_property_readonly("id", held_field(&PyPlan::id), "Id of the sequence.")
      .def_property_readonly("steps_to_goal", held_field(&PyPlan::steps_to_goal), "States until the goal (see the class doc).")
      .def_property_readonly("reaches_goal", held_field(&PyPlan::reaches_goal), "Whether an element after the first satisfies the goal.")
      .def_property_readonly("weight", held_field(&PyPlan::weight), "Weight of the sequence.")
      .def_property_readonly("length", held_field(&PyPlan::length), "Number of states of the sequence.")
      .def_property_readonly("uses", held_field(&PyPlan::uses), "Times it was followed.")
      .def_property_readonly("successes", held_field(&PyPlan::successes), "Times it was reinforced.")
      .def_property_readonly("failures", held_field(&PyPlan::failures), "Times it was weakened.")
      .def_property_readonly("next_state", held_field(&PyPlan::next_state), "Element 1, the state the sequence predicts next (bool array).")
      .def("__repr__", held([](const PyPlan& p) {
        return "Plan(id=" + std::to_string(p.id) + ", steps_to_goal=" + std::to_string(p.steps_to_goal) +
               ", reaches_goal=" + (p.reaches_goal ? "True" : "False") + ", weight=" + fmt_double(p.weight) +
               ", length=" + std::to_string(p.length) + ", uses=" + std::to_string(p.uses) +
               ", successes=" + std::to_string(p.successes) + ", failures=" + std::to_string(p.failures) + ")";
      }));

  py::class_<PyChain, std::shared_ptr<PyChain>>(
      m, "Chain",
      "A chained plan (a snapshot taken by chains()): sequences joined end to start from\n"
      "the current state to a goal state. junctions are the last elements of every\n"
      "sequence but the final one: the sub-goals the route passes through.")
      .def_property_readonly("ids", held_field(&PyChain::ids), "Ids of the sequences, in order (list of int).")
      .def_property_readonly("hop_steps", held_field(&PyChain::hop_steps),
                             "Steps each sequence contributes: length - 1, and for the last the index of its goal element.")
      .def_property_readonly("steps_to_goal", held_field(&PyChain::steps_to_goal), "States until the goal: the sum of hop_steps.")
      .def_property_readonly("reliability", held_field(&PyChain::reliability), "Product over the sequences of weight / (weight + 1).")
      .def_property_readonly("junctions", held_field(&PyChain::junctions), "(hops - 1, n_bits) bool array: the sub-goals.")
      .def_property_readonly("next_state", held_field(&PyChain::next_state), "Element 1 of the first sequence (bool array).")
      .def_property_readonly("hops", held([](const PyChain& c) { return c.ids.size(); }), "Number of sequences.")
      .def("__repr__", held([](const PyChain& c) {
        std::string ids;
        for (std::size_t i = 0; i < c.ids.size(); ++i) ids += (i ? ", " : "") + std::to_string(c.ids[i]);
        return "Chain(ids=[" + ids + "], steps_to_goal=" + std::to_string(c.steps_to_goal) +
               ", reliability=" + fmt_double(c.reliability) + ", hops=" + std::to_string(c.ids.size()) + ")";
      }));

  using P = PyLibrary;
  py::class_<P, std::shared_ptr<P>> cls(
      m, "SequenceLibrary",
      "The sequence library of the S-Learning Engine: stored state sequences with weights.\n\n"
      "Sequences have 2..max_length states and get ids 0, 1, ... that are never reused.\n"
      "The rules are in docs/algorithm.md.");

  static const std::string init_doc =
      "An empty library. Raises ValueError naming a bad parameter.\n\n"
      "    n_bits: bits per state, 1..1024.\n" + learning_table().doc();
  std::apply(
      [&](auto&&... a) {
        cls.def(py::init(library_init(learning_table())), py::arg("n_bits"), a..., init_doc.c_str());
      },
      learning_table().args());
  cls.def_property_readonly("n_bits", held(&P::n_bits), "Bits per state.")
      .def_property_readonly("max_length", held([](const P& l) { return l.params().max_length; }),
                             "Longest sequence accepted, in states.")
      .def_property_readonly("params", held([](const P& l) { return learning_dict(l.params()); }),
                             "The learning parameters as a dict (keyword arguments of the constructor).")
      .def("add",
           held([](P& l, const py::handle& states) {
             return l.visit([&](const auto& v) -> std::uint64_t {
               constexpr std::size_t W = width_of_v<decltype(v)>;
               const auto s = states_from_python<W>(states, v.library->n_bits(), v.library->max_length());
               Locked lock(*v.mutex);
               return v.library->add(s).id;
             });
           }),
           py::arg("states"),
           "Stores a sequence (a list of 1-D 0/1 arrays or a 2-D array, oldest state first) and\n"
           "returns its id. An identical stored sequence is reinforced instead and its id returned.\n"
           "Raises ValueError for a bad state or a length outside 2..max_length.")
      .def("replay_windows",
           held([](P& l, const py::handle& states, const py::handle& first_view, const py::handle& rest_view,
                   std::int64_t max_window, std::int64_t threshold, const py::handle& episode_starts) {
             if (max_window < 2) throw py::value_error("max_window must be an int >= 2, got " + std::to_string(max_window));
             if (threshold < 1) throw py::value_error("threshold must be an int >= 1, got " + std::to_string(threshold));
             return l.visit([&](const auto& v) -> std::size_t {
               constexpr std::size_t W = width_of_v<decltype(v)>;
               const std::size_t n = v.library->n_bits();
               if (static_cast<std::size_t>(max_window) > v.library->max_length())
                 throw py::value_error("max_window " + std::to_string(max_window) + " exceeds the library's max_length " +
                                       std::to_string(v.library->max_length()));
               const auto stream = stream_from_python<W>(states, n);
               const auto first = to_bitset<W>(first_view, n, "first_view");
               const auto rest = to_bitset<W>(rest_view, n, "rest_view");
               std::vector<bool> starts;
               if (!episode_starts.is_none()) {
                 const auto flags = to_bools(episode_starts, stream.size(), "episode_starts");
                 starts.assign(flags.begin(), flags.end());
               }
               return released(v, [&](auto& lib) {
                 return becca::replay_windows<W>(stream, starts, first, rest, static_cast<std::size_t>(max_window),
                                                 static_cast<std::size_t>(threshold), lib);
               });
             });
           }),
           py::arg("states"), py::arg("first_view"), py::arg("rest_view"), py::arg("max_window") = 5,
           py::arg("threshold") = 2, py::arg("episode_starts") = py::none(),
           "Replays a stream of states (a 2-D array, oldest first) through the continual-recording rule over\n"
           "the view (first_view on a window's first element, rest_view on the others), as if it had been\n"
           "recorded over that view all along and no candidate were forgotten: every threshold-th sighting of a\n"
           "window of 2..max_window states is add()-ed (a stored window is reinforced). episode_starts (None or\n"
           "a 1-D bool array, one flag per state) marks where episodes begin: no window spans one. Returns the\n"
           "number of adds. The goal-group replay of docs/algorithm.md. Raises ValueError for a bad array or mask,\n"
           "max_window < 2 or above max_length, threshold < 1.")
      .def("remove_within",
           held([](P& l, const py::handle& first_view, const py::handle& rest_view) {
             return l.visit([&](const auto& v) -> std::size_t {
               constexpr std::size_t W = width_of_v<decltype(v)>;
               const std::size_t n = v.library->n_bits();
               const auto first = to_bitset<W>(first_view, n, "first_view");
               const auto rest = to_bitset<W>(rest_view, n, "rest_view");
               return released(v, [&](auto& lib) { return lib.remove_within(first, rest); });
             });
           }),
           py::arg("first_view"), py::arg("rest_view"),
           "Removes every sequence lying within a view (first element a subset of first_view, each later one a\n"
           "subset of rest_view: the windows recorded over that recording view) and returns how many. Raises\n"
           "ValueError for a bad mask.")
      .def("__len__", held([](const P& l) {
             return l.visit([](const auto& v) {
               Locked lock(*v.mutex);
               return v.library->size();
             });
           }),
           "Number of stored sequences.")
      .def("__contains__",
           held([](const P& l, const py::object& id) {
             if (!PyIndex_Check(id.ptr()) || py::isinstance<py::bool_>(id)) return false;
             const auto value = py::reinterpret_steal<py::int_>(PyNumber_Index(id.ptr()));
             if (!value) {
               PyErr_Clear();
               return false;
             }
             if (value < py::int_(0) || value > py::int_(UINT64_MAX)) return false;
             const auto key = value.cast<std::uint64_t>();
             return l.visit([&](const auto& v) {
               Locked lock(*v.mutex);
               return v.library->contains(key);
             });
           }),
           py::arg("id"), "Whether a sequence with this id is stored.")
      .def("ids", held([](const P& l) {
             std::vector<std::uint64_t> ids = l.visit([](const auto& v) {
               Locked lock(*v.mutex);
               return v.library->ids();
             });
             return ids_to_numpy(ids);
           }),
           "All ids, ascending (int64 array).")
      .def("sequence", held([](const P& l, std::int64_t id) {
             return l.visit([&](const auto& v) {
               std::vector<becca::State<width_of_v<decltype(v)>>> states;
               {
                 Locked lock(*v.mutex);
                 states = with_key_error([&] { return v.library->sequence(checked_id(id)); });
               }
               return states_to_numpy(states, v.library->n_bits());
             });
           }),
           py::arg("id"), "The states of a sequence as a (length, n_bits) bool array (a copy). KeyError if unknown.")
      .def("weight", held([](const P& l, std::int64_t id) {
             return l.visit([&](const auto& v) {
               Locked lock(*v.mutex);
               return with_key_error([&] { return v.library->info(checked_id(id)).weight; });
             });
           }),
           py::arg("id"), "The weight of a sequence. KeyError if unknown.")
      .def("info", held([](const P& l, std::int64_t id) {
             return l.visit([&](const auto& v) {
               Locked lock(*v.mutex);
               return with_key_error([&] { return v.library->info(checked_id(id)); });
             });
           }),
           py::arg("id"), "SequenceInfo (id, length, weight, uses, successes, failures). KeyError if unknown.")
      .def("matching", held([](const P& l, const py::handle& state) {
             return l.visit([&](const auto& v) {
               const auto s = to_bitset<width_of_v<decltype(v)>>(state, v.library->n_bits(), "state");
               return ids_to_numpy(released(v, [&](const auto& lib) { return lib.matching(s); }));
             });
           }),
           py::arg("state"), "Ids (int64 array, ascending) of the sequences whose first element is a subset of `state`.")
      .def("plans",
           held([](const P& l, const py::handle& state, const py::object& goal, bool include_failures) {
             const auto g = as_goal(goal);
             return l.visit([&](const auto& v) {
               return plans_to_python(compute_plans(v, state, *g, include_failures), v.library->n_bits());
             });
           }),
           py::arg("state"), py::arg("goal"), py::arg("include_failures") = false,
           "Plans from `state` toward `goal` (a Goal or its masks): the matching sequences with an\n"
           "element after the first that satisfies the goal, as a list of Plan in ascending id order.\n"
           "include_failures=True adds the matching sequences that do not reach the goal.")
      .def("plan_table",
           held([](const P& l, const py::handle& state, const py::object& goal, bool include_failures) {
             const auto g = as_goal(goal);
             return l.visit([&](const auto& v) { return plans_to_table(compute_plans(v, state, *g, include_failures)); });
           }),
           py::arg("state"), py::arg("goal"), py::arg("include_failures") = true,
           "The plans as a dict of numpy arrays (keys id, steps_to_goal, reaches_goal, weight, length,\n"
           "uses, successes, failures), one entry per plan in ascending id order. Note the default\n"
           "include_failures=True, unlike plans().");
  static const std::string chains_doc =
      std::string("Chained plans from `state` toward `goal` (docs/algorithm.md, \"Chained plans\").\n") + kChainsDoc +
      chain_table().doc();
  std::apply(
      [&](auto&&... a) {
        cls.def("chains",
                with_params<const std::shared_ptr<P>&, const py::handle&, const py::object&>(
                    chain_table(),
                    [](const std::shared_ptr<P>& l, const py::handle& state, const py::object& goal,
                       const becca::ChainLimits& limits) {
                      const auto g = as_goal(goal);
                      return l->visit([&](const auto& v) {
                        constexpr std::size_t W = width_of_v<decltype(v)>;
                        const auto& gw = g->get<W>(v.library->n_bits());
                        const auto s = to_bitset<W>(state, v.library->n_bits(), "state");
                        return chains_to_python(released(v, [&](const auto& lib) { return lib.chains(s, gw, limits); }),
                                                v.library->n_bits());
                      });
                    }),
                py::arg("state"), py::arg("goal"), py::kw_only(), a..., chains_doc.c_str());
      },
      chain_table().args());
  cls.def("reinforce", held([](P& l, std::int64_t id) {
            l.visit([&](const auto& v) {
              Locked lock(*v.mutex);
              with_key_error([&] { v.library->reinforce(checked_id(id)); });
            });
          }),
          py::arg("id"), "weight += reinforce_amount, successes += 1. KeyError if unknown.")
      .def("weaken", held([](P& l, std::int64_t id) {
             return l.visit([&](const auto& v) {
               Locked lock(*v.mutex);
               return with_key_error([&] { return v.library->weaken(checked_id(id)); });
             });
           }),
           py::arg("id"),
           "weight *= weaken_factor, failures += 1; removes the sequence if its weight falls below\n"
           "drop_threshold. Returns whether it is still stored. KeyError if unknown.")
      .def("remove", held([](P& l, std::int64_t id) {
             l.visit([&](const auto& v) {
               Locked lock(*v.mutex);
               with_key_error([&] { v.library->remove(checked_id(id)); });
             });
           }),
           py::arg("id"), "Removes a sequence. KeyError if unknown.")
      .def("clear", held([](P& l) {
             l.visit([](const auto& v) {
               Locked lock(*v.mutex);
               v.library->clear();
             });
           }),
           "Removes every sequence (ids are still never reused).")
      .def("__repr__", held([](const P& l) {
        const std::size_t size = l.visit([](const auto& v) {
          Locked lock(*v.mutex);
          return v.library->size();
        });
        return "SequenceLibrary(n_bits=" + std::to_string(l.n_bits()) + ", " + learning_repr(l.params()) +
               ", size=" + std::to_string(size) + ")";
      }));
}

// Python binding of the S-Learning Engine. Saving, loading and pickling are in
// bind_persistence.cpp; the Plan and Chain snapshots in bind_library.cpp.
//
// Every method is one lambda over the engine's ByWidth slot (library.hpp). Calls that can
// take long (plans, plan_table, chains) release the GIL; the others lock with Locked.
#include <cmath>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <bitset>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "becca/core/engine_setup.hpp"
#include "common.hpp"
#include "goal.hpp"
#include "library.hpp"
#include "params.hpp"
#include "plans.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;
using namespace becca_bindings;

namespace becca_bindings {
std::uint64_t checked_id(std::int64_t id);  // bind_library.cpp
std::string learning_repr(const becca::LearningParams& p);
py::dict learning_dict(const becca::LearningParams& p);
}  // namespace becca_bindings

namespace {

template <std::size_t W, class F>
auto released(const EngineSlot<W>& s, F&& f) {
  py::gil_scoped_release release;
  std::lock_guard<std::mutex> lock(s.mutex());
  return f(s.engine());
}

template <std::size_t W>
std::vector<becca::Plan<W>> compute_plans(const EngineSlot<W>& s, const PyGoal& goal, bool include_failures) {
  const auto& g = goal.get<W>(s.engine().n_bits());
  // std::logic_error before any observe -> RuntimeError
  return released(s, [&](const auto& e) { return e.plans(g, include_failures); });
}

void follow(const PyEngine& engine, std::uint64_t id, std::int64_t steps_to_goal) {
  if (steps_to_goal < 1)
    throw py::value_error("steps_to_goal must be >= 1 (the index of the goal element), got " +
                          std::to_string(steps_to_goal));
  engine.visit([&](const auto& s) {
    Locked lock(s.mutex());
    try {
      s.engine().follow(id, static_cast<std::size_t>(steps_to_goal));
    } catch (const std::out_of_range& e) {
      throw py::key_error(e.what());
    }
  });
}

// The engine and its recording view: becca::make_engine (engine_setup.hpp) checks the options.
// A mask is converted only where make_engine would read it (given, with record on and, for
// record_first_view, with record_view); elsewhere an empty one marks it as given, so the
// options' rules are reported before a mask's conversion error, as make_engine orders them.
std::shared_ptr<PyEngine> make_engine(std::int64_t n_bits, const becca::LearningParams& p,
                                      const becca::RecordingParams& r, const py::object& record_view,
                                      const py::object& record_first_view) {
  const std::size_t bits = checked_n_bits(n_bits);
  return at_width(bits, [&](auto width) {
    constexpr std::size_t W = decltype(width)::value;
    using Mask = std::optional<becca::State<W>>;
    const bool read = !record_view.is_none() && r.enabled;
    const auto mask = [&](const py::object& m, const char* what) {
      if (m.is_none()) return Mask{};
      return read ? Mask(to_bitset<W>(m, bits, what)) : Mask(becca::State<W>{});
    };
    const Mask rest = mask(record_view, "record_view");
    const Mask first = mask(record_first_view, "record_first_view");
    return wrap_engine(becca::make_engine<W>(p, bits, r, rest, first));
  });
}

// Engine(n_bits, <LearningParams fields>, <RecordingParams fields>, record_view, record_first_view).
template <class... LM, class... RM>
auto engine_init(const Table<becca::LearningParams, LM...>& lt, const Table<becca::RecordingParams, RM...>& rt) {
  return [lt, rt](std::int64_t n_bits, py_type<LM>... l, py_type<RM>... r, const py::object& record_view,
                  const py::object& record_first_view) {
    // n_bits first, as the library checks it, then the parameters in order.
    checked_n_bits(n_bits);
    const becca::LearningParams p = lt.make(l...);
    const becca::RecordingParams q = rt.make(r...);
    return make_engine(n_bits, p, q, record_view, record_first_view);
  };
}

}  // namespace

void bind_engine(py::module_& m) {
  using P = PyEngine;
  py::class_<P, std::shared_ptr<P>> cls(
      m, "Engine",
      "The S-Learning Engine: watches one state per observe(), stores the sequences that reach\n"
      "the goal and learns from the plans the Planner follows (docs/algorithm.md).");

  static const std::string init_doc =
      "An engine with an empty library. Raises ValueError naming a bad parameter.\n\n"
      "    n_bits: bits per state, 1..1024.\n" +
      learning_table().doc() + recording_table().doc() +
      "    record_view: None (default: windows of whole states) or a bool mask of n_bits: recorded\n"
      "        windows keep only these bits of each observed state (counted and stored as such).\n"
      "        Needs record=True (ValueError otherwise).\n"
      "    record_first_view: mask for a window's first element (default: record_view); it needs\n"
      "        a bit set, and record_view. Dropping the command bits there lets a window start\n"
      "        after any command.\n";
  std::apply(
      [&](auto&&... a) {
        cls.def(py::init(engine_init(learning_table(), recording_table())), py::arg("n_bits"), a...,
                py::arg("record_view") = py::none(), py::arg("record_first_view") = py::none(), init_doc.c_str());
      },
      std::tuple_cat(learning_table().args(), recording_table().args()));

  cls.def_property_readonly("n_bits", held(&P::n_bits), "Bits per state.")
      .def_property_readonly(
          "max_length", held([](const P& e) { return e.visit([](const auto& s) { return s.engine().params().max_length; }); }),
          "Longest sequence stored, and the number of states of history kept.")
      .def_property_readonly(
          "params", held([](const P& e) { return learning_dict(e.visit([](const auto& s) { return s.engine().params(); })); }),
          "The learning parameters as a dict.")
      .def("observe",
           held([](P& e, const py::handle& state, const py::handle& goal_obj) {
             // Convert and check everything before touching the engine, so a bad argument changes nothing.
             std::shared_ptr<PyGoal> goal;
             if (!goal_obj.is_none()) goal = as_goal(goal_obj);
             return e.visit([&](const auto& s) {
               constexpr std::size_t W = width_of_v<decltype(s)>;
               const becca::Goal<W>* g = goal ? &goal->get<W>(s.engine().n_bits()) : nullptr;
               const auto st = to_bitset<W>(state, s.engine().n_bits(), "state");
               Locked lock(s.mutex());
               const becca::Event event = g ? s.engine().observe(st, *g) : s.engine().observe(st);
               return std::string(becca::event_name(event));
             });
           }),
           py::arg("state"), py::arg("goal"),
           "Takes in the newest state and the current goal (a Goal, its masks, or None for no goal)\n"
           "and applies the learning rules. Returns the event: 'none', 'stored', 'following',\n"
           "'success' or 'failure'. A bad argument raises ValueError and changes nothing.")
      .def("observe_with_hazard",
           held([](P& e, const py::handle& state, const py::handle& goal_obj, const py::handle& hazard_obj,
                   const py::handle& first_view) {
             std::shared_ptr<PyGoal> goal;
             if (!goal_obj.is_none()) goal = as_goal(goal_obj);
             if (hazard_obj.is_none()) throw py::value_error("hazard: expected a Goal or its masks, got None");
             const std::shared_ptr<PyGoal> hazard = as_goal(hazard_obj);
             return e.visit([&](const auto& s) {
               constexpr std::size_t W = width_of_v<decltype(s)>;
               const std::size_t n_bits = s.engine().n_bits();
               const becca::Goal<W>* g = goal ? &goal->get<W>(n_bits) : nullptr;
               const becca::Hazard<W> h{hazard->get<W>(n_bits), to_bitset<W>(first_view, n_bits, "first_view")};
               const auto st = to_bitset<W>(state, n_bits, "state");
               Locked lock(s.mutex());
               return std::string(becca::event_name(s.engine().observe(st, g, h)));
             });
           }),
           py::arg("state"), py::arg("goal"), py::arg("hazard"), py::arg("first_view"),
           "observe() with a hazard (beyond the paper; docs/algorithm.md, \"Hazards\"): `hazard` is a Goal\n"
           "(or its masks) naming the states to avoid, `goal` a Goal or None, `first_view` a bool mask\n"
           "of n_bits (the bits a hazard tail's first element keeps). A state satisfying the goal is\n"
           "judged as by observe(); one satisfying the hazard fails the followed plan at once (event\n"
           "'failure') or, with no plan, gives the event 'hazard'; either way every tail of the\n"
           "history is stored with its first element reduced to first_view.")
      .def("hazard_danger",
           held([](const P& e, const py::object& hazard_obj, const py::handle& command_mask,
                   const py::handle& discount_power) {
             const auto hazard = as_goal(hazard_obj);
             const auto powers = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(discount_power);
             if (!powers || powers.ndim() != 1) throw py::value_error("discount_power: expected a 1-D array of floats");
             const std::vector<double> table(powers.data(), powers.data() + powers.size());
             return e.visit([&](const auto& s) -> py::list {
               constexpr std::size_t W = width_of_v<decltype(s)>;
               const std::size_t n_bits = s.engine().n_bits();
               const auto mask = to_bitset<W>(command_mask, n_bits, "command_mask");
               const auto& hw = hazard->get<W>(n_bits);
               const becca::HazardDanger<W> d =
                   released(s, [&](const auto& en) { return en.hazard_danger(hw, mask, table); });
               py::list out;
               for (std::size_t i = 0; i < d.commands.size(); ++i)
                 out.append(py::make_tuple(to_numpy<W>(d.commands[i], n_bits), d.danger[i]));
               return out;
             });
           }),
           py::arg("hazard"), py::arg("command_mask"), py::arg("discount_power"),
           "The known danger of each command from the last observed state: a list of (command,\n"
           "danger), commands in the order first met; danger = the sum, in ascending id order, of\n"
           "weight * discount_power[k] over the matching sequences that reach the hazard in k steps\n"
           "and whose element 1 holds that command (under command_mask).")
      .def("plans",
           held([](const P& e, const py::object& goal, bool include_failures) {
             const auto g = as_goal(goal);
             return e.visit([&](const auto& s) {
               return plans_to_python(compute_plans(s, *g, include_failures), s.engine().n_bits());
             });
           }),
           py::arg("goal"), py::arg("include_failures") = false,
           "The library's plans from the last observed state (see SequenceLibrary.plans).\n"
           "RuntimeError if nothing has been observed since construction or reset_history().")
      .def("plan_table",
           held([](const P& e, const py::object& goal, bool include_failures) {
             const auto g = as_goal(goal);
             return e.visit([&](const auto& s) { return plans_to_table(compute_plans(s, *g, include_failures)); });
           }),
           py::arg("goal"), py::arg("include_failures") = true,
           "The plans from the last observed state as a dict of arrays (see SequenceLibrary.plan_table).")
      .def("plan_choice",
           held([](const P& e, const py::object& goal, const py::handle& command_mask, const py::handle& discount_power,
                   double failure_weight, const py::object& max_steps, bool counts) {
             const auto g = as_goal(goal);
             becca::PlanWeighing weighing;
             weighing.failure_weight = failure_weight;
             weighing.counts = counts;
             const auto powers = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(discount_power);
             if (!powers || powers.ndim() != 1)
               throw py::value_error("discount_power: expected a 1-D array of floats");
             weighing.discount_power.assign(powers.data(), powers.data() + powers.size());
             // A NaN or infinite value would make every score NaN and the choice meaningless.
             if (!(failure_weight >= 0.0) || std::isinf(failure_weight))
               throw py::value_error("failure_weight: expected a finite number >= 0, got " + std::to_string(failure_weight));
             for (const double power : weighing.discount_power)
               if (!std::isfinite(power)) throw py::value_error("discount_power: expected finite values, got " + std::to_string(power));
             if (!max_steps.is_none()) {
               PyObject* index = PyNumber_Index(max_steps.ptr());
               if (!index) {
                 PyErr_Clear();
                 throw py::type_error("max_steps: expected an int or None, got " +
                                      py::repr(max_steps).cast<std::string>());
               }
               const long long bound = PyLong_AsLongLong(index);
               Py_DECREF(index);
               if (bound == -1 && PyErr_Occurred()) {
                 PyErr_Clear();
                 throw py::value_error("max_steps: out of range");
               }
               if (bound < 0) throw py::value_error("max_steps must be >= 0 or None, got " + std::to_string(bound));
               weighing.max_steps = static_cast<std::size_t>(bound);
             }
             return e.visit([&](const auto& s) -> py::tuple {
               constexpr std::size_t W = width_of_v<decltype(s)>;
               const std::size_t n_bits = s.engine().n_bits();
               const auto& gw = g->get<W>(n_bits);
               const auto mask = to_bitset<W>(command_mask, n_bits, "command_mask");
               // std::logic_error before any observe -> RuntimeError, std::invalid_argument -> ValueError
               const becca::PlanChoice<W> c =
                   released(s, [&](const auto& en) { return en.plan_choice(gw, mask, weighing); });
               py::object chosen = py::none();
               if (c.chosen)
                 chosen = py::make_tuple(to_numpy<W>(c.command, n_bits), static_cast<std::int64_t>(c.id),
                                         static_cast<std::int64_t>(c.steps_to_goal), c.score, c.value);
               py::object reaching = py::none();
               if (c.counted) reaching = py::int_(static_cast<std::int64_t>(c.reaching));
               return py::make_tuple(static_cast<std::int64_t>(c.matches), std::move(reaching), std::move(chosen));
             });
           }),
           py::arg("goal"), py::arg("command_mask"), py::arg("discount_power"), py::arg("failure_weight") = 1.0,
           py::arg("max_steps") = py::none(), py::arg("counts") = true,
           "The Planner's choice among the plans from the last observed state, in one C++ pass\n"
           "(bit-identical with Planner.plan_values + its NumPy grouping; docs/agent.md):\n"
           "every matching sequence is valued (weight * discount_power[steps_to_goal] if it\n"
           "reaches the goal, -failure_weight * weight if not) and each command (element 1 &\n"
           "command_mask) scores the sum of its sequences' values, in ascending id order. The\n"
           "command chosen is the highest-scoring one that an eligible plan (reaching the goal,\n"
           "steps_to_goal < max_steps; None = no bound) starts with, the first met on ties; its\n"
           "plan is its most valuable eligible one (ties: lowest id).\n"
           "Returns (matches, reaching, chosen): the numbers of matching sequences and of those\n"
           "reaching the goal, and None when no plan is eligible, else (command, id,\n"
           "steps_to_goal, score, value) with command a bool array of n_bits.\n"
           "counts=False (with max_steps): the caller wants only the choice; the matches are\n"
           "first searched for an eligible plan and, when there is none, nothing is weighed and\n"
           "reaching is returned as None (matches is still counted). The choice is the same.\n"
           "ValueError for a bad argument (failure_weight not finite and >= 0, discount_power not\n"
           "finite) or a discount_power too short for a steps_to_goal;\n"
           "RuntimeError if nothing has been observed since construction or reset_history().");
  static const std::string chains_doc =
      std::string("Chained plans from the last observed state (see SequenceLibrary.chains).\n"
                  "RuntimeError if nothing has been observed since construction or reset_history().\n") +
      kChainsDoc + chain_table().doc();
  std::apply(
      [&](auto&&... a) {
        cls.def("chains",
                with_params<const std::shared_ptr<P>&, const py::object&>(
                    chain_table(),
                    [](const std::shared_ptr<P>& e, const py::object& goal, const becca::ChainLimits& limits) {
                      const auto g = as_goal(goal);
                      return e->visit([&](const auto& s) {
                        constexpr std::size_t W = width_of_v<decltype(s)>;
                        const auto& gw = g->get<W>(s.engine().n_bits());
                        // std::logic_error before any observe -> RuntimeError
                        return chains_to_python(released(s, [&](const auto& en) { return en.chains(gw, limits); }),
                                                s.engine().n_bits());
                      });
                    }),
                py::arg("goal"), py::kw_only(), a..., chains_doc.c_str());
      },
      chain_table().args());

  static const auto recording_fields = recording_table().fields();
  cls.def_property_readonly(
         "recording",
         held([](const P& e) {
           return fields_dict(recording_fields, e.visit([](const auto& s) { return s.engine().recording_params(); }));
         }),
         "The recording parameters as a dict (record, recurrence_threshold,\n"
         "candidate_capacity, forget_after, max_window).")
      .def_property_readonly("recorded", held([](const P& e) {
                               return e.visit([](const auto& s) {
                                 Locked lock(s.mutex());
                                 return s.engine().recorded();
                               });
                             }),
                             "New sequences added to the library by continual recording (duplicates that\n"
                             "reinforced a stored sequence are not counted).")
      .def_property_readonly("recording_view", held([](const P& e) {
                               return e.visit([](const auto& s) -> py::object {
                                 constexpr std::size_t W = width_of_v<decltype(s)>;
                                 Locked lock(s.mutex());
                                 const becca::RecordingView<W>* view = s.engine().recording_view();
                                 if (view == nullptr) return py::none();
                                 py::dict d;
                                 d["first"] = to_numpy<W>(view->first, s.engine().n_bits());
                                 d["rest"] = to_numpy<W>(view->rest, s.engine().n_bits());
                                 return d;
                               });
                             }),
                             "None (windows of whole states), or a dict with the bool masks 'first' (a\n"
                             "recorded window's first element) and 'rest' (its other elements).")
      .def("set_recording_view",
           held([](P& e, const py::object& record_view, const py::object& record_first_view) {
             e.visit([&](const auto& s) {
               constexpr std::size_t W = width_of_v<decltype(s)>;
               // The masks are read from Python objects before the lock is taken.
               const std::size_t bits = s.engine().n_bits();
               const auto rest = to_bitset<W>(record_view, bits, "record_view");
               const auto first = record_first_view.is_none()
                                      ? std::nullopt
                                      : std::optional<becca::State<W>>(to_bitset<W>(record_first_view, bits, "record_first_view"));
               Locked lock(s.mutex());
               becca::set_recording_view(s.engine(), rest, first);
             });
           }),
           py::arg("record_view"), py::arg("record_first_view") = py::none(),
           "Records windows over a view from now on (as the constructor's record_view and\n"
           "record_first_view; the first element's mask defaults to record_view). Clears the\n"
           "candidate table, whose counts were of the old view; the library is kept. ValueError if\n"
           "recording is off, a mask has a bit at or above n_bits, or the first mask has no bit set.")
      .def("clear_recording_view", held([](P& e) {
             e.visit([](const auto& s) {
               Locked lock(s.mutex());
               s.engine().clear_recording_view();
             });
           }),
           "Records windows of whole states from now on; clears the candidate table.")
      .def_property_readonly("candidate_count", held([](const P& e) {
                               return e.visit([](const auto& s) {
                                 Locked lock(s.mutex());
                                 return s.engine().recorder().candidate_count();
                               });
                             }),
                             "Windows currently tracked by continual recording (<= candidate_capacity).")
      .def("follow",
           held([](P& e, const std::shared_ptr<PyPlan>& plan) { follow(e, checked_id(plan->id), plan->steps_to_goal); }),
           py::arg("plan"),
           "Starts following `plan` (a Plan from plans()), expecting the goal within\n"
           "plan.steps_to_goal more states. Replaces any plan being followed, which is then neither\n"
           "reinforced nor weakened. KeyError if the sequence is gone; ValueError if its first\n"
           "element is not a subset of the current state; RuntimeError if nothing was observed.")
      .def("follow",
           held([](P& e, std::int64_t plan_id, std::int64_t steps_to_goal) {
             follow(e, checked_id(plan_id), steps_to_goal);
           }),
           py::arg("plan_id"), py::arg("steps_to_goal"),
           "Starts following sequence `plan_id`, expecting the goal within `steps_to_goal`\n"
           "(1..length-1) more states. Errors as for follow(plan); ValueError for bad steps_to_goal.")
      .def("cancel", held([](P& e) {
             e.visit([](const auto& s) {
               Locked lock(s.mutex());
               s.engine().cancel();
             });
           }),
           "Stops following the current plan, if any, without judging it.")
      .def_property_readonly("following", held([](const P& e) {
                               return e.visit([](const auto& s) -> py::object {
                                 Locked lock(s.mutex());
                                 const auto id = s.engine().following();
                                 if (!id) return py::none();
                                 return py::int_(*id);
                               });
                             }),
                             "Id of the plan being followed, or None.")
      .def_property_readonly("last_judgement", held([](const P& e) {
                               return e.visit([](const auto& s) -> py::object {
                                 Locked lock(s.mutex());
                                 const auto& j = s.engine().last_judgement();
                                 if (!j) return py::none();
                                 return py::make_tuple(py::int_(j->plan_id), py::bool_(j->success));
                               });
                             }),
                             "The plan the last observe() judged, as (plan id, succeeded), or None (it judged\n"
                             "none; also after reset_history and in an engine loaded from bytes).")
      .def_property_readonly("steps_followed", held([](const P& e) {
                               return e.visit([](const auto& s) {
                                 Locked lock(s.mutex());
                                 return s.engine().steps_followed();
                               });
                             }),
                             "States observed since follow() (0 when no plan is followed).")
      .def("history", held([](const P& e) {
             return e.visit([](const auto& s) {
               std::vector<becca::State<width_of_v<decltype(s)>>> states;
               {
                 Locked lock(s.mutex());
                 states.assign(s.engine().history().begin(), s.engine().history().end());
               }
               return states_to_numpy(states, s.engine().n_bits());
             });
           }),
           "The last max_length observed states, oldest first, as an (h, n_bits) bool array.")
      .def("reset_history", held([](P& e) {
             e.visit([](const auto& s) {
               Locked lock(s.mutex());
               s.engine().reset_history();
             });
           }),
           "Forgets the history and the plan being followed (e.g. between episodes); keeps the library.")
      .def_property_readonly("library", held([](P& e) {
                               return e.visit([](const auto& s) {
                                 constexpr std::size_t W = width_of_v<decltype(s)>;
                                 LibraryView<W> view{s.owner, &s.engine().library(), &s.mutex()};
                                 return std::make_shared<PyLibrary>(PyLibrary{std::move(view)});
                               });
                             }),
                             "The engine's SequenceLibrary: a live view (changes through it change the engine)\n"
                             "that keeps the engine's data alive.")
      .def("__repr__", held([](P& e) {
        return e.visit([](const auto& s) {
          std::size_t size = 0;
          py::object following = py::none();
          {
            Locked lock(s.mutex());
            size = s.engine().library().size();
            if (const auto id = s.engine().following()) following = py::int_(*id);
          }
          return "Engine(n_bits=" + std::to_string(s.engine().n_bits()) + ", " + learning_repr(s.engine().params()) +
                 ", library_size=" + std::to_string(size) + ", following=" + py::repr(following).cast<std::string>() +
                 ")";
        });
      }));
}

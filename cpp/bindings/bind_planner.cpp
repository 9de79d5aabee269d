// _core.Planner: becca::agent::Planner (planner.hpp) for Python, the engine of bc.Planner
// (python/becca_cpp/planner.py). The binding translates only: the engine, goal, state and
// action set to their C++ forms, the random generator to a RandomSource, and the C++ Decision
// to bc.Planner's Decision (the NamedTuple class given at construction).
//
// The random generator: a numpy Generator is drawn from through its bit generator's C
// interface (the "BitGenerator" capsule, numpy/random/bitgen.h: next_double is what
// Generator.random() returns; drawn under bit_generator.lock, as numpy draws), so the C++ Planner draws from the Agent's own numpy generator
// and `agent.rng` stays numpy's. A _core.PCG64Random is drawn from directly; any other object
// with random() is called back.
//
// Locks and the GIL: the Planner's own mutex, then the engine's, both taken with Locked (never
// waiting with the GIL held). The C++ choose runs with the GIL released (a long chain search
// does not stall other Python threads); a random draw takes the GIL back for its moment, as the
// numpy generator (or a Python random()) is Python's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "becca/agent/planner.hpp"
#include "becca/agent/random.hpp"
#include "common.hpp"
#include "goal.hpp"
#include "library.hpp"
#include "planner_state.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;
using namespace becca_bindings;
namespace ba = becca::agent;

namespace {

// numpy's bitgen_t (numpy/random/bitgen.h), the layout its "BitGenerator" capsule points to.
struct NumpyBitGen {
  void* state;
  std::uint64_t (*next_uint64)(void*);
  std::uint32_t (*next_uint32)(void*);
  double (*next_double)(void*);
  std::uint64_t (*next_raw)(void*);
};

// A numpy generator's bit generator and its lock (numpy's Generator methods hold
// bit_generator.lock while they draw; so does this, so a draw never interleaves with another
// thread's bulk draw from the same generator, which numpy makes with the GIL released).
struct NumpySource {
  NumpyBitGen* bitgen = nullptr;
  py::object lock;
};

// Both draws are made from choose, which runs with the GIL released: they take it back.
double draw_numpy(void* self) {
  py::gil_scoped_acquire gil;
  auto* source = static_cast<NumpySource*>(self);
  source->lock.attr("acquire")();
  const double value = source->bitgen->next_double(source->bitgen->state);
  source->lock.attr("release")();
  return value;
}

double draw_python(void* self) {
  py::gil_scoped_acquire gil;
  py::handle rng(static_cast<PyObject*>(self));
  return rng.attr("random")().cast<double>();
}

// A _core.PCG64Random is C++'s, but Python threads may draw from it too: under the GIL.
double draw_pcg64(void* self) {
  py::gil_scoped_acquire gil;
  return static_cast<ba::PCG64*>(self)->random();
}

// One width's Planner, with the read-only numpy rows of the commands it has returned.
template <std::size_t W>
struct PlannerSlot {
  ba::Planner<W> planner;
  std::unordered_map<becca::State<W>, py::object> rows;
  std::vector<becca::State<W>> commands;
  explicit PlannerSlot(const ba::PlannerConfig& config) : planner(config) {}
};

struct PyPlanner {
  ba::PlannerConfig config;
  py::object decision_type;  // bc.planner.Decision
  ByWidth<PlannerSlot> slot{std::in_place_type<PlannerSlot<64>>, ba::PlannerConfig{}};
  std::size_t n_bits = 0;    // of the engine last bound (0: none yet)
  py::object engine_obj;     // identity of the last engine and action set (bc.Planner rebinds on
  py::object commands_obj;   // either changing, as the Python Planner did)
  py::object subgoal_obj = py::none();  // the current sub-goal as a bc.Goal (same object while it lasts)
  py::object rng_obj;        // the last generator and its bit generator's capsule
  py::object rng_capsule;
  NumpySource numpy_source;
  std::mutex mutex;

  PyPlanner(const ba::PlannerConfig& c, py::object decision) : config(c), decision_type(std::move(decision)) {
    config.validate();
    slot.emplace<PlannerSlot<64>>(config);
  }

  template <class F>
  decltype(auto) visit(F&& f) {
    return std::visit(std::forward<F>(f), slot);
  }

  // Move to width W (a new engine's, or a saved sub-goal's), keeping the state; a sub-goal of
  // the old width cannot carry over.
  template <std::size_t W>
  PlannerSlot<W>& at() {
    if (auto* s = std::get_if<PlannerSlot<W>>(&slot)) return *s;
    const ba::PlannerState state = visit([](auto& s) { return s.planner.state(); });
    const ba::ExplorationSchedule schedule = visit([](auto& s) { return s.planner.config().exploration; });
    auto& fresh = slot.emplace<PlannerSlot<W>>(config);
    fresh.planner.set_exploration(schedule);
    fresh.planner.set_state(state, std::nullopt);
    subgoal_obj = py::none();
    engine_obj = py::object();
    commands_obj = py::object();
    return fresh;
  }

  ba::RandomSource random_source(const py::object& rng) {
    if (py::isinstance<ba::PCG64>(rng)) {
      rng_obj = py::object();
      return ba::RandomSource(rng.cast<std::shared_ptr<ba::PCG64>>().get(), draw_pcg64);
    }
    if (!rng_obj || rng_obj.ptr() != rng.ptr()) {
      numpy_source = NumpySource{};
      rng_capsule = py::object();
      rng_obj = rng;
      if (py::hasattr(rng, "bit_generator")) {
        py::object bit_generator = rng.attr("bit_generator");
        py::object capsule = bit_generator.attr("capsule");
        if (PyCapsule_IsValid(capsule.ptr(), "BitGenerator") && py::hasattr(bit_generator, "lock")) {
          numpy_source.bitgen = static_cast<NumpyBitGen*>(PyCapsule_GetPointer(capsule.ptr(), "BitGenerator"));
          numpy_source.lock = bit_generator.attr("lock");
          rng_capsule = capsule;
        }
      }
    }
    if (numpy_source.bitgen != nullptr) return ba::RandomSource(&numpy_source, draw_numpy);
    if (!py::hasattr(rng, "random")) throw py::type_error("rng: expected a numpy Generator or an object with random()");
    return ba::RandomSource(rng.ptr(), draw_python);
  }
};

template <std::size_t W>
py::object row_object(PlannerSlot<W>& s, const becca::State<W>& command, std::size_t n_bits) {
  auto it = s.rows.find(command);
  if (it != s.rows.end()) return it->second;
  py::array_t<bool> row = to_numpy<W>(command, n_bits);
  row.attr("setflags")(py::arg("write") = false);
  if (s.rows.size() >= 4096) s.rows.clear();
  return s.rows.emplace(command, std::move(row)).first->second;
}

template <std::size_t W>
py::object make_goal_object(const becca::Goal<W>& goal, std::size_t n_bits) {
  return py::cast(std::make_shared<PyGoal>(states_to_numpy<W>(goal.masks(), n_bits)));
}

py::object choose(PyPlanner& p, const py::object& engine_obj, const py::handle& state, const py::object& goal_obj,
                  const py::object& commands, const py::object& rng, const py::object& hazard_obj = py::object()) {
  Locked planner_lock(p.mutex);
  if (!py::isinstance<PyEngine>(engine_obj)) throw py::type_error("engine: expected a bc.Engine");
  const auto engine = engine_obj.cast<std::shared_ptr<PyEngine>>();
  const bool with_hazard = static_cast<bool>(hazard_obj) && !hazard_obj.is_none();
  if (static_cast<bool>(hazard_obj) && goal_obj.is_none() && !with_hazard)
    throw py::value_error("choose_with_hazard: needs a goal, a hazard or both");
  const std::shared_ptr<PyGoal> goal = goal_obj.is_none() && static_cast<bool>(hazard_obj) ? nullptr : as_goal(goal_obj);
  const std::shared_ptr<PyGoal> hazard = with_hazard ? as_goal(hazard_obj) : nullptr;
  return engine->visit([&](const auto& es) -> py::object {
    constexpr std::size_t W = width_of_v<decltype(es)>;
    const std::size_t n_bits = es.engine().n_bits();
    PlannerSlot<W>& s = p.template at<W>();
    const becca::Goal<W>* g = goal ? &goal->template get<W>(n_bits) : nullptr;
    const becca::Goal<W>* h = hazard ? &hazard->template get<W>(n_bits) : nullptr;
    const becca::State<W> st = to_bitset<W>(state, n_bits, "state");
    bool rebind = !p.engine_obj || p.engine_obj.ptr() != engine_obj.ptr() || !p.commands_obj ||
                  p.commands_obj.ptr() != commands.ptr() || p.n_bits != n_bits;
    if (rebind) {
      auto array = py::array::ensure(commands);
      if (!array || array.ndim() != 2 || array.shape(0) < 1)
        throw py::value_error("commands: expected a 2-D (n_commands >= 1, n_bits) array");
      std::vector<becca::State<W>> rows;
      for (py::ssize_t i = 0; i < array.shape(0); ++i)
        rows.push_back(to_bitset<W>(array[py::int_(i)], n_bits, "commands row"));
      s.commands = std::move(rows);
    }
    ba::RandomSource source = p.random_source(rng);
    Locked engine_lock(es.mutex());
    if (rebind) {
      s.planner.bind(es.engine(), s.commands);
      p.engine_obj = engine_obj;
      p.commands_obj = commands;
      p.n_bits = n_bits;
    }
    std::optional<ba::Decision<W>> decided;
    {
      // Everything choose reads is C++'s (the planner and the engine under their mutexes, the
      // goal held by `goal`); only a draw needs Python, and takes the GIL back for it.
      py::gil_scoped_release release;
      decided = h == nullptr ? s.planner.choose(es.engine(), st, *g, s.commands, source)
                             : s.planner.choose(es.engine(), st, g, h, s.commands, source);
    }
    const ba::Decision<W>& d = *decided;
    if (!s.planner.subgoal())
      p.subgoal_obj = py::none();
    else if (d.kind == ba::DecisionKind::follow_chain || p.subgoal_obj.is_none())
      p.subgoal_obj = make_goal_object<W>(*s.planner.subgoal(), n_bits);
    py::object subgoal = d.subgoal ? p.subgoal_obj : py::object(py::none());
    py::tuple fields = py::make_tuple(row_object<W>(s, d.command, n_bits), py::str(ba::decision_name(d.kind)),
                                      optional_int(d.plan),
                                      d.steps_to_goal ? py::object(py::int_(*d.steps_to_goal)) : py::object(py::none()),
                                      subgoal, d.chain.empty() ? py::tuple() : ids_tuple(d.chain), py::bool_(d.cancel));
    // tuple.__new__(Decision, fields): the NamedTuple without its Python-level __new__.
    py::tuple args = py::make_tuple(fields);
    auto* type = reinterpret_cast<PyTypeObject*>(p.decision_type.ptr());
    PyObject* made = PyTuple_Type.tp_new(type, args.ptr(), nullptr);
    if (made == nullptr) throw py::error_already_set();
    return py::reinterpret_steal<py::object>(made);
  });
}

py::dict get_state(PyPlanner& p) {
  Locked lock(p.mutex);
  return p.visit([&](auto& s) {
    return planner_state_dict(s.planner.state(),
                              p.subgoal_obj.is_none() ? py::object(py::none()) : p.subgoal_obj.attr("masks"));
  });
}

void set_state(PyPlanner& p, std::uint64_t steps, const std::optional<std::string>& last_decision,
               const std::optional<std::uint64_t>& last_plan_id, const py::object& subgoal,
               const std::vector<std::uint64_t>& chain_rest, std::uint64_t chain_final_steps,
               std::uint64_t chains_started, std::uint64_t junctions_reached, std::uint64_t follow_steps,
               std::uint64_t replans, std::uint64_t empty_searches, std::uint64_t skip_searches,
               std::uint64_t next_search) {
  Locked lock(p.mutex);
  const ba::PlannerState st =
      planner_state_of(steps, last_decision, last_plan_id, chain_rest, chain_final_steps, chains_started,
                       junctions_reached, follow_steps, replans, empty_searches, skip_searches, next_search);
  if (subgoal.is_none()) {
    p.visit([&](auto& s) { s.planner.set_state(st, std::nullopt); });
    p.subgoal_obj = py::none();
    return;
  }
  const auto goal = as_goal(subgoal);
  at_width(goal->n_bits(), [&](auto width) {
    constexpr std::size_t W = decltype(width)::value;
    auto& s = p.template at<W>();
    s.planner.set_state(st, goal->template get<W>(goal->n_bits()));
  });
  p.subgoal_obj = py::cast(goal);
}

template <class F>
auto state_field(F f) {
  return [f](PyPlanner& p) {
    Locked lock(p.mutex);
    return p.visit([&](auto& s) { return f(s.planner.state()); });
  };
}

}  // namespace

void bind_planner(py::module_& m) {
  py::class_<PyPlanner, std::shared_ptr<PyPlanner>>(
      m, "Planner",
      "becca::agent::Planner, the built-in Planner's rule in C++ (bc.Planner uses it; docs/agent.md,\n"
      "\"The Planner\"). choose() returns a `decision_type` (bc.planner.Decision).")
      .def(py::init([](const py::object& decision_type, double discount, double failure_weight, double min_score,
                       bool chains, std::size_t max_hops, std::size_t node_budget, std::size_t max_chains,
                       std::size_t work_budget, bool replan, bool chain_cache, std::uint64_t chain_backoff,
                       std::uint64_t chain_interval, double exploration_start, double exploration_end,
                       double exploration_half_life, const std::optional<std::vector<double>>& discount_power,
                       double hazard_weight, bool hazard_explore_with_goal,
                       std::size_t hazard_goal_explore_horizon) {
             if (!PyType_Check(decision_type.ptr()) ||
                 !PyType_IsSubtype(reinterpret_cast<PyTypeObject*>(decision_type.ptr()), &PyTuple_Type))
               throw py::type_error("decision_type: expected a tuple subclass (bc.planner.Decision)");
             ba::PlannerConfig c;
             c.exploration = ba::ExplorationSchedule{exploration_start, exploration_end, exploration_half_life};
             c.discount = discount;
             c.failure_weight = failure_weight;
             c.min_score = min_score;
             c.chains = chains;
             c.max_hops = max_hops;
             c.node_budget = node_budget;
             c.max_chains = max_chains;
             c.work_budget = work_budget;
             c.replan = replan;
             c.chain_cache = chain_cache;
             c.chain_backoff = chain_backoff;
             c.chain_interval = chain_interval;
             if (discount_power) c.discount_power = *discount_power;
             c.hazard_weight = hazard_weight;
             c.hazard_explore_with_goal = hazard_explore_with_goal;
             c.hazard_goal_explore_horizon = hazard_goal_explore_horizon;
             return std::make_shared<PyPlanner>(c, decision_type);
           }),
           py::arg("decision_type"), py::kw_only(), py::arg("discount") = 0.8, py::arg("failure_weight") = 1.0,
           py::arg("min_score") = 0.0, py::arg("chains") = false, py::arg("max_hops") = 3,
           py::arg("node_budget") = 2000, py::arg("max_chains") = 8, py::arg("work_budget") = 0,
           py::arg("replan") = false, py::arg("chain_cache") = false, py::arg("chain_backoff") = 0,
           py::arg("chain_interval") = 0, py::arg("exploration_start") = 0.3, py::arg("exploration_end") = 0.05,
           py::arg("exploration_half_life") = 2000.0, py::arg("discount_power") = py::none(),
           py::arg("hazard_weight") = 1.0, py::arg("hazard_explore_with_goal") = true,
           py::arg("hazard_goal_explore_horizon") = 0,
           "A Planner with the given parameters (PlannerConfig; ValueError naming a bad one).\n"
           "discount_power: None (std::pow) or the 17 entries of discount ** (k - 1).")
      .def("choose",
           held([](PyPlanner& p, const py::object& engine, const py::object& state, const py::object& goal,
                   const py::object& commands, const py::object& rng) { return choose(p, engine, state, goal, commands, rng); }), py::arg("engine"), py::arg("state"), py::arg("goal"), py::arg("commands"),
           py::arg("rng"),
           "The decision for now (a decision_type): the Engine has observed `state`; `goal` is the\n"
           "agent's goal, `commands` the action set, `rng` a numpy Generator (or a PCG64Random).")
      .def("choose_with_hazard",
           held([](PyPlanner& p, const py::object& engine, const py::object& state, const py::object& goal,
                   const py::object& commands, const py::object& rng, const py::object& hazard) {
             return choose(p, engine, state, goal, commands, rng, hazard);
           }),
           py::arg("engine"), py::arg("state"), py::arg("goal"), py::arg("commands"), py::arg("rng"), py::arg("hazard"),
           "choose() with a hazard (beyond the paper; docs/algorithm.md, \"Hazards\"): `goal` may be None,\n"
           "`hazard` is a Goal or its masks (None: choose() itself, which then needs a goal).")
      .def("set_exploration",
           held([](PyPlanner& p, double start, double end, double half_life) {
             Locked lock(p.mutex);
             const ba::ExplorationSchedule schedule{start, end, half_life};
             p.visit([&](auto& s) { s.planner.set_exploration(schedule); });
           }),
           py::arg("start"), py::arg("end"), py::arg("half_life"), "Replace the exploration schedule.")
      .def("reset", held([](PyPlanner& p) {
             Locked lock(p.mutex);
             p.visit([](auto& s) { s.planner.reset(); });
             p.subgoal_obj = py::none();
           }),
           "Forget the last decision and any chain (caches and the clock are kept).")
      .def("drop_chain", held([](PyPlanner& p) {
             Locked lock(p.mutex);
             p.visit([](auto& s) { s.planner.drop_chain(); });
             p.subgoal_obj = py::none();
           }),
           "Forget the chain being followed, the cached empty searches and the search waits.")
      .def("get_state", held([](PyPlanner& p) { return get_state(p); }), "The state as bc.Planner.get_state returns it.")
      .def("set_state",
           held([](PyPlanner& p, std::uint64_t steps, const std::optional<std::string>& last_decision,
                   const std::optional<std::uint64_t>& last_plan_id, const py::object& subgoal,
                   const std::vector<std::uint64_t>& chain_rest, std::uint64_t chain_final_steps,
                   std::uint64_t chains_started, std::uint64_t junctions_reached, std::uint64_t follow_steps,
                   std::uint64_t replans, std::uint64_t empty_searches, std::uint64_t skip_searches,
                   std::uint64_t next_search) {
             set_state(p, steps, last_decision, last_plan_id, subgoal, chain_rest, chain_final_steps, chains_started,
                       junctions_reached, follow_steps, replans, empty_searches, skip_searches, next_search);
           }),
           py::kw_only(), py::arg("steps"), py::arg("last_decision"),
           py::arg("last_plan_id"), py::arg("subgoal"), py::arg("chain_rest"), py::arg("chain_final_steps"),
           py::arg("chains_started"), py::arg("junctions_reached"), py::arg("follow_steps"), py::arg("replans"),
           py::arg("empty_searches"), py::arg("skip_searches"), py::arg("next_search"),
           "Restore a state (fields as get_state's; ValueError naming a field out of bounds).")
      .def_property_readonly("subgoal", held([](PyPlanner& p) { return p.subgoal_obj; }),
                             "The sub-goal of the chain segment followed (a bc.Goal), or None.")
      .def_property_readonly("steps", held(state_field([](const ba::PlannerState& s) { return s.steps; })),
                             "Decisions made so far.")
      .def_property_readonly("last_decision",
                             held(state_field([](const ba::PlannerState& s) { return kind_object(s.last_decision); })),
                             "The last decision's kind, or None.")
      .def_property_readonly("last_plan_id",
                             held(state_field([](const ba::PlannerState& s) { return optional_int(s.last_plan_id); })),
                             "The plan the last decision started or continued, or None.")
      .def_property_readonly("chain_rest",
                             held(state_field([](const ba::PlannerState& s) { return ids_tuple(s.chain_rest); })),
                             "Ids of the chain's sequences still to come (a tuple).")
      .def_property_readonly("chain_final_steps",
                             held(state_field([](const ba::PlannerState& s) { return s.chain_final_steps; })),
                             "Steps to the goal of the chain's last sequence.")
      .def_property_readonly("chains_started",
                             held(state_field([](const ba::PlannerState& s) { return s.chains_started; })),
                             "Chains whose first sequence was followed.")
      .def_property_readonly("junctions_reached",
                             held(state_field([](const ba::PlannerState& s) { return s.junctions_reached; })),
                             "Sub-goals reached.")
      .def_property_readonly("replans", held(state_field([](const ba::PlannerState& s) { return s.replans; })),
                             "Followed plans replaced by a shorter one.")
      .def_property_readonly("follow_steps",
                             held(state_field([](const ba::PlannerState& s) { return s.follow_steps; })),
                             "steps_to_goal of the direct plan followed.")
      .def_property_readonly("cached_sequences", held([](PyPlanner& p) {
                               Locked lock(p.mutex);
                               return p.visit([](auto& s) { return s.planner.cached_sequences(); });
                             }),
                             "Sequences whose copy the Planner holds.")
      .def_property_readonly("discount_power", held([](PyPlanner& p) {
                               Locked lock(p.mutex);
                               return p.visit([](auto& s) { return s.planner.discount_power(); });
                             }),
                             "discount ** (k - 1) for k = 0..16, as a list.");
}

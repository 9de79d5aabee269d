// Python bindings of the World: ArmParams, ArmWorld, JointRange, SimulationError, SUBTASK_A/B.
// Translation only: every parameter is validated by ArmParams::validate() in C++; here we only
// turn Python values into C++ ones (raising ValueError for a wrong shape or type).
#include "becca/arm/arm_world.hpp"
#include "becca/arm/arm_world_state.hpp"

#include "arm_conversion.hpp"
#include "fields.hpp"
#include "saved_conversion.hpp"
#include "state_conversion.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace becca::arm;
using becca_bindings::to_bitset;
using becca_bindings::to_numpy;

namespace {

// --- Python value -> C++ value, with messages naming the parameter ---------------------------
double to_double(const py::handle& v, const std::string& name) {
  if (py::isinstance<py::bool_>(v)) throw py::value_error(name + ": expected a number, got a bool");
  try {
    return py::cast<double>(v);
  } catch (const py::cast_error&) {
    throw py::value_error(name + ": expected a number, got " + py::str(py::type::of(v)).cast<std::string>());
  }
}

std::vector<double> to_doubles(const py::handle& v, std::size_t n, const std::string& name) {
  auto arr = py::array_t<double, py::array::forcecast>::ensure(v);
  if (!arr || arr.ndim() != 1 || static_cast<std::size_t>(arr.shape(0)) != n)
    throw py::value_error(name + ": expected " + std::to_string(n) + " numbers");
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = arr.at(static_cast<py::ssize_t>(i));
  return out;
}

Eigen::Vector2d to_vec2(const py::handle& v, const std::string& name) {
  const auto d = to_doubles(v, 2, name);
  return {d[0], d[1]};
}

Eigen::Matrix2d to_mat2(const py::handle& v, const std::string& name) {
  auto arr = py::array_t<double, py::array::forcecast>::ensure(v);
  if (!arr || arr.ndim() != 2 || arr.shape(0) != 2 || arr.shape(1) != 2)
    throw py::value_error(name + ": expected a 2x2 matrix");
  Eigen::Matrix2d m;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) m(i, j) = arr.at(i, j);
  return m;
}

JointRange to_range(const py::handle& v, const std::string& name) {
  if (py::isinstance<JointRange>(v)) return v.cast<JointRange>();
  const auto d = to_doubles(v, 2, name + " (lower, upper)");
  return {d[0], d[1]};
}

template <std::size_t N>
std::array<double, N> to_array(const py::handle& v, const std::string& name) {
  const auto d = to_doubles(v, N, name);
  std::array<double, N> a{};
  std::copy(d.begin(), d.end(), a.begin());
  return a;
}

py::array_t<double> vec2_to_numpy(const Eigen::Vector2d& v) {
  py::array_t<double> a(2);
  a.mutable_at(0) = v.x();
  a.mutable_at(1) = v.y();
  return a;
}

template <std::size_t N>
py::array_t<double> array_to_numpy(const std::array<double, N>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(N));
  for (std::size_t i = 0; i < N; ++i) a.mutable_at(static_cast<py::ssize_t>(i)) = v[i];
  return a;
}

py::array_t<double> mat2_to_numpy(const Eigen::Matrix2d& m) {
  py::array_t<double> a({2, 2});
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) a.mutable_at(i, j) = m(i, j);
  return a;
}

// --- One table of the parameters (fields.hpp), used by ArmParams' properties, keyword
// arguments, repr, to_dict and pickled form ----------------------------------------------------
using becca_bindings::Field;
using becca_bindings::Fields;

const Fields<ArmParams>& fields() {
  static const Fields<ArmParams> table = [] {
    Fields<ArmParams> t;
#define BECCA_DOUBLE(name, doc)                                                                    \
  t.push_back({#name, [](const ArmParams& p) { return py::object(py::float_(p.name)); },         \
                       [](ArmParams& p, const py::handle& v) { p.name = to_double(v, #name); }, doc})
#define BECCA_VEC2(name, doc)                                                                      \
  t.push_back({#name, [](const ArmParams& p) { return py::object(vec2_to_numpy(p.name)); },      \
                       [](ArmParams& p, const py::handle& v) { p.name = to_vec2(v, #name); }, doc})
#define BECCA_MAT2(name, doc)                                                                      \
  t.push_back({#name, [](const ArmParams& p) { return py::object(mat2_to_numpy(p.name)); },      \
                       [](ArmParams& p, const py::handle& v) { p.name = to_mat2(v, #name); }, doc})
#define BECCA_RANGE(name, doc)                                                                     \
  t.push_back({#name, [](const ArmParams& p) { return py::cast(p.name); },                        \
                       [](ArmParams& p, const py::handle& v) { p.name = to_range(v, #name); }, doc})
#define BECCA_ARRAY(name, doc)                                                                     \
  t.push_back({#name, [](const ArmParams& p) { return py::object(array_to_numpy(p.name)); },     \
                       [](ArmParams& p, const py::handle& v) {                                     \
                         p.name = to_array<std::tuple_size<decltype(p.name)>::value>(v, #name);    \
                       },                                                                          \
                       doc})
#define BECCA_BOOL(name, doc)                                                                      \
  t.push_back({#name, [](const ArmParams& p) { return py::object(py::bool_(p.name)); },          \
                       [](ArmParams& p, const py::handle& v) {                                     \
                         if (!py::isinstance<py::bool_>(v)) throw py::value_error(#name ": expected a bool"); \
                         p.name = v.cast<bool>();                                                  \
                       },                                                                          \
                       doc})
    t.push_back({"physics",
                 [](const ArmParams& p) { return py::object(py::str(physics_name(p.physics))); },
                  [](ArmParams& p, const py::handle& v) {
                    if (!py::isinstance<py::str>(v)) throw py::value_error("physics: expected 'eigen' or 'ode'");
                    p.physics = parse_physics(v.cast<std::string>());
                  },
                  "'eigen' (closed-form dynamics) or 'ode' (ODE's dWorldStep, the reference); docs/world.md"});
    BECCA_VEC2(shoulder_position, "shoulder joint centre (x, y), m, body frame");
    BECCA_DOUBLE(upper_arm_length, "m (Shadmehr & Mussa-Ivaldi 1994)");
    BECCA_DOUBLE(forearm_length, "m, forearm + hand to the hand centre (S&MI 1994)");
    BECCA_DOUBLE(upper_arm_mass, "kg (S&MI 1994)");
    BECCA_DOUBLE(forearm_mass, "kg (S&MI 1994)");
    BECCA_DOUBLE(upper_arm_com, "m from the shoulder (S&MI 1994)");
    BECCA_DOUBLE(forearm_com, "m from the elbow (S&MI 1994)");
    BECCA_DOUBLE(upper_arm_inertia, "kg m^2 about the COM (S&MI 1994)");
    BECCA_DOUBLE(forearm_inertia, "kg m^2 about the COM (S&MI 1994)");
    BECCA_RANGE(shoulder_range, "shoulder joint range (lower, upper), rad");
    BECCA_RANGE(elbow_range, "elbow joint range (lower, upper), rad");
    BECCA_BOOL(joint_limits_enabled, "hinge stops on (tests may turn them off)");
    BECCA_MAT2(stiffness, "joint stiffness K, N m/rad (S&MI 1994)");
    BECCA_MAT2(damping, "joint viscosity B, N m s/rad (S&MI 1994)");
    BECCA_ARRAY(step_sizes, "equilibrium step of each command bit, rad");
    BECCA_DOUBLE(movement_time, "simulated duration of one movement (one BECCA iteration), s");
    BECCA_DOUBLE(transition_time, "minimum-jerk equilibrium transition at the start of a movement, s");
    BECCA_DOUBLE(time_step, "physics step (ODE and eigen), s");
    BECCA_VEC2(rest_posture, "(shoulder, elbow) rad; reset() draws the posture around it");
    BECCA_DOUBLE(posture_noise, "half-width of the uniform initial-posture draw, rad");
    BECCA_DOUBLE(reach_tolerance, "m, target reached when the hand is closer than this");
    BECCA_ARRAY(target_x_edges, "11 bin edges, m");
    BECCA_ARRAY(target_y_edges, "11 bin edges, m");
    BECCA_ARRAY(radial_error_edges, "11 bin edges, m; [1] must equal reach_tolerance");
    BECCA_ARRAY(velocity_edges, "7 bin edges, rad/s");
    BECCA_DOUBLE(max_joint_speed, "rad/s; faster means the simulation blew up");
    BECCA_DOUBLE(constraint_erp, "constraint ERP of the hinges and stops (both physics)");
    BECCA_DOUBLE(constraint_cfm, "constraint CFM of the hinges and stops (both physics)");
    BECCA_BOOL(use_quick_step, "dWorldQuickStep instead of dWorldStep (ODE physics only)");
    t.push_back({"quick_step_iterations",
                 [](const ArmParams& p) { return py::object(py::int_(p.quick_step_iterations)); },
                  [](ArmParams& p, const py::handle& v) {
                    if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v))
                      throw py::value_error("quick_step_iterations: expected an int");
                    p.quick_step_iterations = v.cast<int>();
                  },
                  "dWorldQuickStep iterations"});
#undef BECCA_DOUBLE
#undef BECCA_VEC2
#undef BECCA_MAT2
#undef BECCA_RANGE
#undef BECCA_ARRAY
#undef BECCA_BOOL
    return t;
  }();
  return table;
}

// Applies keyword arguments to `p`; an unknown name is a ValueError listing the known ones.
void apply_arm_kwargs(ArmParams& p, const py::kwargs& kwargs) {
  becca_bindings::apply_kwargs(fields(), p, kwargs, "arm parameter");
}

// An ArmParams argument; one made by ArmParams.__new__ without __init__ holds nothing.
ArmParams& checked(py::handle p) { return becca_bindings::initialised<ArmParams>(p, "ArmParams"); }

// The fields as plain Python values (float, bool, int, str, lists, (lower, upper) tuples): the
// pickled form of ArmParams and of an ArmWorld's parameters.
py::dict params_plain(const ArmParams& p) {
  py::dict d;
  for (const auto& f : fields()) {
    py::object v = f.get(p);
    if (py::isinstance<py::array>(v))
      v = v.attr("tolist")();
    else if (py::isinstance<JointRange>(v))
      v = py::make_tuple(v.cast<JointRange>().lower, v.cast<JointRange>().upper);
    d[f.name.c_str()] = v;
  }
  return d;
}

// The inverse of params_plain (fields missing from `state` keep their defaults).
ArmParams params_from_plain(const py::handle& state) {
  if (!py::isinstance<py::dict>(state))
    throw py::type_error("ArmParams state: expected a dict of fields, got " +
                         py::str(py::type::of(state).attr("__name__")).cast<std::string>());
  ArmParams p;
  for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(state)) {
    if (!py::isinstance<py::str>(key)) throw py::type_error("ArmParams state: field names must be str");
    const std::string name = py::str(key);
    const Field<ArmParams>* f = becca_bindings::find_field(fields(), name);
    if (!f) throw py::value_error("ArmParams state: unknown arm parameter '" + name + "'");
    f->set(p, value);
  }
  return p;
}

py::dict info_dict(const StepInfo& i) {
  py::dict d;
  std::apply(
      [&](const auto&... field) {
        ((d[field.first] = [&] {
           if constexpr (std::is_same_v<std::decay_t<decltype(i.*field.second)>, Eigen::Vector2d>)
             return py::object(vec2_to_numpy(i.*field.second));
           else
             return py::object(py::cast(i.*field.second));
         }()),
         ...);
      },
      becca_bindings::step_info_fields());
  return d;
}

Targets to_targets(const py::handle& obj) {
  auto arr = py::array_t<double, py::array::forcecast>::ensure(obj);
  if (!arr || arr.ndim() != 2 || arr.shape(1) != 2)
    throw py::value_error("targets: expected a list of (x, y) pairs in metres");
  Targets t;
  for (py::ssize_t i = 0; i < arr.shape(0); ++i) t.emplace_back(arr.at(i, 0), arr.at(i, 1));
  return t;  // emptiness and finiteness: ReachingTask (InvalidParameter -> ValueError)
}

py::tuple targets_tuple(const Targets& targets) {
  py::tuple t(targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) t[i] = py::make_tuple(targets[i].x(), targets[i].y());
  return t;
}

py::dict group_dict(const SensorGroup& g, const ArmParams& p) {
  py::dict d;
  d["name"] = g.name;
  d["start"] = g.start;
  d["stop"] = g.stop;
  d["edges"] = py::cast(g.edges);
  d["unit"] = g.unit;
  d["kind"] = g.is_command ? "command" : "sensor";
  if (g.is_command) d["step_sizes"] = py::cast(std::vector<double>(p.step_sizes.begin(), p.step_sizes.end()));
  return d;
}

// What step() accepts: None, the 16 command bits, or a 246-bit state with only those set.
struct Command {
  bool full_state = false;
  CommandBits bits;
  ArmState state;
};

Command to_command(const py::handle& command) {
  Command c;
  if (command.is_none()) return c;
  auto arr = py::array::ensure(command);
  if (arr && arr.ndim() == 1 && arr.shape(0) == static_cast<py::ssize_t>(kCommandBits)) {
    c.bits = to_bitset<kCommandBits>(command, kCommandBits, "command");
    return c;
  }
  c.full_state = true;
  c.state = to_bitset<kStateWidth>(command, kStateBits, "command");
  return c;
}

}  // namespace

namespace becca_bindings {

std::uint64_t to_seed(const py::handle& seed, const char* what) {
  if (py::isinstance<py::bool_>(seed) || !py::isinstance<py::int_>(seed)) {
    auto index = py::reinterpret_steal<py::object>(PyNumber_Index(seed.ptr()));
    if (!index || py::isinstance<py::bool_>(seed)) {
      PyErr_Clear();
      throw py::type_error(std::string(what) + ": expected an int in [0, 2**64), got " +
                           py::str(py::type::of(seed).attr("__name__")).cast<std::string>());
    }
    return to_seed(index, what);
  }
  const py::int_ value = py::reinterpret_borrow<py::int_>(seed);
  if (value < py::int_(0) || value >= py::int_(1).attr("__lshift__")(64))
    throw py::value_error(std::string(what) + ": expected an int in [0, 2**64), got " +
                          py::repr(value).cast<std::string>());
  return value.cast<std::uint64_t>();
}

ArmParams params_from(const py::object& params, const py::kwargs& kwargs) {
  ArmParams p;
  if (!params.is_none()) {
    if (!py::isinstance<ArmParams>(params))
      throw py::type_error("params: expected an ArmParams or None, got " +
                           py::str(py::type::of(params).attr("__name__")).cast<std::string>());
    p = initialised<ArmParams>(params, "ArmParams");
  }
  apply_arm_kwargs(p, kwargs);
  return p;
}

py::dict arm_info_dict(const StepInfo& info) { return info_dict(info); }
Targets arm_targets(const py::handle& targets) { return to_targets(targets); }
py::tuple arm_targets_tuple(const Targets& targets) { return targets_tuple(targets); }

}  // namespace becca_bindings

namespace {

using becca_bindings::Locked;
using becca_bindings::params_from;
using becca_bindings::to_seed;

// An ArmWorld and the mutex that makes it safe to call from any Python thread. Every method
// takes the mutex; none waits for it while holding the GIL (Locked), and step() runs with
// the GIL released.
using GuardedWorld = becca_bindings::Guarded<ArmWorld>;

// --- Copies and pickles: replay of the history since the last reset (docs/world.md) ---------
// The layout and its checks are C++'s (becca/arm/arm_world_state.hpp): here the tuple
// (version, params as plain values, seed, commands as bytes, events as (kind, at, payload)) is
// converted to and from ArmWorldState.

// The world's saved state, taken under its lock (Locked: no wait with the GIL held).
ArmWorldState snapshot(GuardedWorld& g) {
  Locked lock(g.mutex);
  return save_state(g.value);  // history(): SimulationError if it failed
}

py::tuple world_state(const ArmWorldState& state) {
  const ArmHistory& h = state.history;
  py::list events;
  for (const ArmEvent& e : h.events) {
    py::object payload;
    if (e.kind == ArmEvent::Kind::set_task) {
      payload = targets_tuple(e.targets);
    } else if (e.kind == ArmEvent::Kind::set_joint_state) {
      const auto v = joint_state_values(e);
      payload = py::make_tuple(v[0], v[1], v[2], v[3], v[4], v[5]);
    } else {
      payload = py::int_(e.steps);
    }
    events.append(py::make_tuple(event_kind_name(e.kind), e.at, payload));
  }
  return py::make_tuple(state.version, params_plain(state.params), h.seed, py::bytes(encode_commands(h.commands)),
                        events);
}

std::string type_name(const py::handle& v) { return py::str(py::type::of(v).attr("__name__")).cast<std::string>(); }

ArmWorldState parse_world_state(const py::handle& state) {
  if (!py::isinstance<py::tuple>(state))
    throw py::type_error("ArmWorld state: expected a tuple, got " + type_name(state));
  const auto t = py::reinterpret_borrow<py::tuple>(state);
  if (t.size() != 5) throw py::value_error("ArmWorld state: expected 5 items, got " + std::to_string(t.size()));
  ArmWorldState out;
  const std::optional<std::int64_t> version =
      py::isinstance<py::int_>(t[0]) ? becca_bindings::int64_of(t[0]) : std::nullopt;
  if (!version) throw py::value_error("ArmWorld state: unknown version " + py::repr(t[0]).cast<std::string>());
  check_version(out.version = *version);
  out.params = params_from_plain(t[1]);
  out.params.validate();
  ArmHistory& h = out.history;
  h.seed = to_seed(t[2], "ArmWorld state seed");
  if (!py::isinstance<py::bytes>(t[3]))
    throw py::type_error("ArmWorld state commands: expected bytes, got " + type_name(t[3]));
  h.commands = decode_commands(t[3].cast<std::string>());
  if (!py::isinstance<py::list>(t[4]) && !py::isinstance<py::tuple>(t[4]))
    throw py::type_error("ArmWorld state events: expected a list, got " + type_name(t[4]));
  for (const py::handle item : t[4]) {
    if (!py::isinstance<py::tuple>(item) || py::len(item) != 3)
      throw py::type_error("ArmWorld state events: each event must be a (kind, at, payload) tuple");
    const auto ev = py::reinterpret_borrow<py::tuple>(item);
    if (!py::isinstance<py::str>(ev[0])) throw py::type_error("ArmWorld state events: kind must be a str");
    ArmEvent e;
    e.kind = event_kind(ev[0].cast<std::string>());
    e.at = static_cast<std::size_t>(to_seed(ev[1], "ArmWorld state event position"));
    if (e.kind == ArmEvent::Kind::set_task) {
      e.targets = to_targets(ev[2]);
    } else if (e.kind == ArmEvent::Kind::set_joint_state) {
      set_joint_state_values(e, to_array<6>(ev[2], "ArmWorld state set_joint_state"));
    } else {
      e.steps = static_cast<std::size_t>(to_seed(ev[2], "ArmWorld state simulate_steps"));
    }
    h.events.push_back(std::move(e));
  }
  return out;
}

// Rebuilds a world by replay (load_state), with the GIL released (an ODE replay takes ~0.5 ms
// per step).
std::unique_ptr<GuardedWorld> replayed(const ArmWorldState& state) {
  py::gil_scoped_release release;
  return std::make_unique<GuardedWorld>(load_state(state));
}

// `self` of a method; an instance made by ArmWorld.__new__ without __init__ holds no world.
GuardedWorld& get(py::handle w) { return becca_bindings::initialised<GuardedWorld>(w, "ArmWorld"); }

}  // namespace

void bind_world(py::module_& m) {
  // SimulationError derives from RuntimeError; InvalidParameter is a std::invalid_argument,
  // which pybind11 already raises as ValueError.
  auto simulation_error = py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);
  simulation_error.attr("__doc__") =
      "The arm simulation blew up (a NaN, or a joint faster than ArmParams.max_joint_speed); "
      "the world must be reset before it is stepped again.";

  const auto range = [](py::handle self) -> JointRange& {
    return becca_bindings::initialised<JointRange>(self, "JointRange");
  };
  py::class_<JointRange> joint_range(m, "JointRange", "A joint range [lower, upper] in rad.");
  joint_range
      .def(py::init([](double lower, double upper) { return JointRange{lower, upper}; }), py::arg("lower"),
           py::arg("upper"))
      .def_property(
          "lower", [range](py::handle r) { return range(r).lower; },
          py::cpp_function([range](py::handle r, double v) { range(r).lower = v; }, py::is_method(joint_range),
                           py::arg("value")),
          "Lower joint limit, rad.")
      .def_property(
          "upper", [range](py::handle r) { return range(r).upper; },
          py::cpp_function([range](py::handle r, double v) { range(r).upper = v; }, py::is_method(joint_range),
                           py::arg("value")),
          "Upper joint limit, rad.")
      .def("__iter__", [range](py::handle r) { return py::iter(py::make_tuple(range(r).lower, range(r).upper)); })
      .def("__len__", [](py::handle) { return 2; })
      .def("__getitem__",
           [range](py::handle self, int i) {
             const JointRange& r = range(self);
             if (i == 0 || i == -2) return r.lower;
             if (i == 1 || i == -1) return r.upper;
             throw py::index_error("JointRange index out of range");
           },
           py::arg("index"))
      .def("__eq__",
           [range](py::handle a, py::handle b) {
             if (!py::isinstance<JointRange>(b)) return false;
             return range(a).lower == range(b).lower && range(a).upper == range(b).upper;
           },
           py::arg("other"))
      .def("__repr__", [range](py::handle self) {
        const JointRange& r = range(self);
        return "JointRange(lower=" + py::repr(py::float_(r.lower)).cast<std::string>() +
               ", upper=" + py::repr(py::float_(r.upper)).cast<std::string>() + ")";
      });

  auto params = py::class_<ArmParams>(m, "ArmParams", R"doc(
Parameters of the arm world; every field with its unit, default and source is in docs/world.md.
ArmParams(**fields) starts from the defaults. Values are checked when a world is built (or by
validate()): a bad one raises ValueError naming it.)doc");
  params.def(py::init([](const py::kwargs& kwargs) {
               ArmParams p;
               apply_arm_kwargs(p, kwargs);
               return p;
             }))
      .def("copy", [](py::handle p) { return checked(p); }, "An independent copy of these parameters.")
      .def("replace",
           [](py::handle p, const py::kwargs& kwargs) {
             ArmParams q = checked(p);
             apply_arm_kwargs(q, kwargs);
             return q;
           },
           "A copy with the given fields changed.")
      .def(py::pickle([](py::handle p) { return params_plain(checked(p)); },
                      [](const py::object& state) { return params_from_plain(state); }),
           py::arg("state"));
  becca_bindings::def_fields(params, &fields(), "ArmParams");

  m.attr("SUBTASK_A") = targets_tuple(subtask_a());
  m.attr("SUBTASK_B") = targets_tuple(subtask_b());

  m.def(
      "arm_forward_kinematics",
      [](py::handle params, const py::handle& angles) {
        const ArmParams& p = checked(params);
        const ArmKinematics k = forward_kinematics(p, to_vec2(angles, "joint_angles"));
        py::dict d;
        d["shoulder"] = vec2_to_numpy(p.shoulder_position);
        d["elbow"] = vec2_to_numpy(k.elbow);
        d["hand"] = vec2_to_numpy(k.hand);
        d["upper_arm_com"] = vec2_to_numpy(k.upper_arm_com);
        d["forearm_com"] = vec2_to_numpy(k.forearm_com);
        return d;
      },
      py::arg("params"), py::arg("joint_angles"),
      "Shoulder, elbow, hand and the two centres of mass (m, body frame) for joint angles (rad).");

  py::class_<GuardedWorld>(m, "ArmWorld", R"doc(
The World of the paper's reaching simulation: a two-link human arm, sensed as the 246-bit state
of Table I. ArmWorld(seed=0, params=None, **fields): fields override params (an ArmParams,
default ArmParams()); physics="eigen" (closed-form) or "ode" (the reference) picks the
integration. One step() is one movement. Safe to call from any thread (one lock per world;
step() releases the GIL). See docs/world.md.)doc")
      .def(py::init([](const becca_bindings::SeedArg& seed, const py::object& params, const py::kwargs& kwargs) {
             const std::uint64_t s = to_seed(seed, "seed");
             const ArmParams p = params_from(params, kwargs);
             py::gil_scoped_release release;  // an ODE world is built under ODE's lock
             return std::make_unique<GuardedWorld>(s, p);
           }),
           py::arg("seed") = 0, py::arg("params") = py::none())
      .def_property_readonly("n_bits", [](py::handle w) { return get(w).value.n_bits(); },
                             "Bits in a state: 246 (paper, Table I).")
      .def_property_readonly(
          "command_mask",
          [](py::handle w) { return to_numpy<kStateWidth>(get(w).value.command_mask(), kStateBits); },
          "True on the 16 command bits.")
      .def("goal_mask", [](py::handle w) { return to_numpy<kStateWidth>(get(w).value.goal_mask(), kStateBits); },
           "True on the one bit meaning 'hand within reach_tolerance of the target' (radial-error bin 0).")
      .def("layout",
           [](py::handle w) {
             const ArmWorld& world = get(w).value;  // layout and params never change
             py::list groups;
             for (const auto& g : world.layout().groups()) groups.append(group_dict(g, world.params()));
             return groups;
           },
           "The groups of the state in Table I order: dicts with name, start, stop, edges, unit, kind.")
      .def("group",
           [](py::handle w, const std::string& name) {
             for (const auto& g : get(w).value.layout().groups())
               if (g.name == name) return py::slice(static_cast<py::ssize_t>(g.start), static_cast<py::ssize_t>(g.stop), 1);
             throw py::key_error("no state group named '" + name + "'");
           },
           py::arg("name"), "The slice of the state holding group `name`.")
      .def(
          "reset",
          [](py::handle w, const becca_bindings::OptionalSeedArg& seed) {
            GuardedWorld& g = get(w);
            const bool given = !seed.is_none();
            const std::uint64_t s = given ? to_seed(seed, "seed") : 0;
            ArmState state;
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(g.mutex);
              state = given ? g.value.reset(s) : g.value.reset();
            }
            return to_numpy<kStateWidth>(state, kStateBits);
          },
          py::arg("seed") = py::none(),
          "New initial posture (from seed, an int in [0, 2**64), else the last seed), task at its first target; "
          "returns the state.")
      .def(
          "step",
          [](py::handle w, const py::object& command) {
            GuardedWorld& g = get(w);
            const Command c = to_command(command);
            ArmState state;
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(g.mutex);
              state = c.full_state ? g.value.step(c.state) : g.value.step(c.bits);
            }
            return to_numpy<kStateWidth>(state, kStateBits);
          },
          py::arg("command") = py::none(),
          "One movement. command: bool array of 246 (only command bits set) or of the 16 command bits; None = no "
          "command. Returns the state sensed at the end.")
      .def_property_readonly(
          "state",
          becca_bindings::locked<ArmWorld>("ArmWorld", [](ArmWorld& world) { return to_numpy<kStateWidth>(world.state(), kStateBits); }),
          "The last sensed state (1-D bool array of n_bits), as reset()/step() returned it.")
      .def_property_readonly(
          "info",
          becca_bindings::locked<ArmWorld>("ArmWorld", [](ArmWorld& world) { return info_dict(world.info()); }),
          "The last step: hand, elbow, joint_angles, joint_velocities, equilibrium, target, target_index, reached, "
          "distance, iteration.")
      .def(
          "set_task",
          [](py::handle w, const py::handle& targets) {
            GuardedWorld& g = get(w);
            const Targets t = to_targets(targets);
            Locked lock(g.mutex);
            g.value.set_task(t);
          },
          py::arg("targets"), "Replace the task (list of (x, y) in m) and start at its first target.")
      .def_property_readonly(
          "task",
          becca_bindings::locked<ArmWorld>("ArmWorld", [](ArmWorld& world) { return targets_tuple(world.task().targets()); }),
          "The current task: a tuple of (x, y) targets in metres, body frame.")
      .def_property_readonly(
          "target_index",
          becca_bindings::locked<ArmWorld>("ArmWorld", [](ArmWorld& world) { return world.task().target_index(); }),
          "Index of the target the next step is judged against.")
      .def_property_readonly("params", [](py::handle w) { return get(w).value.params(); },
                             "A copy of the parameters.")
      .def_property_readonly(
          "physics", [](py::handle w) { return std::string(physics_name(get(w).value.params().physics)); },
          "How the dynamics are integrated: 'eigen' (closed-form) or 'ode' (the reference).")
      .def_property_readonly(
          "step_sizes", [](py::handle w) { return array_to_numpy(get(w).value.params().step_sizes); },
          "Equilibrium step of each of the 4 command bits per direction, rad.")
      // Lower-level access (tests, drawing, analysis).
      .def(
          "sense",
          [](py::handle w, const py::object& command) {
            GuardedWorld& g = get(w);
            CommandBits bits;
            if (!command.is_none()) bits = to_bitset<kCommandBits>(command, kCommandBits, "command");
            Locked lock(g.mutex);
            return to_numpy<kStateWidth>(g.value.sense(bits), kStateBits);
          },
          py::arg("command") = py::none(), "The state sensed now (no movement), with the 16 given command bits.")
      .def(
          "set_joint_state",
          [](py::handle w, const py::handle& angles, const py::handle& velocities, const py::object& equilibrium) {
            GuardedWorld& g = get(w);
            const Eigen::Vector2d q = to_vec2(angles, "angles");
            const Eigen::Vector2d dq = to_vec2(velocities, "velocities");
            const Eigen::Vector2d eq = equilibrium.is_none() ? q : to_vec2(equilibrium, "equilibrium");
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(g.mutex);
            g.value.set_joint_state(q, dq, eq);
          },
          py::arg("angles"), py::arg("velocities") = py::make_tuple(0.0, 0.0), py::arg("equilibrium") = py::none(),
          "Put the arm at joint angles (rad) with velocities (rad/s); equilibrium defaults to the angles.")
      .def(
          "simulate_steps",
          [](py::handle w, std::size_t n) {
            GuardedWorld& g = get(w);
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(g.mutex);
            g.value.simulate_steps(n);
          },
          py::arg("n"), "Advance n physics steps (of time_step) with the equilibrium held; n is at most\n"
          "10,000,000 (ValueError above: the call cannot be interrupted).")
      .def_property_readonly(
          "joint_angles",
          becca_bindings::locked<ArmWorld>("ArmWorld", [](ArmWorld& world) { return vec2_to_numpy(world.joint_angles()); }),
          "Shoulder and elbow angles now, rad (world internals: for logging, not for the learner).")
      .def_property_readonly(
          "joint_velocities",
          becca_bindings::locked<ArmWorld>("ArmWorld", [](ArmWorld& world) { return vec2_to_numpy(world.joint_velocities()); }),
          "Shoulder and elbow angular velocities now, rad/s (world internals, like joint_angles).")
      .def(
          "kinetic_energy",
          becca_bindings::locked<ArmWorld>("ArmWorld", [](ArmWorld& world) { return world.kinetic_energy(); }),
          "Kinetic energy of the two links, J (from ODE's bodies, or 1/2 q'^T M q' with eigen).")
      .def(py::pickle(
          [](py::handle w) {
            return world_state(snapshot(get(w)));
          },
          [](const py::object& state) {
            return replayed(parse_world_state(state));
          }),
          py::arg("state"))
      .def(
          "__copy__",
          [](py::handle w) {
            return replayed(snapshot(get(w)));
          },
          "An independent world that continues exactly like this one (replay of the calls since reset).")
      .def(
          "__deepcopy__",
          [](py::handle w, const py::handle&) {
            return replayed(snapshot(get(w)));
          },
          py::arg("memo"), "Same as __copy__: a world owns no Python objects.")
      .def("__repr__", becca_bindings::locked<ArmWorld>("ArmWorld", [](ArmWorld& world) { return "<ArmWorld n_bits=246 physics=" + std::string(physics_name(world.params().physics)) +
               " iteration=" + std::to_string(world.info().iteration) +
               " target_index=" + std::to_string(world.task().target_index()) + ">"; }));
}

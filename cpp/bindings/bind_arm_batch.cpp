// Python binding of ArmBatch: n independent arm Worlds stepped in one call (numpy in, numpy
// out), for vectorised learners (python/becca_cpp/arm/gym_vector_env.py).
#include "becca/arm/arm_batch.hpp"

#include "arm_conversion.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <mutex>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace becca::arm;
using becca_bindings::Locked;

namespace {

// An ArmBatch and the mutex that makes it safe to call from any Python thread (as ArmWorld).
using GuardedBatch = becca_bindings::Guarded<ArmBatch>;

GuardedBatch& get(py::handle b) { return becca_bindings::initialised<GuardedBatch>(b, "ArmBatch"); }

std::vector<std::uint64_t> to_seeds(const py::handle& seeds, const char* what) {
  std::vector<std::uint64_t> out;
  if (py::isinstance<py::int_>(seeds) && !py::isinstance<py::bool_>(seeds)) {
    const std::uint64_t n = becca_bindings::to_seed(seeds, what);
    if (n == 0 || n > 1000000) throw py::value_error(std::string(what) + ": a count must be in [1, 1000000]");
    for (std::uint64_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  if (py::isinstance<py::str>(seeds) || !py::hasattr(seeds, "__iter__"))
    throw py::type_error(std::string(what) + ": expected a number of arms or a sequence of seeds");
  for (const py::handle& s : seeds) out.push_back(becca_bindings::to_seed(s, what));
  return out;
}

py::array_t<bool> states_to_numpy(const std::vector<ArmState>& states) {
  py::array_t<bool> out({static_cast<py::ssize_t>(states.size()), static_cast<py::ssize_t>(kStateBits)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < states.size(); ++i)
    for (std::size_t b = 0; b < kStateBits; ++b) w(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(b)) = states[i][b];
  return out;
}

// An (n, 16) array of command bits, or (n, 246) states with only the command bits set.
std::vector<CommandBits> to_commands(const py::handle& obj, std::size_t n) {
  auto arr = py::array::ensure(obj);
  if (!arr || arr.ndim() != 2 || static_cast<std::size_t>(arr.shape(0)) != n ||
      (arr.shape(1) != static_cast<py::ssize_t>(kCommandBits) && arr.shape(1) != static_cast<py::ssize_t>(kStateBits)))
    throw py::value_error("commands: expected an array of shape (" + std::to_string(n) + ", 16) or (" +
                          std::to_string(n) + ", 246) of zeros and ones, one row per arm");
  const char kind = arr.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u')
    throw py::value_error("commands: expected a bool or integer array, got dtype " + py::str(arr.dtype()).cast<std::string>());
  auto a = py::array_t<std::int64_t, py::array::forcecast>::ensure(arr);
  auto r = a.unchecked<2>();
  std::vector<CommandBits> out(n);
  for (std::size_t i = 0; i < n; ++i)
    for (py::ssize_t b = 0; b < a.shape(1); ++b) {
      const std::int64_t v = r(static_cast<py::ssize_t>(i), b);
      if (v != 0 && v != 1)
        throw py::value_error("commands: entries must be 0 or 1, got " + std::to_string(v) + " at [" + std::to_string(i) +
                              ", " + std::to_string(b) + "]");
      if (v && static_cast<std::size_t>(b) >= kCommandBits)
        throw py::value_error("commands: only the 16 command bits (0-15) may be set; arm " + std::to_string(i) +
                              " has bit " + std::to_string(b) + " set");
      if (v) out[i].set(static_cast<std::size_t>(b));
    }
  return out;
}

// One StepInfo field of every arm: an (n, 2) array for a vector, else (n,) of its type
// (bool, int64 for the counts, float).
template <class M>
py::array column(const ArmBatch& batch, M StepInfo::*field) {
  const auto n = static_cast<py::ssize_t>(batch.size());
  if constexpr (std::is_same_v<M, Eigen::Vector2d>) {
    py::array_t<double> out({n, py::ssize_t{2}});
    auto w = out.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) {
      const Eigen::Vector2d& v = batch.arm(static_cast<std::size_t>(i)).info().*field;
      w(i, 0) = v.x();
      w(i, 1) = v.y();
    }
    return out;
  } else {
    using V = std::conditional_t<std::is_same_v<M, bool>, bool, std::conditional_t<std::is_integral_v<M>, std::int64_t, double>>;
    py::array_t<V> out(n);
    for (py::ssize_t i = 0; i < n; ++i) out.mutable_at(i) = static_cast<V>(batch.arm(static_cast<std::size_t>(i)).info().*field);
    return out;
  }
}

py::array_t<bool> reached(const ArmBatch& batch) {
  py::array_t<bool> out(static_cast<py::ssize_t>(batch.size()));
  auto w = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < batch.size(); ++i) w(static_cast<py::ssize_t>(i)) = batch.arm(i).info().reached;
  return out;
}

// ArmWorld.info's fields (step_info_fields), one row per arm.
py::dict infos(const ArmBatch& batch) {
  py::dict d;
  std::apply([&](const auto&... field) { ((d[field.first] = column(batch, field.second)), ...); },
             becca_bindings::step_info_fields());
  return d;
}

std::size_t arm_index(const ArmBatch& batch, std::int64_t i) {
  const auto n = static_cast<std::int64_t>(batch.size());
  if (i < -n || i >= n) throw py::index_error("arm " + std::to_string(i) + " out of range for a batch of " + std::to_string(n));
  return static_cast<std::size_t>(i < 0 ? i + n : i);
}

}  // namespace

void bind_arm_batch(py::module_& m) {
  py::class_<GuardedBatch>(m, "ArmBatch", R"doc(
n independent arm worlds stepped in one call. ArmBatch(seeds, params=None, **fields): seeds is
a sequence of seeds (arm i is ArmWorld(seeds[i], params)) or a number n (seeds 0..n-1). step()
takes an (n, 16) array of command bits and returns the (n, 246) states; arm i's row is exactly
what ArmWorld(seeds[i]).step would return. Safe to call from any thread. docs/world.md.)doc")
      .def(py::init([](const py::handle& seeds, const py::object& params, const py::kwargs& kwargs) {
             const std::vector<std::uint64_t> s = to_seeds(seeds, "seeds");
             const ArmParams p = becca_bindings::params_from(params, kwargs);
             py::gil_scoped_release release;
             return std::make_unique<GuardedBatch>(s, p);
           }),
           py::arg("seeds"), py::arg("params") = py::none())
      .def("__len__", [](py::handle b) { return get(b).value.size(); }, "The number of arms.")
      .def_property_readonly("n_arms", [](py::handle b) { return get(b).value.size(); }, "The number of arms.")
      .def_property_readonly("n_bits", [](py::handle) { return kStateBits; }, "Bits in a state: 246.")
      .def_property_readonly("physics",
                             [](py::handle b) { return std::string(physics_name(get(b).value.params().physics)); },
                             "'eigen' or 'ode' (the same for every arm).")
      .def_property_readonly("params", [](py::handle b) { return get(b).value.params(); },
                             "A copy of the parameters (the same for every arm).")
      .def(
          "reset",
          [](py::handle b, const py::object& seeds) {
            GuardedBatch& g = get(b);
            std::vector<ArmState> states;
            const bool given = !seeds.is_none();
            const std::vector<std::uint64_t> s = given ? to_seeds(seeds, "seeds") : std::vector<std::uint64_t>{};
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(g.mutex);
              if (given)
                g.value.reset(s, states);
              else
                g.value.reset(states);
            }
            return states_to_numpy(states);
          },
          py::arg("seeds") = py::none(),
          "Reset every arm (with new seeds, one per arm, else each arm's last seed); returns the (n, 246) states.")
      .def(
          "reset_arm",
          [](py::handle b, std::int64_t i, const becca_bindings::OptionalSeedArg& seed) {
            GuardedBatch& g = get(b);
            const bool given = !seed.is_none();
            const std::uint64_t s = given ? becca_bindings::to_seed(seed, "seed") : 0;
            ArmState state;
            {
              Locked lock(g.mutex);
              ArmWorld& arm = g.value.arm(arm_index(g.value, i));
              py::gil_scoped_release release;
              state = given ? arm.reset(s) : arm.reset();
            }
            py::array_t<bool> out(static_cast<py::ssize_t>(kStateBits));
            for (std::size_t k = 0; k < kStateBits; ++k) out.mutable_at(static_cast<py::ssize_t>(k)) = state[k];
            return out;
          },
          py::arg("arm"), py::arg("seed") = py::none(), "Reset one arm (with seed, else its last seed); returns its state.")
      .def(
          "step",
          [](py::handle b, const py::handle& commands) {
            GuardedBatch& g = get(b);
            const std::vector<CommandBits> c = to_commands(commands, g.value.size());
            std::vector<ArmState> states;
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(g.mutex);
              g.value.step(c, states);
            }
            return states_to_numpy(states);
          },
          py::arg("commands"),
          "One movement of every arm: commands (n, 16) command bits (or (n, 246) with only those set); returns the "
          "(n, 246) states. If an arm blows up, every other arm still moves, then SimulationError names it.")
      .def_property_readonly(
          "reached",
          becca_bindings::locked<ArmBatch>("ArmBatch", [](ArmBatch& batch) { return reached(batch); }),
          "(n,) bool: whether each arm's last movement ended within reach_tolerance of its target.")
      .def_property_readonly(
          "info",
          becca_bindings::locked<ArmBatch>("ArmBatch", [](ArmBatch& batch) { return infos(batch); }),
          "The last step of every arm as arrays with one row per arm: hand, elbow, joint_angles, joint_velocities, "
          "equilibrium, target (n, 2); target_index, reached, distance, iteration (n,).")
      .def(
          "arm_info",
          [](py::handle b, std::int64_t i) {
            GuardedBatch& g = get(b);
            Locked lock(g.mutex);
            return becca_bindings::arm_info_dict(g.value.arm(arm_index(g.value, i)).info());
          },
          py::arg("arm"), "ArmWorld.info of one arm.")
      .def(
          "set_task",
          [](py::handle b, const py::handle& targets, const py::object& arm) {
            GuardedBatch& g = get(b);
            const Targets t = becca_bindings::arm_targets(targets);
            Locked lock(g.mutex);
            if (arm.is_none())
              g.value.set_task(t);
            else
              g.value.arm(arm_index(g.value, arm.cast<std::int64_t>())).set_task(t);
          },
          py::arg("targets"), py::arg("arm") = py::none(),
          "Replace the task (list of (x, y) in m) of every arm, or of one arm; it starts at its first target.")
      .def_property_readonly(
          "target_index",
          [](py::handle b) {
            GuardedBatch& g = get(b);
            Locked lock(g.mutex);
            py::array_t<std::int64_t> out(static_cast<py::ssize_t>(g.value.size()));
            for (std::size_t i = 0; i < g.value.size(); ++i)
              out.mutable_at(static_cast<py::ssize_t>(i)) = static_cast<std::int64_t>(g.value.arm(i).task().target_index());
            return out;
          },
          "(n,) index of the target each arm's next step is judged against.")
      .def("__repr__", [](py::handle b) {
        GuardedBatch& g = get(b);
        return "<ArmBatch n_arms=" + std::to_string(g.value.size()) +
               " physics=" + physics_name(g.value.params().physics) + ">";
      });
}

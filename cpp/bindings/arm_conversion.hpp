// Conversions and locking shared by the arm bindings (bind_world.cpp, bind_arm_batch.cpp).
#pragma once

#include "becca/arm/arm_world.hpp"
#include "common.hpp"

#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <tuple>
#include <utility>

namespace becca_bindings {

namespace py = pybind11;

// A seed: a Python int in [0, 2**64) (TypeError for a non-integer, ValueError out of range,
// both naming `what`).
std::uint64_t to_seed(const py::handle& seed, const char* what);

// ArmParams from `params` (None or an ArmParams; TypeError otherwise) with keyword fields
// applied (ValueError naming an unknown or badly typed field).
becca::arm::ArmParams params_from(const py::object& params, const py::kwargs& kwargs);

// A method of an arm object bound by value as a Guarded<T> (ArmWorld, ArmBatch): runs
// f(T&, args...) under the object's mutex, taken without waiting with the GIL held (Locked).
// `what` names the class for an instance made by __new__ alone (TypeError).
template <class T, class F, class L, class R, class S, class... A>
auto locked_method(const char* what, F f, R (L::*)(S, A...) const) {
  return [what, f](py::handle self, A... args) -> R {
    Guarded<T>& g = initialised<Guarded<T>>(self, what);
    Locked lock(g.mutex);
    return f(g.value, std::forward<A>(args)...);
  };
}
template <class T, class F>
auto locked(const char* what, F f) {
  return locked_method<T>(what, f, &F::operator());
}

// The fields of StepInfo as Python sees them, in order: ArmWorld.info (one value each) and
// ArmBatch.info (one row per arm) are both built from this list.
inline const auto& step_info_fields() {
  using I = becca::arm::StepInfo;
  static const auto fields = std::make_tuple(
      std::pair{"hand", &I::hand}, std::pair{"elbow", &I::elbow}, std::pair{"joint_angles", &I::joint_angles},
      std::pair{"joint_velocities", &I::joint_velocities}, std::pair{"equilibrium", &I::equilibrium},
      std::pair{"target", &I::target}, std::pair{"target_index", &I::target_index}, std::pair{"reached", &I::reached},
      std::pair{"distance", &I::distance}, std::pair{"iteration", &I::iteration});
  return fields;
}

py::dict arm_info_dict(const becca::arm::StepInfo& info);
becca::arm::Targets arm_targets(const py::handle& targets);
py::tuple arm_targets_tuple(const becca::arm::Targets& targets);

}  // namespace becca_bindings

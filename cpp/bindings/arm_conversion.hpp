// Conversions and locking shared by the arm bindings (bind_world.cpp, bind_arm_batch.cpp).
#pragma once

#include "becca/arm/arm_world.hpp"

#include <pybind11/pybind11.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <typeinfo>

namespace becca_bindings {

namespace py = pybind11;

// A seed: a Python int in [0, 2**64) (TypeError for a non-integer, ValueError out of range,
// both naming `what`).
std::uint64_t to_seed(const py::handle& seed, const char* what);

// ArmParams from `params` (None or an ArmParams; TypeError otherwise) with keyword fields
// applied (ValueError naming an unknown or badly typed field).
becca::arm::ArmParams params_from(const py::object& params, const py::kwargs& kwargs);

// Takes `mutex` without waiting for it while holding the GIL: tries first, and if the mutex is
// busy releases the GIL while it waits. Construct it with the GIL held.
class Locked {
 public:
  explicit Locked(std::mutex& mutex);

 private:
  std::unique_lock<std::mutex> lock_;
};

// The C++ object of `self`, an instance of a bound class T. An instance made by
// T.__new__(T) without __init__ holds uninitialised memory: TypeError naming `what` instead.
template <class T>
T& initialised(py::handle self, const char* what) {
  auto* inst = reinterpret_cast<py::detail::instance*>(self.ptr());
  const py::detail::type_info* type = py::detail::get_type_info(typeid(T));
  if (!type || !py::isinstance(self, py::handle(reinterpret_cast<PyObject*>(type->type))))
    throw py::type_error(std::string(what) + ": expected a " + what);
  auto vh = inst->get_value_and_holder(type);
  if (!vh.holder_constructed())
    throw py::type_error(std::string(what) + " was never initialised (made with __new__?); create it with bc." + what +
                         "(...)");
  return *static_cast<T*>(vh.value_ptr());
}

py::dict arm_info_dict(const becca::arm::StepInfo& info);
becca::arm::Targets arm_targets(const py::handle& targets);
py::tuple arm_targets_tuple(const becca::arm::Targets& targets);

}  // namespace becca_bindings

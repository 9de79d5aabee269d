// Conversions and locking shared by the arm bindings (bind_world.cpp, bind_arm_batch.cpp).
#pragma once

#include "becca/arm_world.hpp"

#include <pybind11/pybind11.h>

#include <cstdint>
#include <mutex>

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

py::dict arm_info_dict(const becca::arm::StepInfo& info);
becca::arm::Targets arm_targets(const py::handle& targets);
py::tuple arm_targets_tuple(const becca::arm::Targets& targets);

}  // namespace becca_bindings

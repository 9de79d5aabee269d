// The arm's geometry for Python: forward kinematics over arrays of joint angles and the
// equilibrium increment of each command bit, both computed by the C++ world's own functions
// (becca::arm::forward_kinematics, ArmWorld::command_increment), so Python never re-derives
// them. Pure functions of an ArmParams: no shared state, safe from any thread.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "becca/arm/arm_params.hpp"
#include "becca/arm/arm_world.hpp"
#include "becca/arm/sensor_layout.hpp"

#include <string>

namespace py = pybind11;

namespace {

using becca::arm::ArmParams;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> hand_positions(const ArmParams& params, const DoubleArray& shoulder, const DoubleArray& elbow) {
  if (shoulder.ndim() != 1 || elbow.ndim() != 1 || shoulder.shape(0) != elbow.shape(0)) {
    throw py::value_error("shoulder, elbow: expected two 1-D arrays of the same length (rad), got shapes of " +
                          std::to_string(shoulder.ndim()) + " and " + std::to_string(elbow.ndim()) +
                          " dimensions");
  }
  const py::ssize_t n = shoulder.shape(0);
  py::array_t<double> out({py::ssize_t{2}, n});
  auto s = shoulder.unchecked<1>();
  auto e = elbow.unchecked<1>();
  auto o = out.mutable_unchecked<2>();
  {
    py::gil_scoped_release release;  // reads only the copies above
    for (py::ssize_t i = 0; i < n; ++i) {
      const auto k = becca::arm::forward_kinematics(params, Eigen::Vector2d(s(i), e(i)));
      o(0, i) = k.hand.x();
      o(1, i) = k.hand.y();
    }
  }
  return out;
}

py::array_t<double> command_increments(const ArmParams& params) {
  // The world's own rule, asked once per command bit (the world validates params).
  const becca::arm::ArmWorld world(0, params);
  py::array_t<double> out({static_cast<py::ssize_t>(becca::arm::kCommandBits), py::ssize_t{2}});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t bit = 0; bit < becca::arm::kCommandBits; ++bit) {
    becca::arm::CommandBits command;
    command.set(bit);
    const Eigen::Vector2d d = world.command_increment(command);
    o(bit, 0) = d.x();
    o(bit, 1) = d.y();
  }
  return out;
}

}  // namespace

void bind_arm_geometry(py::module_& m) {
  m.def("arm_hand_positions", &hand_positions, py::arg("params"), py::arg("shoulder"), py::arg("elbow"),
        "Hand centres (m, body frame) for joint angles (rad): shoulder and elbow are 1-D arrays of one "
        "length n; returns a (2, n) array (x, y). The world's forward kinematics (arm_world.hpp).");
  m.def("arm_command_increments", &command_increments, py::arg("params"),
        "Equilibrium increment (rad; shoulder, elbow) each command bit asks for, before clamping: a "
        "(16, 2) array, row i for command bit i (ArmWorld::command_increment).");
}

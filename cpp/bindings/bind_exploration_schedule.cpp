// ExplorationSchedule: becca::agent::ExplorationSchedule (exploration_schedule.hpp) for Python.
// Its defaults and checks are the C++ struct's; the Python Planner still uses its own
// bc.ExplorationSchedule (planner.py), which this one reproduces bit for bit (issue 34's port).
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>

#include "becca/agent/exploration_schedule.hpp"
#include "common.hpp"

namespace py = pybind11;

namespace {

using becca::agent::ExplorationSchedule;
using becca_bindings::held;

std::shared_ptr<ExplorationSchedule> validated(const ExplorationSchedule& schedule) {
  schedule.validate();  // std::invalid_argument naming the field: a ValueError
  return std::make_shared<ExplorationSchedule>(schedule);
}

}  // namespace

void bind_exploration_schedule(py::module_& m) {
  const ExplorationSchedule defaults;
  py::class_<ExplorationSchedule, std::shared_ptr<ExplorationSchedule>>(
      m, "ExplorationSchedule",
      "The Planner's exploration schedule in C++ (becca::agent::ExplorationSchedule): the probability\n"
      "of exploring although a good plan exists, end + (start - end) * 0.5 ** (step / half_life).\n"
      "Gives bc.ExplorationSchedule's numbers bit for bit; the C++ Planner's schedule.")
      .def(py::init([](double start, double end, double half_life) {
             return validated(ExplorationSchedule{start, end, half_life});
           }),
           py::arg("start") = defaults.start, py::arg("end") = defaults.end, py::arg("half_life") = defaults.half_life,
           "start, end: probabilities in [0, 1]; half_life: steps, finite and > 0 (else ValueError).")
      .def_static("constant", [](double epsilon) { return validated(ExplorationSchedule::constant(epsilon)); },
                  py::arg("epsilon"), "A schedule that is `epsilon` at every step.")
      .def("__call__", held([](const ExplorationSchedule& s, std::uint64_t step) { return s(step); }), py::arg("step"),
           "The exploration probability at decision number `step` (0-based, an int >= 0).")
      .def_property_readonly("start", held([](const ExplorationSchedule& s) { return s.start; }),
                             "Exploration probability at step 0.")
      .def_property_readonly("end", held([](const ExplorationSchedule& s) { return s.end; }),
                             "Long-run exploration probability.")
      .def_property_readonly("half_life", held([](const ExplorationSchedule& s) { return s.half_life; }),
                             "Steps for the distance to `end` to halve.")
      .def(py::pickle(held([](const ExplorationSchedule& s) { return py::make_tuple(s.start, s.end, s.half_life); }),
                      [](const py::tuple& state) {
                        if (state.size() != 3) throw py::value_error("ExplorationSchedule: expected (start, end, half_life)");
                        return validated(ExplorationSchedule{state[0].cast<double>(), state[1].cast<double>(),
                                                             state[2].cast<double>()});
                      }),
           py::arg("state"), "Pickles as (start, end, half_life).")
      .def("__repr__", held([](const ExplorationSchedule& s) { return s.repr(); }));
}

// Python binding of Goal (goal.hpp holds the class).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "goal.hpp"

namespace py = pybind11;
using namespace becca_bindings;

void bind_goal(py::module_& m) {
  py::class_<PyGoal, std::shared_ptr<PyGoal>>(
      m, "Goal",
      "A goal: one or more masks over the state bits; a state satisfies it when any mask is a\n"
      "subset of the state (every bit of that mask is set).")
      .def(py::init<const py::object&>(), py::arg("masks"),
           "Goal(masks): a list of 1-D 0/1 arrays of one length n_bits (1..1024), a 2-D array\n"
           "(n_masks, n_bits), or a single 1-D mask. Each mask needs at least one bit set.")
      .def_property_readonly("n_bits", held(&PyGoal::n_bits), "Bits per mask.")
      .def_property_readonly("masks", held(&PyGoal::masks), "The masks as a (n_masks, n_bits) bool array (a copy).")
      .def("satisfied", held(&PyGoal::satisfied), py::arg("state"), "Whether any mask is a subset of `state`.")
      .def("__len__", held(&PyGoal::n_masks), "Number of masks.")
      .def(py::pickle(held([](const PyGoal& g) { return g.masks(); }),
                      [](const py::object& masks) { return std::make_shared<PyGoal>(masks); }),
           py::arg("state"), "Pickles as its masks (so copy.deepcopy and multiprocessing work).")
      .def("__repr__", held([](const PyGoal& g) {
        return "Goal(n_masks=" + std::to_string(g.n_masks()) + ", n_bits=" + std::to_string(g.n_bits()) + ")";
      }));
}

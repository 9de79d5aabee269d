// The compiled module becca_cpp._core. It only translates between numpy/Python and the C++
// library; all behaviour lives in cpp/include/becca/{core,arm} and cpp/src/{core,arm}.
#include <pybind11/pybind11.h>

namespace py = pybind11;

void bind_engine(py::module_& m);  // bind_engine.cpp: Goal, SequenceLibrary, Engine
void bind_world(py::module_& m);   // bind_world.cpp: ArmWorld, its parameters and layout
void bind_arm_batch(py::module_& m);  // bind_arm_batch.cpp: ArmBatch, many arms per call
void bind_bit_statistics(py::module_& m);  // bind_bit_statistics.cpp: BitStatistics

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of becca_cpp: the S-Learning Engine and the simulated arm world";
  m.attr("__version__") = BECCA_VERSION;
  bind_engine(m);
  bind_world(m);
  bind_arm_batch(m);
  bind_bit_statistics(m);
}

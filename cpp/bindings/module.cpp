// The compiled module becca_cpp._core. It only translates between numpy/Python and the C++
// library; all behaviour lives in cpp/include/becca/{core,arm,agent} and cpp/src/{core,arm,agent}.
// One file per bound concept; the order below registers each type before a signature names it.
#include <pybind11/pybind11.h>

#include <exception>
#include <string>

#include "becca/core/persistence.hpp"
#include "common.hpp"

namespace py = pybind11;

void bind_params(py::module_& m);       // bind_params.cpp: LearningParams, RecordingParams, ChainLimits, limits
void bind_goal(py::module_& m);         // bind_goal.cpp: Goal
void bind_library(py::module_& m);      // bind_library.cpp: SequenceLibrary, SequenceInfo, Plan, Chain
void bind_engine(py::module_& m);       // bind_engine.cpp: Engine
void bind_persistence(py::module_& m);  // bind_persistence.cpp: save/load/bytes/pickle of both
void bind_bit_statistics(py::module_& m);  // bind_bit_statistics.cpp: BitStatistics
void bind_world(py::module_& m);        // bind_world.cpp: ArmWorld, its parameters and layout
void bind_arm_batch(py::module_& m);    // bind_arm_batch.cpp: ArmBatch, many arms per call
void bind_arm_geometry(py::module_& m);  // bind_arm_geometry.cpp: arm kinematics, command increments
void bind_random(py::module_& m);       // bind_random.cpp: PCG64Random, numpy's generator in C++
void bind_exploration_schedule(py::module_& m);  // bind_exploration_schedule.cpp: the Planner's schedule
void bind_context_projection(py::module_& m);    // bind_context_projection.cpp: the Agent's context_mask
void bind_coarse_record_view(py::module_& m);    // bind_coarse_record_view.cpp: the Agent's coarse_record_view
void bind_learned_projection(py::module_& m);    // bind_learned_projection.cpp: the Agent's learned_context
void bind_goal_replay(py::module_& m);           // bind_goal_replay.cpp: the Agent's goal_replay
void bind_planner(py::module_& m);      // bind_planner.cpp: Planner, the built-in Planner's rule
void bind_agent(py::module_& m);        // bind_agent.cpp: NativeAgent, the Agent in C++
void bind_saved_states(py::module_& m);  // bind_agent.cpp: the parts' saved states, opaque (first: signatures name them)

namespace {

// pickle protocols 0 and 1 reduce an object through copyreg, which makes a bare instance of its
// base class; for a pybind11 class that throws inside the interpreter's allocation and ends the
// process. Every class of the module therefore reduces as protocol 2 does: the pickle that
// protocol 2 writes (or its TypeError for a class that cannot be pickled).
void guard_old_pickle_protocols(py::module_& m) {
  const py::object object_reduce_ex = py::module_::import("builtins").attr("object").attr("__reduce_ex__");
  const std::string module_name = py::str(m.attr("__name__"));
  for (const auto& item : m.attr("__dict__").cast<py::dict>()) {
    const py::handle value = item.second;
    if (!py::isinstance<py::type>(value) || !py::hasattr(value, "__module__")) continue;
    if (py::str(value.attr("__module__")).cast<std::string>() != module_name) continue;
    if (!PyObject_IsSubclass(value.ptr(), reinterpret_cast<PyObject*>(py::detail::get_internals().instance_base)))
      continue;  // not a pybind11 class (an exception type)
    py::setattr(value, "__reduce_ex__", py::cpp_function(
        [object_reduce_ex](py::handle self, int protocol) { return object_reduce_ex(self, protocol < 2 ? 2 : protocol); },
        py::is_method(value), py::arg("protocol"),
        "Reduce for pickle as protocol 2 does, whatever the protocol (0 and 1 would abort)."));
  }
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of becca_cpp: the S-Learning Engine and the simulated arm world";
  m.attr("__version__") = BECCA_VERSION;
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const becca::FormatError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const becca::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const py::cast_error& e) {
      // A method called on an object made with __new__ alone (see held()); other cast errors
      // stay RuntimeError, as pybind11 makes them.
      const std::string what = e.what();
      if (what.rfind("Unable to cast from non-held to held instance", 0) == 0)
        PyErr_SetString(PyExc_TypeError, becca_bindings::kUninitialisedMessage);
      else
        PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  bind_saved_states(m);
  bind_params(m);
  bind_goal(m);
  bind_library(m);
  bind_engine(m);
  bind_persistence(m);
  bind_bit_statistics(m);
  bind_world(m);
  bind_arm_batch(m);
  bind_arm_geometry(m);
  bind_random(m);
  bind_exploration_schedule(m);
  bind_context_projection(m);
  bind_coarse_record_view(m);
  bind_learned_projection(m);
  bind_goal_replay(m);
  bind_planner(m);
  bind_agent(m);
  guard_old_pickle_protocols(m);
}

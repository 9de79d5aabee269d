// CoarseRecordingView: becca::agent::CoarseRecordingView (coarse_record_view.hpp) for Python,
// the Agent's coarse_record_view step. The binding translates: the rule dict to and from
// CoarseRecordViewConfig (with the Python Agent's checks and messages, rule.hpp), the states
// from NumPy. Its bit-pair counts are a bc.CoActivation (shared with the goal replay); the
// view's hooks run in C++ with the GIL released, holding the counts' mutex and the engine's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <mutex>
#include <string>

#include "becca/agent/coarse_record_view.hpp"
#include "py_co_activation.hpp"
#include "py_coarse_record_view.hpp"
#include "checked.hpp"
#include "common.hpp"
#include "library.hpp"
#include "rule.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;

namespace {

using becca_bindings::PyCoarseRecordingView;
using becca_bindings::coarse_rule_dict;
using becca_bindings::coarse_rule_from_dict;
using becca::agent::CoarseRecordViewConfig;

}  // namespace

void bind_coarse_record_view(py::module_& m) {
  using becca_bindings::checked;
  constexpr const char* kName = "CoarseRecordingView";
  py::class_<PyCoarseRecordingView> c(
      m, "CoarseRecordingView",
      "The coarse recording view (the Agent's coarse_record_view; docs/algorithm.md, \"Coarse recording\n"
      "view\"), in C++ (becca::agent::CoarseRecordingView): counts the bit pairs of every state (counts, a\n"
      "CoActivation) and at steps first_update x 2**k sets the engine's recording view to the non-command\n"
      "bits that refine no coarser bit, unless held (by a goal replay with hold_view).");
  c.def(py::init<const py::dict&, std::int64_t, const py::handle&, const py::object&>(), py::arg("rule"),
           py::arg("n_bits"), py::arg("command_mask"), py::arg("counts") = py::none(),
           "rule: a dict of the keys of default_rule() (missing ones take its values; ValueError naming the key\n"
           "otherwise); counts: the CoActivation to count in (None: a new one).")
      .def_static("default_rule", [] { return coarse_rule_dict(CoarseRecordViewConfig{}); },
                  "The rule's keys and defaults (the \"learned\" preset's rule), as a dict.")
      .def_static("checked_rule", [](const py::dict& value) { return coarse_rule_dict(coarse_rule_from_dict(value)); }, py::arg("rule"),
                  "`rule` over default_rule(), checked (ValueError naming the key), as a new dict.")
      .def_property_readonly("rule", checked(kName, [](const PyCoarseRecordingView& v) { return coarse_rule_dict(v.core().config()); }),
                             "The rule in effect (a new dict).")
      .def_property_readonly("n_bits", checked(kName, [](const PyCoarseRecordingView& v) { return v.core().n_bits(); }),
                             "Bits per state.")
      .def_property_readonly("counts", checked(kName, &PyCoarseRecordingView::counts), "The bit-pair counts (a CoActivation).")
      .def_property("held", checked(kName, &PyCoarseRecordingView::held),
                    py::cpp_function(checked(kName, [](PyCoarseRecordingView& v, bool held) { v.set_held(held); }), py::is_method(c),
                                     py::arg("held")),
                    "True while a goal replay holds the engine's view (updates are skipped).")
      .def("due", checked(kName, [](const PyCoarseRecordingView& v, std::uint64_t steps) { return v.core().due(steps); }),
           py::arg("steps"), "True at the steps where the view is recomputed: first_update x 2**k.")
      .def("before_observe", checked(kName, &PyCoarseRecordingView::before_observe), py::arg("state"), py::arg("engine"),
           py::arg("steps"),
           "Counts `state`'s bit pairs; at a due step (the agent's step count), unless held, sets the engine's\n"
           "recording view (update).")
      .def("update", checked(kName, &PyCoarseRecordingView::update), py::arg("engine"),
           "Sets the engine's recording view to the coarse view of the counts (first element: the view; the\n"
           "others: the view and the command bits), or with only_if_refined back to whole states when it\n"
           "leaves out no bit. Nothing if the view is empty or already set.")
      .def("__repr__", checked(kName, [](const PyCoarseRecordingView& v) {
        return "CoarseRecordingView(n_bits=" + std::to_string(v.core().n_bits()) + ")";
      }));
}

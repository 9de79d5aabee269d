// ContextProjection: becca::agent::ContextProjection (context_projection.hpp) for Python, the
// Agent's context_mask step. The binding translates: the mask from NumPy, the event from its
// name; the tails are added in C++ with the GIL released and the engine's mutex held.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <mutex>
#include <string>

#include "becca/agent/context_projection.hpp"
#include "checked.hpp"
#include "common.hpp"
#include "library.hpp"
#include "state_conversion.hpp"

namespace py = pybind11;

namespace {

using becca_bindings::kMaxBits;
using Core = becca::agent::ContextProjection<kMaxBits>;

Core make(std::int64_t n_bits, const py::handle& mask) {
  const std::size_t n = becca_bindings::checked_n_bits(n_bits);
  return Core(n, becca_bindings::to_bitset<kMaxBits>(mask, n, "context_mask"));
}

}  // namespace

void bind_context_projection(py::module_& m) {
  using becca_bindings::checked;
  constexpr const char* kName = "ContextProjection";
  py::class_<Core> c(m, "ContextProjection",
                   "The context projection (the Agent's context_mask; docs/agent.md, \"Context projection\"), in C++\n"
                   "(becca::agent::ContextProjection): when the engine stores a goal-reaching history, every tail of it\n"
                   "goes to the library with its first element reduced to the mask's bits (an empty one is left out).");
  c.def(py::init(&make), py::arg("n_bits"), py::arg("mask"),
           "n_bits: 1..MAX_BITS; mask: a bool array of n_bits with a bit set (else ValueError).")
      .def_property_readonly("n_bits", checked(kName, &Core::n_bits), "Bits per state.")
      .def_property_readonly(
          "events", checked(kName, [](const Core&) { return py::make_tuple("stored"); }),
          "The engine events after_observe acts on: (\"stored\",).")
      .def_property_readonly(
          "mask",
          checked(kName,
                  [](const Core& c) {
                    auto a = becca_bindings::to_numpy<kMaxBits>(c.mask(), c.n_bits());
                    a.attr("setflags")(py::arg("write") = false);
                    return a;
                  }),
          "The context bits (a read-only bool array of n_bits).")
      .def(
          "after_observe",
          checked(kName, [](const Core& c, const becca_bindings::PyEngine& engine, const py::handle& event) -> std::size_t {
            if (!py::isinstance<py::str>(event) || event.cast<std::string>() != "stored") return 0;
            return engine.visit([&](const auto& slot) {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(slot.mutex());
              return c.after_observe(slot.engine(), becca::Event::stored);
            });
          }),
          py::arg("engine"), py::arg("event"),
          "After engine.observe returned `event`: on \"stored\", adds the projected tails of the engine's\n"
          "history to its library. Returns how many were passed to add (0 for any other event). ValueError if\n"
          "the engine's n_bits differs.")
      .def("__repr__", checked(kName, [](const Core& c) {
        return "ContextProjection(n_bits=" + std::to_string(c.n_bits()) + ", bits=" + std::to_string(c.mask().count()) +
               ")";
      }));
}

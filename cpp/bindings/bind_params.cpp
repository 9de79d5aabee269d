// Python classes of the engine's parameter structs (LearningParams, RecordingParams,
// ChainLimits), each driven by its field table (params.hpp), and the limits as module
// constants. The structs' validate() is the only check of the values.
#include <pybind11/pybind11.h>

#include "becca/core/sequence_library.hpp"
#include "common.hpp"
#include "params.hpp"

namespace py = pybind11;
using namespace becca_bindings;

void bind_params(py::module_& m) {
  m.attr("MAX_BITS") = kMaxBits;
  m.attr("MAX_SEQUENCE_LENGTH") = becca::kMaxSequenceLength;

  bind_table(m, "LearningParams", learning_table(),
             "Parameters of the learning rules of a SequenceLibrary or Engine (docs/algorithm.md). The\n"
             "constructors of both take these fields as keyword arguments.");
  bind_table(m, "RecordingParams", recording_table(),
             "Parameters of an Engine's continual recording (docs/algorithm.md, \"Continual recording\").\n"
             "Engine() takes these fields as keyword arguments.");
  bind_table(m, "ChainLimits", chain_table(),
             "Bounds of one chain search (docs/algorithm.md, \"Chained plans\"). The chains() methods\n"
             "take these fields as keyword arguments.");
}

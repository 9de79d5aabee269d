// numpy's PCG64 state dict (Generator.bit_generator.state) to and from becca::agent's PCG64
// state, for the bindings that hold a PCG64 (bind_random.cpp's PCG64Random, bind_agent.cpp's
// NativeAgent.rng_state). Defined in bind_random.cpp.
#pragma once

#include <pybind11/pybind11.h>

#include "becca/agent/random.hpp"

namespace becca_bindings {

// {"bit_generator": "PCG64", "state": {"state": int, "inc": int}, "has_uint32": 0/1, "uinteger": int}
pybind11::dict pcg64_state_dict(const becca::agent::PCG64& generator);
// The same dict as a PCG64State; TypeError / ValueError naming the key for anything else.
becca::agent::PCG64State pcg64_state_from_dict(pybind11::handle value);

}  // namespace becca_bindings

// Plans and chains as Python snapshots (Plan, Chain): what SequenceLibrary.plans/chains and
// the same Engine methods return. Bound in bind_library.cpp.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <vector>

#include "becca/core/chain_search.hpp"
#include "becca/core/sequence_library.hpp"
#include "state_conversion.hpp"

namespace becca_bindings {

// --- Plans ---------------------------------------------------------------------------------

struct PyPlan {
  std::int64_t id;
  std::int64_t steps_to_goal;
  bool reaches_goal;
  double weight;
  std::int64_t length;
  std::int64_t uses, successes, failures;
  py::array_t<bool> next_state;
};

template <std::size_t W>
py::list plans_to_python(const std::vector<becca::Plan<W>>& plans, std::size_t n_bits) {
  py::list out;
  for (const auto& p : plans) {
    out.append(PyPlan{static_cast<std::int64_t>(p.id), static_cast<std::int64_t>(p.steps_to_goal), p.reaches_goal,
                      p.weight, static_cast<std::int64_t>(p.length), static_cast<std::int64_t>(p.uses),
                      static_cast<std::int64_t>(p.successes), static_cast<std::int64_t>(p.failures),
                      to_numpy<W>(p.next_state, n_bits)});
  }
  return out;
}

template <std::size_t W>
py::dict plans_to_table(const std::vector<becca::Plan<W>>& plans) {
  const auto n = static_cast<py::ssize_t>(plans.size());
  py::array_t<std::int64_t> id(n), steps(n), length(n), uses(n), successes(n), failures(n);
  py::array_t<bool> reaches(n);
  py::array_t<double> weight(n);
  auto wid = id.mutable_unchecked<1>(), wsteps = steps.mutable_unchecked<1>(), wlen = length.mutable_unchecked<1>(),
       wuses = uses.mutable_unchecked<1>(), wsucc = successes.mutable_unchecked<1>(),
       wfail = failures.mutable_unchecked<1>();
  auto wreach = reaches.mutable_unchecked<1>();
  auto wweight = weight.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& p = plans[static_cast<std::size_t>(i)];
    wid(i) = static_cast<std::int64_t>(p.id);
    wsteps(i) = static_cast<std::int64_t>(p.steps_to_goal);
    wreach(i) = p.reaches_goal;
    wweight(i) = p.weight;
    wlen(i) = static_cast<std::int64_t>(p.length);
    wuses(i) = static_cast<std::int64_t>(p.uses);
    wsucc(i) = static_cast<std::int64_t>(p.successes);
    wfail(i) = static_cast<std::int64_t>(p.failures);
  }
  py::dict d;
  d["id"] = id;
  d["steps_to_goal"] = steps;
  d["reaches_goal"] = reaches;
  d["weight"] = weight;
  d["length"] = length;
  d["uses"] = uses;
  d["successes"] = successes;
  d["failures"] = failures;
  return d;
}

// --- Chains --------------------------------------------------------------------------------

struct PyChain {
  std::vector<std::int64_t> ids;
  std::vector<std::int64_t> hop_steps;
  std::int64_t steps_to_goal;
  double reliability;
  py::array_t<bool> junctions;  // (hops - 1, n_bits)
  py::array_t<bool> next_state;
};

template <std::size_t W>
py::list chains_to_python(const std::vector<becca::Chain<W>>& chains, std::size_t n_bits) {
  py::list out;
  for (const auto& c : chains) {
    PyChain p;
    p.ids.assign(c.ids.begin(), c.ids.end());
    p.hop_steps.assign(c.hop_steps.begin(), c.hop_steps.end());
    p.steps_to_goal = static_cast<std::int64_t>(c.steps_to_goal);
    p.reliability = c.reliability;
    p.junctions = states_to_numpy<W>(c.junctions, n_bits);
    p.next_state = to_numpy<W>(c.next_state, n_bits);
    out.append(std::move(p));
  }
  return out;
}

}  // namespace becca_bindings

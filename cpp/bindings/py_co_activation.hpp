// bc.CoActivation's binding class (bind_bit_statistics.cpp binds it), in a header because the
// agent's transforms share its counts (bind_coarse_record_view.cpp). And the set_state field
// readers both use.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "becca/core/co_activation.hpp"
#include "common.hpp"
#include "saved_conversion.hpp"
#include "state_conversion.hpp"

namespace becca_bindings {

namespace py = pybind11;

// An integer field of a set_state dict: an int (or an object with __index__, e.g. a numpy int)
// that fits in int64; anything else (a float, a string, a huge int) raises ValueError.
inline std::int64_t int_field(const py::dict& d, const char* key, const char* owner) {
  py::object value = d[key];
  if (py::isinstance<py::bool_>(value))
    throw py::value_error(std::string(owner) + ".set_state: '" + key + "' must be an int, got a bool");
  PyObject* index = PyNumber_Index(value.ptr());
  if (!index) {
    PyErr_Clear();
    throw py::value_error(std::string(owner) + ".set_state: '" + key + "' must be an int, got " +
                          py::repr(value).cast<std::string>());
  }
  const long long out = PyLong_AsLongLong(index);
  Py_DECREF(index);
  if (out == -1 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(std::string(owner) + ".set_state: '" + key + "' is out of range");
  }
  return out;
}

// A counts array of a set_state dict, as int64: refused unless its dtype is an integer type (a
// float array would be cut down to integers without a word).
inline py::array_t<std::int64_t> int_array_field(const py::dict& d, const char* key, const char* owner) {
  py::array a = py::array::ensure(d[key]);
  if (!a || (a.dtype().kind() != 'i' && a.dtype().kind() != 'u'))
    throw py::value_error(std::string(owner) + ".set_state: '" + key + "' must be an array of integer counts");
  return py::array_t<std::int64_t, py::array::forcecast>::ensure(a);
}

class PyCoActivation {
  using State = becca::State<kMaxBits>;

 public:
  explicit PyCoActivation(std::int64_t n_bits) : counts_(becca_bindings::checked_n_bits(n_bits)) {}

  std::size_t n_bits() const { return counts_.n_bits(); }

  void observe(const py::handle& state) {
    const State s = to_bitset<kMaxBits>(state, n_bits(), "state");
    std::lock_guard<std::mutex> lock(mutex_);
    counts_.observe(s);
  }

  std::uint64_t states() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return counts_.states();
  }

  py::array_t<std::uint64_t> pairs() const {
    const auto n = static_cast<py::ssize_t>(n_bits());
    py::array_t<std::uint64_t> out({n, n});
    std::lock_guard<std::mutex> lock(mutex_);
    std::copy(counts_.pairs().begin(), counts_.pairs().end(), out.mutable_data());
    return out;
  }

  py::array_t<bool> coarse_view(const py::handle& exclude, std::int64_t min_support, double max_frequency,
                                bool require_cover) const {
    if (min_support < 1) throw py::value_error("min_support must be an int >= 1, got " + std::to_string(min_support));
    const State x = exclude.is_none() ? State{} : to_bitset<kMaxBits>(exclude, n_bits(), "exclude");
    State out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      try {
        out = counts_.coarse_view(x, static_cast<std::uint64_t>(min_support), max_frequency, require_cover);
      } catch (const std::invalid_argument& e) {
        throw py::value_error(e.what());
      }
    }
    return to_numpy<kMaxBits>(out, n_bits());
  }

  py::array_t<bool> one_hot_group(std::int64_t bit, const py::handle& exclude, std::int64_t node_budget) const {
    if (bit < 0 || bit >= static_cast<std::int64_t>(n_bits()))
      throw py::index_error("bit " + std::to_string(bit) + " out of range for n_bits = " + std::to_string(n_bits()));
    if (node_budget < 1) throw py::value_error("node_budget must be an int >= 1, got " + std::to_string(node_budget));
    const State x = exclude.is_none() ? State{} : to_bitset<kMaxBits>(exclude, n_bits(), "exclude");
    std::vector<std::size_t> group;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      group = counts_.one_hot_group(static_cast<std::size_t>(bit), x, static_cast<std::size_t>(node_budget));
    }
    State out;
    for (std::size_t b : group) out.set(b);
    return to_numpy<kMaxBits>(out, n_bits());
  }

  // The saved state (becca::CoActivationState) as a dict, one entry per field.
  py::dict get_state() const {
    becca::CoActivationState saved;
    {
      std::lock_guard<std::mutex> lock(mutex_);  // one lock: the total and the counters agree
      saved = counts_.saved();
    }
    py::dict d;
    d["n_bits"] = n_bits();
    d["states"] = static_cast<std::uint64_t>(saved.states);
    d["pairs"] = saved_to_numpy<std::uint64_t>(saved.pairs);
    return d;
  }

  // The saved state itself, to and from the C++ Agent's counts (bc.Agent's native path).
  becca::CoActivationState saved() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return counts_.saved();
  }
  void restore(const becca::CoActivationState& saved) {
    std::lock_guard<std::mutex> lock(mutex_);
    counts_.restore(saved);
  }

  // The dict back into a becca::CoActivationState (types only); CoActivation::restore()
  // checks the values.
  void set_state(const py::dict& d) {
    for (const char* key : {"n_bits", "states", "pairs"})
      if (!d.contains(key)) throw py::value_error(std::string("CoActivation.set_state: missing key '") + key + "'");
    becca::CoActivationState saved;
    saved.n_bits = int_field(d, "n_bits", "CoActivation");
    saved.states = int_field(d, "states", "CoActivation");
    saved.pairs = saved_from_numpy<std::int64_t>(int_array_field(d, "pairs", "CoActivation"));
    std::lock_guard<std::mutex> lock(mutex_);
    counts_.restore(saved);
  }

 public:
  // For the agent's transforms that share these counts (bind_coarse_record_view.cpp): the
  // counts and the mutex that guards them.
  becca::CoActivation<kMaxBits>& core() { return counts_; }
  const becca::CoActivation<kMaxBits>& core() const { return counts_; }
  std::mutex& mutex() const { return mutex_; }

 private:
  becca::CoActivation<kMaxBits> counts_;
  mutable std::mutex mutex_;
};


}  // namespace becca_bindings

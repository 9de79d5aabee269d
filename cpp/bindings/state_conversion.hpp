// Conversions between numpy arrays and std::bitset states, shared by the binding files.
// Validation happens here, at the boundary: a wrong shape, length or value raises ValueError.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <bitset>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace becca_bindings {

namespace py = pybind11;

// Reads a 1-D array of n_bits entries, each 0/1 (bool or any integer dtype; floats equal to
// 0.0/1.0 are accepted too), into a bitset. `what` names the argument in error messages.
template <std::size_t W>
std::bitset<W> to_bitset(const py::handle& obj, std::size_t n_bits, const char* what = "state") {
  auto arr = py::array::ensure(obj);
  if (!arr) {
    throw py::value_error(std::string(what) + ": expected a 1-D array of " + std::to_string(n_bits) +
                          " zeros and ones");
  }
  if (arr.ndim() != 1 || static_cast<std::size_t>(arr.shape(0)) != n_bits) {
    std::string shape = "(";
    for (py::ssize_t d = 0; d < arr.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(arr.shape(d));
    shape += arr.ndim() == 1 ? ",)" : ")";
    throw py::value_error(std::string(what) + ": expected a 1-D array of length " + std::to_string(n_bits) +
                          ", got shape " + shape);
  }
  std::bitset<W> bits;
  const char kind = arr.dtype().kind();
  if (kind == 'b') {
    auto a = py::array_t<bool, py::array::forcecast>::ensure(arr);
    auto r = a.unchecked<1>();
    for (std::size_t i = 0; i < n_bits; ++i)
      if (r(i)) bits.set(i);
    return bits;
  }
  if (kind == 'i' || kind == 'u' || kind == 'f') {
    auto a = py::array_t<double, py::array::forcecast>::ensure(arr);
    auto r = a.unchecked<1>();
    for (std::size_t i = 0; i < n_bits; ++i) {
      const double v = r(i);
      if (v == 1.0) {
        bits.set(i);
      } else if (v != 0.0) {
        throw py::value_error(std::string(what) + ": entries must be 0 or 1, got " + py::str(py::float_(v)).cast<std::string>() +
                              " at index " + std::to_string(i));
      }
    }
    return bits;
  }
  throw py::value_error(std::string(what) + ": expected a bool or integer array, got dtype " +
                        py::str(arr.dtype()).cast<std::string>());
}

// A fresh 1-D bool array holding bits [0, n_bits).
template <std::size_t W>
py::array_t<bool> to_numpy(const std::bitset<W>& bits, std::size_t n_bits) {
  py::array_t<bool> out(static_cast<py::ssize_t>(n_bits));
  auto w = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < n_bits; ++i) w(i) = bits[i];
  return out;
}

// Several states as a fresh (count, n_bits) bool array.
template <std::size_t W>
py::array_t<bool> states_to_numpy(const std::vector<std::bitset<W>>& states, std::size_t n_bits) {
  py::array_t<bool> out({static_cast<py::ssize_t>(states.size()), static_cast<py::ssize_t>(n_bits)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < states.size(); ++i)
    for (std::size_t b = 0; b < n_bits; ++b) w(i, b) = states[i][b];
  return out;
}

// Sequence ids as a fresh int64 array.
inline py::array_t<std::int64_t> ids_to_numpy(const std::vector<std::uint64_t>& ids) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(ids.size()));
  auto w = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < ids.size(); ++i) w(i) = static_cast<std::int64_t>(ids[i]);
  return out;
}

// Checks the number of states of a sequence before any of them is converted (a huge array
// must not cost its conversion before the length error).
inline void check_sequence_length(std::size_t count, std::size_t max_length) {
  if (count < 2 || count > max_length)
    throw py::value_error("a sequence needs 2 to " + std::to_string(max_length) + " states (max_length), got " +
                          std::to_string(count));
}

// A sequence of 2..max_length states from Python: a 2-D array (n_states, n_bits) or a
// list/tuple of 1-D arrays. Shape and length are checked before anything is converted.
template <std::size_t W>
std::vector<std::bitset<W>> states_from_python(const py::handle& obj, std::size_t n_bits, std::size_t max_length) {
  std::vector<std::bitset<W>> states;
  if (py::isinstance<py::array>(obj)) {
    auto arr = py::reinterpret_borrow<py::array>(obj);
    if (arr.ndim() != 2)
      throw py::value_error("states: expected a 2-D array (n_states, " + std::to_string(n_bits) + ") or a list of " +
                            "1-D arrays, got a " + std::to_string(arr.ndim()) + "-D array");
    check_sequence_length(static_cast<std::size_t>(arr.shape(0)), max_length);
    if (static_cast<std::size_t>(arr.shape(1)) != n_bits)
      throw py::value_error("states: expected a 2-D array (n_states, " + std::to_string(n_bits) + "), got shape (" +
                            std::to_string(arr.shape(0)) + ", " + std::to_string(arr.shape(1)) + ")");
    for (py::ssize_t i = 0; i < arr.shape(0); ++i) {
      const std::string what = "states[" + std::to_string(i) + "]";
      states.push_back(to_bitset<W>(arr[py::int_(i)], n_bits, what.c_str()));
    }
    return states;
  }
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj))
    throw py::value_error("states: expected a list of 1-D arrays of length " + std::to_string(n_bits) +
                          " or a 2-D array (n_states, " + std::to_string(n_bits) + "), got " +
                          py::str(py::type::handle_of(obj)).cast<std::string>());
  auto seq = py::reinterpret_borrow<py::sequence>(obj);
  check_sequence_length(seq.size(), max_length);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const std::string what = "states[" + std::to_string(i) + "]";
    states.push_back(to_bitset<W>(seq[i], n_bits, what.c_str()));
  }
  return states;
}

// A 1-D array of `count` flags (bool, or integers / floats equal to 0 or 1).
inline std::vector<bool> to_bools(const py::handle& obj, std::size_t count, const char* what) {
  auto arr = py::array::ensure(obj);
  if (!arr || arr.ndim() != 1 || static_cast<std::size_t>(arr.shape(0)) != count)
    throw py::value_error(std::string(what) + ": expected a 1-D array of " + std::to_string(count) + " flags");
  const char kind = arr.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f')
    throw py::value_error(std::string(what) + ": expected a bool or integer array, got dtype " +
                          py::str(arr.dtype()).cast<std::string>());
  auto a = py::array_t<double, py::array::forcecast>::ensure(arr);
  auto r = a.unchecked<1>();
  std::vector<bool> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double v = r(static_cast<py::ssize_t>(i));
    if (v != 0.0 && v != 1.0)
      throw py::value_error(std::string(what) + ": entries must be 0 or 1, got " +
                            py::str(py::float_(v)).cast<std::string>() + " at index " + std::to_string(i));
    out[i] = v == 1.0;
  }
  return out;
}

// A stream of states from Python: a 2-D array (n_states, n_bits) of 0/1 (bool, integer, or
// floats equal to 0.0/1.0), any number of rows, converted row by row without a Python object
// per row.
template <std::size_t W>
std::vector<std::bitset<W>> stream_from_python(const py::handle& obj, std::size_t n_bits, const char* what = "states") {
  auto arr = py::array::ensure(obj);
  if (!arr || arr.ndim() != 2 || static_cast<std::size_t>(arr.shape(1)) != n_bits)
    throw py::value_error(std::string(what) + ": expected a 2-D array (n_states, " + std::to_string(n_bits) +
                          ") of zeros and ones");
  const char kind = arr.dtype().kind();
  std::vector<std::bitset<W>> out(static_cast<std::size_t>(arr.shape(0)));
  if (kind == 'b') {
    auto a = py::array_t<bool, py::array::forcecast>::ensure(arr);
    auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < r.shape(0); ++i)
      for (std::size_t b = 0; b < n_bits; ++b)
        if (r(i, static_cast<py::ssize_t>(b))) out[static_cast<std::size_t>(i)].set(b);
    return out;
  }
  if (kind == 'i' || kind == 'u' || kind == 'f') {
    auto a = py::array_t<double, py::array::forcecast>::ensure(arr);
    auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < r.shape(0); ++i)
      for (std::size_t b = 0; b < n_bits; ++b) {
        const double v = r(i, static_cast<py::ssize_t>(b));
        if (v == 1.0) {
          out[static_cast<std::size_t>(i)].set(b);
        } else if (v != 0.0) {
          throw py::value_error(std::string(what) + ": entries must be 0 or 1, got " +
                                py::str(py::float_(v)).cast<std::string>() + " at [" + std::to_string(i) + ", " +
                                std::to_string(b) + "]");
        }
      }
    return out;
  }
  throw py::value_error(std::string(what) + ": expected a bool or integer array, got dtype " +
                        py::str(arr.dtype()).cast<std::string>());
}

}  // namespace becca_bindings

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

}  // namespace becca_bindings

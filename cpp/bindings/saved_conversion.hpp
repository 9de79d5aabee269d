// Saved states between C++ and Python: a becca::SavedArray to and from a NumPy array (shape and
// values copied, nothing checked: the parts' restore() check them in C++), and an int field.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "becca/core/saved_array.hpp"

namespace becca_bindings {

namespace py = pybind11;

// A NumPy array of dtype U holding `a` (its shape and values).
template <class U = void, class T>
auto saved_to_numpy(const becca::SavedArray<T>& a) {
  using V = std::conditional_t<std::is_void_v<U>, T, U>;
  std::vector<py::ssize_t> shape(a.shape.begin(), a.shape.end());
  py::array_t<V> out(shape);
  V* data = out.mutable_data();
  for (std::size_t i = 0; i < a.values.size(); ++i) data[i] = static_cast<V>(a.values[i]);
  return out;
}

// The shape and values (C order) of `a`, whatever its strides.
template <class T>
becca::SavedArray<T> saved_from_numpy(const py::array_t<T, py::array::forcecast>& a) {
  becca::SavedArray<T> out;
  for (py::ssize_t d = 0; d < a.ndim(); ++d) out.shape.push_back(static_cast<std::size_t>(a.shape(d)));
  const auto c = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  const T* data = c.data();
  out.values.assign(data, data + c.size());
  return out;
}

// An int (a Python int or an object with __index__, not a bool) that fits in int64, or nullopt.
inline std::optional<std::int64_t> int64_of(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return std::nullopt;
  PyObject* index = PyNumber_Index(value.ptr());
  if (!index) {
    PyErr_Clear();
    return std::nullopt;
  }
  const long long out = PyLong_AsLongLong(index);
  Py_DECREF(index);
  if (out == -1 && PyErr_Occurred()) {
    PyErr_Clear();
    return std::nullopt;
  }
  return out;
}

}  // namespace becca_bindings

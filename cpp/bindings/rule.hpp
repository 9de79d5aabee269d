// A rule dict from Python (the Agent's keywords learned_context, coarse_record_view,
// goal_replay ...) read into a becca::agent config struct, with the Python Agent's checks and
// messages: a key the rule does not have, an int that is not an int (a bool, a float) or out of
// range, a switch that is not True or False, a number out of range. Each is a ValueError naming
// the keyword and the key. The config's validate() then checks the values again (C++ callers).
#pragma once

#include <pybind11/pybind11.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace becca_bindings {

namespace py = pybind11;

// 2147483647 as Python's f"{n:,}" writes it: 2,147,483,647.
inline std::string with_commas(std::int64_t n) {
  std::string digits = std::to_string(n < 0 ? -n : n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return (n < 0 ? "-" : "") + out;
}

inline std::string repr_of(const py::handle& value) { return py::repr(value).cast<std::string>(); }

// ValueError naming the keys of `value` that are not in `allowed` (sorted by repr, as Python
// sorts them), then the allowed keys in order.
inline void refuse_unknown_keys(const char* keyword, const py::dict& value, const std::vector<std::string>& allowed) {
  std::vector<std::string> unknown;
  for (const auto& item : value) {
    const bool known = py::isinstance<py::str>(item.first) &&
                       std::find(allowed.begin(), allowed.end(), item.first.cast<std::string>()) != allowed.end();
    if (!known) unknown.push_back(repr_of(item.first));
  }
  if (unknown.empty()) return;
  std::sort(unknown.begin(), unknown.end());
  std::string message = std::string(keyword) + ": unknown key(s) ";
  for (std::size_t i = 0; i < unknown.size(); ++i) message += (i ? ", " : "") + unknown[i];
  message += "; expected ";
  for (std::size_t i = 0; i < allowed.size(); ++i) message += (i ? ", " : "") + allowed[i];
  throw py::value_error(message);
}

inline bool is_python_int(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return false;
  if (PyLong_Check(v.ptr())) return true;
  static const py::handle integer = py::object(py::module_::import("numpy").attr("integer")).release();
  return py::isinstance(v, integer);
}

// An int from `low` to `high` (a Python int or a numpy integer, not a bool).
inline std::int64_t rule_int(const char* keyword, const char* key, const py::handle& v, std::int64_t low,
                             std::int64_t high, const std::string& range = "") {
  bool ok = is_python_int(v);
  long long n = 0;
  if (ok) {
    PyObject* index = PyNumber_Index(v.ptr());
    n = index ? PyLong_AsLongLong(index) : -1;
    Py_XDECREF(index);
    if (PyErr_Occurred()) {
      PyErr_Clear();
      ok = false;
    }
  }
  if (!ok || n < low || n > high)
    throw py::value_error(std::string(keyword) + "['" + key + "']: expected an int " +
                          (range.empty() ? "from " + with_commas(low) + " to " + with_commas(high) : range) +
                          ", got " + repr_of(v));
  return n;
}

// True or False (a Python bool or a numpy bool_; a str such as "no" is not a switch).
inline bool rule_bool(const char* keyword, const char* key, const py::handle& v) {
  static const py::handle bool_ = py::object(py::module_::import("numpy").attr("bool_")).release();
  if (!py::isinstance<py::bool_>(v) && !py::isinstance(v, bool_))
    throw py::value_error(std::string(keyword) + "['" + key + "']: expected True or False, got " + repr_of(v));
  return py::bool_(v.cast<py::object>()).cast<bool>();
}

// A number (a Python int or float, not a bool) in [low, high]; `range` names the interval.
inline double rule_number(const char* keyword, const char* key, const py::handle& v, double low, double high,
                          const char* range) {
  double x = std::nan("");
  if (!py::isinstance<py::bool_>(v) && (PyLong_Check(v.ptr()) || PyFloat_Check(v.ptr()))) {
    x = PyFloat_AsDouble(v.ptr());
    if (PyErr_Occurred()) {
      PyErr_Clear();
      x = std::nan("");
    }
  }
  if (!(x >= low && x <= high))
    throw py::value_error(std::string(keyword) + "['" + key + "']: expected a number in " + range + ", got " +
                          repr_of(v));
  return x;
}

}  // namespace becca_bindings

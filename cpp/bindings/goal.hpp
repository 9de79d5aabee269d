// The Python Goal: a goal of n_bits-bit masks held at the width that carries n_bits. Shared
// by the files that take goals (library, engine); bound in bind_goal.cpp.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "becca/core/goal.hpp"
#include "common.hpp"
#include "state_conversion.hpp"

namespace becca_bindings {

class PyGoal {
 public:
  explicit PyGoal(const py::object& masks) {
    py::array arr;
    try {
      arr = py::module_::import("numpy").attr("asarray")(masks);
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
      throw py::value_error(std::string("goal masks must be arrays of one common length: ") + e.what());
    }
    if (arr.size() == 0) throw py::value_error("a goal needs at least one mask with at least one bit set");
    if (arr.ndim() == 1) arr = arr.attr("reshape")(1, -1);
    if (arr.ndim() != 2)
      throw py::value_error("goal: expected a list of 1-D masks or a 2-D array (n_masks, n_bits), got a " +
                            std::to_string(arr.ndim()) + "-D array");
    n_bits_ = static_cast<std::size_t>(arr.shape(1));
    if (n_bits_ > kMaxBits)
      throw py::value_error("goal masks have " + std::to_string(n_bits_) + " bits; n_bits must be between 1 and " +
                            std::to_string(kMaxBits));
    goal_ = at_width(n_bits_, [&](auto width) -> ByWidth<becca::Goal> { return build<decltype(width)::value>(arr); });
  }

  std::size_t n_bits() const { return n_bits_; }
  std::size_t n_masks() const {
    return std::visit([](const auto& g) { return g.size(); }, goal_);
  }

  // The goal at width W, for states of expected_n_bits bits (ValueError if they differ).
  template <std::size_t W>
  const becca::Goal<W>& get(std::size_t expected_n_bits) const {
    if (n_bits_ != expected_n_bits)
      throw py::value_error("goal has " + std::to_string(n_bits_) + "-bit masks but states have " +
                            std::to_string(expected_n_bits) + " bits");
    return std::get<becca::Goal<W>>(goal_);
  }

  bool satisfied(const py::handle& state) const {
    return std::visit(
        [&](const auto& g) { return g.satisfied(to_bitset<width_of_v<decltype(g)>>(state, n_bits_, "state")); },
        goal_);
  }

  py::array_t<bool> masks() const {
    return std::visit([&](const auto& g) { return states_to_numpy(g.masks(), n_bits_); }, goal_);
  }

 private:
  template <std::size_t W>
  static becca::Goal<W> build(const py::array& arr) {
    const std::size_t n_bits = static_cast<std::size_t>(arr.shape(1));
    std::vector<becca::State<W>> masks;
    for (py::ssize_t i = 0; i < arr.shape(0); ++i) {
      const std::string what = "goal mask " + std::to_string(i);
      masks.push_back(to_bitset<W>(arr[py::int_(i)], n_bits, what.c_str()));
    }
    return becca::Goal<W>(std::move(masks));  // std::invalid_argument (all-zero mask) -> ValueError
  }

  std::size_t n_bits_ = 0;
  ByWidth<becca::Goal> goal_{becca::Goal<64>(becca::State<64>(1))};
};

// A goal argument: a Goal, or anything Goal() accepts.
inline std::shared_ptr<PyGoal> as_goal(const py::handle& obj) {
  if (py::isinstance<PyGoal>(obj)) return obj.cast<std::shared_ptr<PyGoal>>();
  return std::make_shared<PyGoal>(py::reinterpret_borrow<py::object>(obj));
}

}  // namespace becca_bindings

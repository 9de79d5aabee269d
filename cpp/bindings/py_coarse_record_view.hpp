// bc.CoarseRecordingView's binding class (bind_coarse_record_view.cpp binds it) and its rule
// dict conversion, in a header because the goal replay (bind_goal_replay.cpp) holds and updates
// the view it shares counts with.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <mutex>
#include <string>

#include "becca/agent/coarse_record_view.hpp"
#include "common.hpp"
#include "library.hpp"
#include "py_co_activation.hpp"
#include "rule.hpp"
#include "state_conversion.hpp"

namespace becca_bindings {

namespace py = pybind11;

using becca::agent::CoarseRecordViewConfig;

inline constexpr const char* kCoarseKeyword = "coarse_record_view";

inline py::dict coarse_rule_dict(const CoarseRecordViewConfig& c) {
  py::dict d;
  d["min_support"] = c.min_support;
  d["max_frequency"] = c.max_frequency;
  d["first_update"] = c.first_update;
  d["require_cover"] = c.require_cover;
  d["only_if_refined"] = c.only_if_refined;
  return d;
}

// The rule `value` over the defaults, checked as the Python Agent checked it: unknown keys,
// then the ints, the switches and max_frequency.
inline CoarseRecordViewConfig coarse_rule_from_dict(const py::dict& value) {
  refuse_unknown_keys(
      kCoarseKeyword, value, {"min_support", "max_frequency", "first_update", "require_cover", "only_if_refined"});
  CoarseRecordViewConfig c;
  if (value.contains("min_support")) c.min_support = rule_int(kCoarseKeyword, "min_support", value["min_support"], 1, std::int64_t{2147483647});
  if (value.contains("first_update"))
    c.first_update = rule_int(kCoarseKeyword, "first_update", value["first_update"], 1, std::int64_t{2147483647});
  if (value.contains("require_cover")) c.require_cover = rule_bool(kCoarseKeyword, "require_cover", value["require_cover"]);
  if (value.contains("only_if_refined"))
    c.only_if_refined = rule_bool(kCoarseKeyword, "only_if_refined", value["only_if_refined"]);
  if (value.contains("max_frequency"))
    c.max_frequency = rule_number(kCoarseKeyword, "max_frequency", value["max_frequency"], 0.0, 1.0, "[0, 1]");
  c.validate();
  return c;
}

class PyCoarseRecordingView {
 public:
  PyCoarseRecordingView(const py::dict& rule, std::int64_t n_bits, const py::handle& command_mask,
                        const py::object& counts)
      : core_(coarse_rule_from_dict(rule), checked_n_bits(n_bits),
              to_bitset<kMaxBits>(command_mask, checked_n_bits(n_bits),
                                                  "command_mask")) {
    counts_object_ = counts.is_none() ? py::type::of<PyCoActivation>()(n_bits) : counts;
    counts_ = py::isinstance<PyCoActivation>(counts_object_)
                  ? &initialised<PyCoActivation>(counts_object_, "CoActivation")
                  : &counts_object_.cast<PyCoActivation&>();
    if (counts_->n_bits() != core_.n_bits())
      throw py::value_error("coarse_record_view: the counts have n_bits = " + std::to_string(counts_->n_bits()) +
                            ", the view " + std::to_string(core_.n_bits()));
  }

  const becca::agent::CoarseRecordingView<kMaxBits>& core() const { return core_; }
  py::object counts() const { return counts_object_; }

  bool held() const {
    Locked lock(counts_->mutex());
    return core_.held();
  }
  void set_held(bool held) {
    Locked lock(counts_->mutex());
    core_.set_held(held);
  }

  void before_observe(const py::handle& state, const PyEngine& engine, std::int64_t steps) {
    if (steps < 0) throw py::value_error("before_observe: steps must be >= 0, got " + std::to_string(steps));
    const becca::State<kMaxBits> s = to_bitset<kMaxBits>(state, core_.n_bits(), "state");
    check_engine(engine);
    engine.visit([&](const auto& slot) {
      py::gil_scoped_release release;
      std::scoped_lock lock(counts_->mutex(), slot.mutex());
      core_.before_observe(counts_->core(), s, slot.engine(), static_cast<std::uint64_t>(steps));
    });
  }

  void update(const PyEngine& engine) {
    check_engine(engine);
    engine.visit([&](const auto& slot) {
      py::gil_scoped_release release;
      std::scoped_lock lock(counts_->mutex(), slot.mutex());
      core_.update(counts_->core(), slot.engine());
    });
  }

 private:
  void check_engine(const PyEngine& engine) const {
    if (engine.n_bits() != core_.n_bits())
      throw py::value_error("coarse_record_view: the engine has n_bits = " + std::to_string(engine.n_bits()) +
                            ", the view " + std::to_string(core_.n_bits()));
  }

  becca::agent::CoarseRecordingView<kMaxBits> core_;

 public:
  // For the goal replay, which holds and updates this view under the counts' mutex.
  becca::agent::CoarseRecordingView<kMaxBits>& core_mut() { return core_; }
  PyCoActivation& counts_ref() { return *counts_; }

 private:
  py::object counts_object_;
  PyCoActivation* counts_ = nullptr;  // counts_object_'s C++ object
};

}  // namespace becca_bindings

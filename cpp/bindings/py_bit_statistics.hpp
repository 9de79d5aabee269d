// bc.BitStatistics's binding class (bind_bit_statistics.cpp binds it), in a header because the
// learned projection shares its counts (bind_learned_projection.cpp).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <iterator>
#include <mutex>
#include <string>
#include <vector>

#include "becca/core/bit_statistics.hpp"
#include "common.hpp"
#include "library.hpp"
#include "py_co_activation.hpp"  // int_field, int_array_field
#include "saved_conversion.hpp"
#include "state_conversion.hpp"

namespace becca_bindings {

namespace py = pybind11;

inline becca::ProjectionRule make_rule(double min_frequency, double min_recurrence, double min_lift, bool by_lift,
                                double max_frequency) {
  becca::ProjectionRule rule;
  rule.by_lift = by_lift;
  rule.max_frequency = max_frequency;
  rule.min_frequency = min_frequency;
  rule.min_recurrence = min_recurrence;
  rule.min_lift = min_lift;
  try {
    rule.validate();
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  return rule;
}

class PyBitStatistics {
  using Stats = becca::BitStatistics<kMaxBits>;
  using S = becca::State<kMaxBits>;

 public:
  explicit PyBitStatistics(std::int64_t n_bits) : stats_(checked_n_bits(n_bits)) {}

  std::size_t n_bits() const { return stats_.n_bits(); }

  void observe(const py::handle& state) {
    const S s = to_bitset<kMaxBits>(state, n_bits(), "state");
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.observe(s);
  }

  void observe_goal_history(const py::handle& states) {
    const std::vector<S> history = to_states(states, "states");
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.observe_goal_history(history.begin(), history.end());
  }

  std::uint64_t states() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_.states();
  }
  std::uint64_t goal_states() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_.goal_states();
  }

  py::array_t<double> frequencies() const {
    py::array_t<double> out(static_cast<py::ssize_t>(n_bits()));
    auto w = out.mutable_unchecked<1>();
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t b = 0; b < n_bits(); ++b) w(b) = stats_.frequency(b);
    return out;
  }
  py::array_t<double> lifts() const {
    py::array_t<double> out(static_cast<py::ssize_t>(n_bits()));
    auto w = out.mutable_unchecked<1>();
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t b = 0; b < n_bits(); ++b) w(b) = stats_.lift(b);
    return out;
  }

  py::array_t<bool> project(const py::handle& state, double min_frequency, double min_recurrence, double min_lift,
                            const py::handle& exclude, bool by_lift, double max_frequency) const {
    const becca::ProjectionRule rule = make_rule(min_frequency, min_recurrence, min_lift, by_lift, max_frequency);
    const S s = to_bitset<kMaxBits>(state, n_bits(), "state");
    const S x = exclude.is_none() ? S{} : to_bitset<kMaxBits>(exclude, n_bits(), "exclude");
    S out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      out = stats_.project(s, rule, x);
    }
    return to_numpy<kMaxBits>(out, n_bits());
  }

  py::list projected_tails(const py::handle& history, double min_frequency, double min_recurrence, double min_lift,
                           const py::handle& exclude, bool by_lift, double max_frequency) const {
    const becca::ProjectionRule rule = make_rule(min_frequency, min_recurrence, min_lift, by_lift, max_frequency);
    const std::vector<S> states = to_states(history, "history");
    const S x = exclude.is_none() ? S{} : to_bitset<kMaxBits>(exclude, n_bits(), "exclude");
    std::vector<std::vector<S>> tails;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tails = becca::projected_tails<kMaxBits>(states, stats_, rule, x);
    }
    py::list out;
    for (const auto& tail : tails) {
      py::array_t<bool> a({static_cast<py::ssize_t>(tail.size()), static_cast<py::ssize_t>(n_bits())});
      auto w = a.mutable_unchecked<2>();
      for (std::size_t i = 0; i < tail.size(); ++i)
        for (std::size_t b = 0; b < n_bits(); ++b) w(i, b) = tail[i][b];
      out.append(a);
    }
    return out;
  }

  py::array_t<bool> erase_loops(const py::handle& history, double min_frequency, double min_recurrence,
                                double min_lift, const py::handle& exclude, bool by_lift,
                                double max_frequency) const {
    const becca::ProjectionRule rule = make_rule(min_frequency, min_recurrence, min_lift, by_lift, max_frequency);
    const std::vector<S> states = to_states(history, "history");
    const S x = exclude.is_none() ? S{} : to_bitset<kMaxBits>(exclude, n_bits(), "exclude");
    std::vector<S> kept;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      kept = becca::erase_loops<kMaxBits>(states, stats_, rule, x);
    }
    py::array_t<bool> a({static_cast<py::ssize_t>(kept.size()), static_cast<py::ssize_t>(n_bits())});
    auto w = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < kept.size(); ++i)
      for (std::size_t b = 0; b < n_bits(); ++b) w(i, b) = kept[i][b];
    return a;
  }

  // becca::learn_from_goal_history on the engine's history and library. Both mutexes are
  // taken together (std::scoped_lock: no lock-order deadlock) with the GIL released.
  std::size_t learn_from_goal_history(const PyEngine& engine, bool add_tails, bool erase_loops,
                                      double min_frequency, double min_recurrence, double min_lift,
                                      const py::handle& exclude, bool by_lift, double max_frequency) {
    const becca::ProjectionRule rule = make_rule(min_frequency, min_recurrence, min_lift, by_lift, max_frequency);
    if (engine.n_bits() != n_bits())
      throw py::value_error("the engine has n_bits = " + std::to_string(engine.n_bits()) +
                            ", these statistics " + std::to_string(n_bits()));
    const S x = exclude.is_none() ? S{} : to_bitset<kMaxBits>(exclude, n_bits(), "exclude");
    return engine.visit([&](const auto& slot) {
      py::gil_scoped_release release;
      std::scoped_lock lock(mutex_, slot.mutex());
      auto& e = slot.engine();
      return becca::learn_from_goal_history(e.library(), e.history().begin(), e.history().end(), stats_, rule, x,
                                            add_tails, erase_loops);
    });
  }

  void end_interval() {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.end_interval();
  }

  std::uint64_t intervals() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_.intervals();
  }

  py::array_t<bool> slow_bits(std::int64_t min_intervals, double min_share) const {
    if (min_intervals < 0) throw py::value_error("min_intervals must be an int >= 0, got " + std::to_string(min_intervals));
    if (!(min_share >= 0.0 && min_share <= 1.0))
      throw py::value_error("min_share must be in [0, 1], got " + std::to_string(min_share));
    S out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      out = stats_.slow_bits(static_cast<std::uint64_t>(min_intervals), min_share);
    }
    return to_numpy<kMaxBits>(out, n_bits());
  }

  // The saved state (becca::BitStatisticsState) as a dict, one entry per field.
  py::dict get_state() const {
    becca::BitStatisticsState saved;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      saved = stats_.saved();
    }
    const auto bits = [](const std::vector<bool>& v) {
      return saved_to_numpy(becca::SavedArray<bool>(std::vector<bool>(v)));
    };
    py::dict d;
    d["n_bits"] = n_bits();
    d["states"] = static_cast<std::uint64_t>(saved.states);
    d["goal_states"] = static_cast<std::uint64_t>(saved.goal_states);
    d["counts"] = saved_to_numpy<std::uint64_t>(saved.counts);
    d["goal_counts"] = saved_to_numpy<std::uint64_t>(saved.goal_counts);
    d["intervals"] = static_cast<std::uint64_t>(*saved.intervals);
    d["interval_counts"] = saved_to_numpy<std::uint64_t>(*saved.interval_counts);
    d["throughout_counts"] = saved_to_numpy<std::uint64_t>(*saved.throughout_counts);
    d["interval_states"] = static_cast<std::uint64_t>(*saved.interval_states);
    d["interval_any"] = bits(*saved.interval_any);
    d["interval_all"] = bits(*saved.interval_all);
    return d;
  }

  // The saved state itself, to and from the C++ Agent's counts (bc.Agent's native path).
  becca::BitStatisticsState saved() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_.saved();
  }
  void restore(const becca::BitStatisticsState& saved) {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.restore(saved);
  }

  // The dict back into a becca::BitStatisticsState (types only: ints, integer and bool
  // arrays); BitStatistics::restore() checks the values.
  void set_state(const py::dict& d) {
    for (const char* key : {"n_bits", "states", "goal_states", "counts", "goal_counts"})
      if (!d.contains(key)) throw py::value_error(std::string("BitStatistics.set_state: missing key '") + key + "'");
    const auto counts = [&](const char* key) {
      return saved_from_numpy<std::int64_t>(int_array_field(d, key, "BitStatistics"));
    };
    const auto bits = [&](const char* key) {
      py::array a = py::array::ensure(d[key]);
      if (!a || a.dtype().kind() != 'b' || a.ndim() != 1)
        throw py::value_error(std::string("BitStatistics.set_state: '") + key + "' must be a bool array of " +
                              std::to_string(n_bits()));
      return saved_from_numpy<bool>(py::array_t<bool, py::array::forcecast>::ensure(a)).values;
    };
    becca::BitStatisticsState saved;
    saved.n_bits = int_field(d, "n_bits", "BitStatistics");
    saved.states = int_field(d, "states", "BitStatistics");
    saved.goal_states = int_field(d, "goal_states", "BitStatistics");
    saved.counts = counts("counts");
    saved.goal_counts = counts("goal_counts");
    if (d.contains("intervals")) saved.intervals = int_field(d, "intervals", "BitStatistics");
    if (d.contains("interval_states")) saved.interval_states = int_field(d, "interval_states", "BitStatistics");
    if (d.contains("interval_counts")) saved.interval_counts = counts("interval_counts");
    if (d.contains("throughout_counts")) saved.throughout_counts = counts("throughout_counts");
    if (d.contains("interval_any")) saved.interval_any = bits("interval_any");
    if (d.contains("interval_all")) saved.interval_all = bits("interval_all");
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.restore(saved);
  }

 private:
  std::vector<S> to_states(const py::handle& obj, const char* what) const {
    auto arr = py::array_t<bool, py::array::forcecast>::ensure(obj);
    if (!arr || arr.ndim() != 2 || static_cast<std::size_t>(arr.shape(1)) != n_bits())
      throw py::value_error(std::string(what) + ": expected a 2-D array (states, " + std::to_string(n_bits()) +
                            ") of 0/1");
    std::vector<S> out;
    out.reserve(static_cast<std::size_t>(arr.shape(0)));
    auto r = arr.unchecked<2>();
    for (py::ssize_t i = 0; i < arr.shape(0); ++i) {
      S s;
      for (std::size_t b = 0; b < n_bits(); ++b)
        if (r(i, b)) s.set(b);
      out.push_back(s);
    }
    return out;
  }

 public:
  // For PyPlanNarrowing, which reads the slow bits under this mutex.
  const Stats& stats() const { return stats_; }
  Stats& stats_mut() { return stats_; }
  std::mutex& mutex() const { return mutex_; }

 private:
  Stats stats_;
  mutable std::mutex mutex_;
};


}  // namespace becca_bindings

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

  py::dict get_state() const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto n = static_cast<py::ssize_t>(n_bits());
    py::dict d;
    d["n_bits"] = n_bits();
    d["states"] = stats_.states();
    d["goal_states"] = stats_.goal_states();
    d["counts"] = py::array_t<std::uint64_t>(n, stats_.counts().data());
    d["goal_counts"] = py::array_t<std::uint64_t>(n, stats_.goal_counts().data());
    d["intervals"] = stats_.intervals();
    d["interval_counts"] = py::array_t<std::uint64_t>(n, stats_.interval_counts().data());
    d["throughout_counts"] = py::array_t<std::uint64_t>(n, stats_.throughout_counts().data());
    d["interval_states"] = stats_.body_states();
    d["interval_any"] = to_numpy<kMaxBits>(stats_.body_any(), n_bits());
    d["interval_all"] = to_numpy<kMaxBits>(stats_.body_all(), n_bits());
    return d;
  }

  void set_state(const py::dict& d) {
    for (const char* key : {"n_bits", "states", "goal_states", "counts", "goal_counts"})
      if (!d.contains(key)) throw py::value_error(std::string("BitStatistics.set_state: missing key '") + key + "'");
    if (int_field(d, "n_bits", "BitStatistics") != static_cast<std::int64_t>(n_bits()))
      throw py::value_error("BitStatistics.set_state: n_bits " + py::str(d["n_bits"]).cast<std::string>() +
                            " differs from this object's " + std::to_string(n_bits()));
    const auto read = [&](const char* key) {
      auto a = int_array_field(d, key, "BitStatistics");
      if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n_bits())
        throw py::value_error(std::string("BitStatistics.set_state: '") + key + "' must be " +
                              std::to_string(n_bits()) + " counts");
      std::vector<std::uint64_t> out(n_bits());
      auto r = a.unchecked<1>();
      for (std::size_t b = 0; b < n_bits(); ++b) {
        if (r(b) < 0) throw py::value_error(std::string("BitStatistics.set_state: negative count in '") + key + "'");
        out[b] = static_cast<std::uint64_t>(r(b));
      }
      return out;
    };
    const std::int64_t states = int_field(d, "states", "BitStatistics"),
                       goal_states = int_field(d, "goal_states", "BitStatistics");
    if (states < 0 || goal_states < 0) throw py::value_error("BitStatistics.set_state: negative total");
    auto counts = read("counts");
    auto goal_counts = read("goal_counts");
    // The goal intervals: all six keys, or none (a state written before they were counted:
    // no interval yet).
    static constexpr const char* kIntervalKeys[] = {"intervals",       "interval_counts", "throughout_counts",
                                                    "interval_states", "interval_any",    "interval_all"};
    std::size_t present = 0;
    for (const char* key : kIntervalKeys) present += d.contains(key) ? 1 : 0;
    if (present != 0 && present != std::size(kIntervalKeys))
      throw py::value_error("BitStatistics.set_state: the goal intervals need all of intervals, interval_counts, "
                            "throughout_counts, interval_states, interval_any and interval_all");
    std::int64_t intervals = 0, interval_states = 0;
    std::vector<std::uint64_t> interval_counts(n_bits(), 0), throughout_counts(n_bits(), 0);
    S interval_any, interval_all;
    if (present != 0) {
      intervals = int_field(d, "intervals", "BitStatistics");
      interval_states = int_field(d, "interval_states", "BitStatistics");
      if (intervals < 0 || interval_states < 0) throw py::value_error("BitStatistics.set_state: negative total");
      interval_counts = read("interval_counts");
      throughout_counts = read("throughout_counts");
      const auto bits = [&](const char* key) {
        py::array a = py::array::ensure(d[key]);
        if (!a || a.dtype().kind() != 'b' || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n_bits())
          throw py::value_error(std::string("BitStatistics.set_state: '") + key + "' must be a bool array of " +
                                std::to_string(n_bits()));
        return to_bitset<kMaxBits>(a, n_bits(), key);
      };
      interval_any = bits("interval_any");
      interval_all = bits("interval_all");
    }
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      // Both checked before either is applied: a refused state changes nothing.
      Stats next(n_bits());
      next.set_counts(static_cast<std::uint64_t>(states), std::move(counts), static_cast<std::uint64_t>(goal_states),
                      std::move(goal_counts));
      next.set_intervals(static_cast<std::uint64_t>(intervals), std::move(interval_counts),
                         std::move(throughout_counts), static_cast<std::uint64_t>(interval_states), interval_any,
                         interval_all);
      stats_ = std::move(next);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(e.what());
    }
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

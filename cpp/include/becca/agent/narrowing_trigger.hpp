// The narrowing of failed plans as an agent runs it beside its engine (Python's
// bc.PlanNarrowing; docs/algorithm.md, "Narrowing failed plans"): a PlanNarrowing over n_bits
// bits, which bits may be required (the non-command bits, or with `slow` only the slow bits of
// the bit statistics), and the whole per-step call (after_step), so a caller makes one call a
// step. Its saved state (get_state / set_state in Python) is defined and checked here.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "becca/agent/learned_projection.hpp"  // narrowing_step
#include "becca/core/bit_statistics.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/narrowing.hpp"
#include "becca/core/saved_array.hpp"
#include "becca/core/state.hpp"
#include "becca/core/width.hpp"

namespace becca::agent {

// Signed, as a caller hands them over: validate() says which is wrong.
struct NarrowingTriggerConfig {
  std::int64_t after = 1;            // successes a plan needs before it is narrowed, >= 1
  bool slow = false;                 // only the slow bits may be required
  std::int64_t min_intervals = 20;   // slow bits: BitStatistics::slow_bits(min_intervals, min_share)
  double min_share = 0.95;

  // std::invalid_argument naming the field unless after >= 1, min_intervals >= 0 and
  // min_share in [0, 1].
  void validate() const {
    if (after < 1) throw std::invalid_argument("after must be an int >= 1, got " + std::to_string(after));
    if (min_intervals < 0)
      throw std::invalid_argument("min_intervals must be an int >= 0, got " + std::to_string(min_intervals));
    if (!(min_share >= 0.0 && min_share <= 1.0))
      throw std::invalid_argument("min_share must be in [0, 1], got " + std::to_string(min_share));
  }
};

// The saved bookkeeping: the records by plan id (ascending), the plan being followed, and the
// narrowed copies added so far. Arrays as read (a file is hostile input): restore() checks them.
template <std::size_t W>
struct NarrowingTriggerState {
  SavedArray<std::int64_t> plans;      // k plan ids, distinct, >= 0
  SavedArray<std::int64_t> successes;  // k counts, >= 1
  SavedArray<bool> starts;             // k x n_bits: the bits set in every state the plan succeeded from
  struct Followed {
    std::int64_t plan = 0;  // >= 0
    double weight = 0.0;    // finite: the plan's weight when it was followed
    State<W> state;         // the state it was followed from
  };
  std::optional<Followed> followed;
  std::int64_t narrowed = 0;  // >= 0
};

template <std::size_t W>
class NarrowingTrigger {
 public:
  using Core = PlanNarrowing<W>;
  using Saved = NarrowingTriggerState<W>;

  // Throws std::invalid_argument for n_bits outside 1..min(W, kMaxBits), an invalid config, or
  // a command bit at or above n_bits.
  NarrowingTrigger(std::size_t n_bits, const NarrowingTriggerConfig& config, const State<W>& command_mask = {})
      : n_bits_(checked(n_bits)), core_(checked(config)), config_(config) {
    if (!fits_in<W>(command_mask, n_bits_))
      throw std::invalid_argument("command_mask has a bit set at or above n_bits = " + std::to_string(n_bits_));
    not_command_ = ~command_mask & low_bits_mask<W>(n_bits_);
  }

  std::size_t n_bits() const { return n_bits_; }
  const NarrowingTriggerConfig& config() const { return config_; }
  const Core& core() const { return core_; }
  std::uint64_t narrowed() const { return core_.narrowed(); }
  // True while a followed plan waits for its judgement.
  bool tracking() const { return core_.followed().has_value(); }

  // One step, after engine.observe and the agent's decision: the plan the engine just judged
  // updates its record or is narrowed; then `follow` (a plan id) starts being followed from the
  // engine's latest state, or with `chain` nothing is followed. `statistics` may be null unless
  // config.slow. Returns whether a narrowed copy was added. Throws std::invalid_argument for a
  // mismatched engine or statistics, a missing statistics or a negative `follow`, and
  // std::out_of_range ("after_step: no plan ... in the library") for a `follow` not stored.
  template <std::size_t EW>
  bool after_step(Engine<EW>& engine, const BitStatistics<W>* statistics, std::optional<std::int64_t> follow,
                  bool chain) {
    check_engine(engine.n_bits());
    check_statistics(statistics);
    std::optional<std::uint64_t> plan;
    if (follow) {
      if (*follow < 0)
        throw std::invalid_argument("after_step: follow must be a plan id >= 0, got " + std::to_string(*follow));
      plan = static_cast<std::uint64_t>(*follow);
    }
    try {
      return narrowing_step(core_, engine, plan, chain, [&] {
        return config_.slow ? (not_command_ & statistics->slow_bits(static_cast<std::uint64_t>(config_.min_intervals),
                                                                    config_.min_share))
                            : not_command_;
      });
    } catch (const std::out_of_range& e) {
      throw std::out_of_range(std::string("after_step: ") + e.what());
    }
  }

  // The checks of after_step() on its arguments alone, for a caller that wants them before it
  // takes the objects' locks.
  void check_engine(std::size_t engine_n_bits) const {
    if (engine_n_bits != n_bits_)
      throw std::invalid_argument("the engine has n_bits = " + std::to_string(engine_n_bits) + ", this narrowing " +
                                  std::to_string(n_bits_));
  }
  void check_statistics(const BitStatistics<W>* statistics) const {
    if (config_.slow && statistics == nullptr)
      throw std::invalid_argument("after_step: a slow-bit narrowing needs the bit statistics");
    if (statistics != nullptr && statistics->n_bits() != n_bits_)
      throw std::invalid_argument("the bit statistics have n_bits = " + std::to_string(statistics->n_bits()) +
                                  ", this narrowing " + std::to_string(n_bits_));
  }

  Saved saved() const {
    std::vector<std::uint64_t> ids;
    for (const auto& [id, record] : core_.records()) ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    Saved s;
    const std::size_t k = ids.size();
    s.plans.shape = {k};
    s.successes.shape = {k};
    s.starts.shape = {k, n_bits_};
    for (std::uint64_t id : ids) {
      const auto& record = core_.records().at(id);
      s.plans.values.push_back(static_cast<std::int64_t>(id));
      s.successes.values.push_back(static_cast<std::int64_t>(record.successes));
      for (std::size_t b = 0; b < n_bits_; ++b) s.starts.values.push_back(record.common[b]);
    }
    if (const auto& f = core_.followed())
      s.followed = typename Saved::Followed{static_cast<std::int64_t>(f->plan), f->weight, f->start};
    s.narrowed = static_cast<std::int64_t>(core_.narrowed());
    return s;
  }

  // Restores what saved() returned. Throws std::invalid_argument ("PlanNarrowing.set_state:
  // ...") for arrays that do not fit (k plans, k successes, k x n_bits starts), a negative
  // narrowed, a negative or repeated plan id, a plan with no success, or a followed plan with a
  // negative id, a weight that is not finite or a bit at or above n_bits. A refused state
  // changes nothing.
  void restore(const Saved& s) {
    const std::string where = "PlanNarrowing.set_state: ";
    const bool fit = s.plans.shape.size() == 1 && s.successes.shape.size() == 1 && s.starts.shape.size() == 2 &&
                     s.successes.shape[0] == s.plans.shape[0] && s.starts.shape[0] == s.plans.shape[0] &&
                     s.starts.shape[1] == n_bits_ && s.plans.values.size() == s.plans.shape[0] &&
                     s.successes.values.size() == s.plans.shape[0] &&
                     s.starts.values.size() == s.plans.shape[0] * n_bits_;
    if (!fit) throw std::invalid_argument(where + "plans, successes (k) and starts (k x n_bits) do not fit");
    if (s.narrowed < 0) throw std::invalid_argument(where + "narrowed must be >= 0");
    std::unordered_map<std::uint64_t, typename Core::Record> records;
    for (std::size_t i = 0; i < s.plans.values.size(); ++i) {
      const std::int64_t plan = s.plans.values[i], successes = s.successes.values[i];
      if (plan < 0 || successes < 1) throw std::invalid_argument(where + "plan ids must be >= 0 and successes >= 1");
      typename Core::Record record{static_cast<std::uint64_t>(successes), State<W>{}};
      for (std::size_t b = 0; b < n_bits_; ++b)
        if (s.starts.values[i * n_bits_ + b]) record.common.set(b);
      if (!records.emplace(static_cast<std::uint64_t>(plan), record).second)
        throw std::invalid_argument(where + "plan ids must be distinct");
    }
    std::optional<typename Core::Followed> followed;
    if (s.followed) {
      if (s.followed->plan < 0)
        throw std::invalid_argument(where + "the followed plan needs an id >= 0 (an int from 0 to 2**63 - 1), got " +
                                    std::to_string(s.followed->plan));
      if (!std::isfinite(s.followed->weight))
        throw std::invalid_argument(where + "the followed plan needs an id >= 0 and a finite weight");
      if (!fits_in<W>(s.followed->state, n_bits_))
        throw std::invalid_argument(where + "the followed state has a bit set at or above n_bits = " +
                                    std::to_string(n_bits_));
      followed = typename Core::Followed{static_cast<std::uint64_t>(s.followed->plan), s.followed->weight,
                                         s.followed->state};
    }
    core_.set_state(std::move(records), std::move(followed), static_cast<std::uint64_t>(s.narrowed));
  }

 private:
  static std::size_t checked(std::size_t n_bits) {
    if (n_bits < 1 || n_bits > W || n_bits > kMaxBits)
      throw std::invalid_argument("n_bits must be between 1 and " + std::to_string(W < kMaxBits ? W : kMaxBits) +
                                  ", got " + std::to_string(n_bits));
    return n_bits;
  }
  static std::uint64_t checked(const NarrowingTriggerConfig& config) {
    config.validate();
    return static_cast<std::uint64_t>(config.after);
  }

  std::size_t n_bits_;
  Core core_;
  NarrowingTriggerConfig config_;
  State<W> not_command_;
};

}  // namespace becca::agent

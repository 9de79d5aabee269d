// The S-Learning Engine (paper II.A/II.B): watches the stream of states, stores the sequences
// that lead to a goal, and learns from the plans the Planner follows:
//   - a goal reached with no plan being followed: the last N states are stored;
//   - a followed plan that reaches the goal when expected (or earlier): the plan is
//     reinforced and the intersection of the plan and what happened is stored;
//   - a followed plan that does not: the plan is weakened (and dropped when weak enough) and
//     what happened instead is stored, "allowing future prediction of the same failure".
// Optionally (RecordingParams::enabled, off by default) it also records the windows of the
// stream that recur (recorder.hpp), and chains() joins stored sequences into multi-hop plans
// (chain_search.hpp).
// The exact rules are in docs/algorithm.md. One observe() per state of the World.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "becca/core/chain_search.hpp"
#include "becca/core/goal.hpp"
#include "becca/core/plan_choice.hpp"
#include "becca/core/recorder.hpp"
#include "becca/core/sequence_library.hpp"
#include "becca/core/state.hpp"

namespace becca {

// What an observe() did.
enum class Event {
  none,       // nothing learned
  stored,     // a goal was reached without a plan: the history was added to the library
  following,  // a plan is being followed and has not yet succeeded or failed
  success,    // the followed plan reached the goal in time: reinforced, intersection stored
  failure,    // the followed plan did not (or a hazard came first): weakened, the observed sequence stored
  hazard,     // a hazard was reached with no plan followed: the history's tails were stored (beyond the paper)
};

inline const char* event_name(Event event) {
  switch (event) {
    case Event::none: return "none";
    case Event::stored: return "stored";
    case Event::following: return "following";
    case Event::success: return "success";
    case Event::failure: return "failure";
    case Event::hazard: return "hazard";
  }
  return "none";
}

// States to avoid (beyond the paper; docs/algorithm.md, "Hazards"): `states` is satisfied by a
// hazard state, as a goal is by a goal state. When one is reached, every tail of the history
// (each ends at the hazard) is stored with its first element reduced to `first_view` (the
// agent passes every bit but the command bits: the command that led to a state says how it
// was reached, not what follows), and a followed plan fails at once.
template <std::size_t W>
struct Hazard {
  Goal<W> states;
  State<W> first_view;
};

// A plan judged by an observe(): its id and whether it succeeded.
struct Judgement {
  std::uint64_t plan_id = 0;
  bool success = false;
};

// The plan being followed and what has been observed since follow() was called.
template <std::size_t W>
struct Expectation {
  std::uint64_t plan_id = 0;
  std::size_t steps_to_goal = 0;    // k: the goal is expected at most k states after follow()
  std::vector<State<W>> plan;       // copy of the plan's states (it may be dropped meanwhile)
  std::vector<State<W>> observed;   // observed[0] = the state current at follow()
  std::size_t elapsed() const { return observed.size() - 1; }
};

namespace detail {
template <std::size_t W>
class EngineCodec;  // persistence.hpp
}

template <std::size_t W>
class Engine {
 public:
  // Throws std::invalid_argument on a bad parameter or n_bits (see SequenceLibrary) or a bad
  // recording parameter (RecordingParams; recording is off by default).
  explicit Engine(LearningParams params = {}, std::size_t n_bits = W, RecordingParams recording = {})
      : library_(params, n_bits), recorder_(recording) {}

  const LearningParams& params() const { return library_.params(); }
  std::size_t n_bits() const { return library_.n_bits(); }
  SequenceLibrary<W>& library() { return library_; }
  const SequenceLibrary<W>& library() const { return library_; }
  const RecordingParams& recording_params() const { return recorder_.params(); }
  const Recorder<W>& recorder() const { return recorder_; }
  // New sequences added by continual recording since construction.
  std::uint64_t recorded() const { return recorder_.recorded(); }
  // Continual recording over projections of the observed states (recorder.hpp, "Recording
  // view"): a recorded window keeps the bits of `first` in its first element and those of
  // `rest` in the others. Clears the candidate table. Throws std::invalid_argument if a mask
  // has a bit at or above n_bits or `first` has none.
  void set_recording_view(const State<W>& first, const State<W>& rest) {
    for (const State<W>* mask : {&first, &rest})
      if (!fits_in<W>(*mask, n_bits()))
        throw std::invalid_argument("recording view mask has a bit set at or above n_bits = " +
                                    std::to_string(n_bits()));
    recorder_.set_view(RecordingView<W>{first, rest});
  }
  // Back to recording whole states (the default). Clears the candidate table.
  void clear_recording_view() { recorder_.clear_view(); }
  // The recording view, or nullptr when windows keep whole states.
  const RecordingView<W>* recording_view() const { return recorder_.view(); }

  // Takes in the newest state of the World and the current goal, and applies the learning
  // rules (docs/algorithm.md, "observe"). Throws std::invalid_argument if `state` has a bit
  // set at or above n_bits.
  Event observe(const State<W>& state, const Goal<W>& goal) { return observe_impl(state, &goal); }
  // The same with no goal active (nothing can be reached, so nothing is stored except on the
  // failure of a followed plan).
  Event observe(const State<W>& state) { return observe_impl(state, nullptr); }
  // The same with a hazard (beyond the paper; docs/algorithm.md, "Hazards"); `goal` may be
  // null (no goal: the task is to avoid the hazard). A state that satisfies the goal is judged
  // by the goal's rules only. Otherwise, a state that satisfies the hazard:
  //   - while a plan is followed: the plan fails at once (weakened, the observed sequence
  //     stored, which ends in the hazard), event failure;
  //   - else, event hazard;
  // and in both cases every tail history[i..] (i = 0 .. size - 2) is added to the library with
  // its first element ANDed with hazard.first_view (skipped when that leaves no bit).
  // Throws std::invalid_argument if `state` or the hazard's view has a bit at or above n_bits.
  Event observe(const State<W>& state, const Goal<W>* goal, const Hazard<W>& hazard) {
    if (!fits_in<W>(hazard.first_view, n_bits()))
      throw std::invalid_argument("hazard first_view has a bit set at or above n_bits = " + std::to_string(n_bits()));
    return observe_impl(state, goal, &hazard);
  }

  // The library's plans from the last observed state. Throws std::logic_error if nothing has
  // been observed since construction or reset_history().
  std::vector<Plan<W>> plans(const Goal<W>& goal, bool include_failures = false) const {
    return library_.plans(current_state("plans"), goal, include_failures);
  }

  // The Planner's choice among the plans from the last observed state (plan_choice.hpp):
  // every matching sequence weighed and grouped by the command its element 1 holds. Throws
  // std::logic_error if nothing has been observed, std::invalid_argument when
  // weighing.discount_power is too short.
  PlanChoice<W> plan_choice(const Goal<W>& goal, const State<W>& command_mask, const PlanWeighing& weighing) const {
    return choose_plan(library_, current_state("plan_choice"), goal, command_mask, weighing);
  }

  // The same with each command's score lowered by hazard_weight * its danger (hazards).
  PlanChoice<W> plan_choice(const Goal<W>& goal, const State<W>& command_mask, const PlanWeighing& weighing,
                            const HazardDanger<W>& danger, double hazard_weight) const {
    return choose_plan(library_, current_state("plan_choice"), goal, command_mask, weighing, &danger, hazard_weight);
  }
  // The known danger of each command from the last observed state (plan_choice.hpp,
  // hazard_danger). Throws std::logic_error if nothing has been observed.
  HazardDanger<W> hazard_danger(const Goal<W>& hazard, const State<W>& command_mask,
                                const std::vector<double>& discount_power) const {
    return becca::hazard_danger(library_, current_state("hazard_danger"), hazard, command_mask, discount_power);
  }

  // Chained plans from the last observed state (SequenceLibrary::chains). Throws
  // std::logic_error if nothing has been observed, std::invalid_argument for a bad limit.
  std::vector<Chain<W>> chains(const Goal<W>& goal, const ChainLimits& limits = {},
                               ChainSearchStats* stats = nullptr) const {
    return library_.chains(current_state("chains"), goal, limits, stats);
  }

  // Starts following sequence `plan_id`, expecting the goal within `steps_to_goal` more
  // states. Replaces any plan being followed (which is then neither reinforced nor weakened).
  // Throws std::out_of_range for an unknown id, std::logic_error if nothing has been
  // observed, std::invalid_argument if steps_to_goal is not in 1..length-1 or the plan's
  // first element is not a subset of the current state.
  void follow(std::uint64_t plan_id, std::size_t steps_to_goal) {
    std::vector<State<W>> plan = library_.sequence(plan_id);
    const State<W>& current = current_state("follow");
    if (steps_to_goal < 1 || steps_to_goal > plan.size() - 1)
      throw std::invalid_argument("steps_to_goal must be between 1 and " + std::to_string(plan.size() - 1) +
                                  " (the length of sequence " + std::to_string(plan_id) + " minus one), got " +
                                  std::to_string(steps_to_goal));
    if (!is_subset<W>(plan.front(), current))
      throw std::invalid_argument("sequence " + std::to_string(plan_id) +
                                  " does not start from the current state (its first element is not a subset of "
                                  "the last observed state)");
    library_.record_use(plan_id);
    Expectation<W> expectation;
    expectation.plan_id = plan_id;
    expectation.steps_to_goal = steps_to_goal;
    expectation.plan = std::move(plan);
    expectation.observed.push_back(current);
    expectation_ = std::move(expectation);
  }

  // Stops following the current plan, if any, without reinforcing or weakening it.
  void cancel() { expectation_.reset(); }

  std::optional<std::uint64_t> following() const {
    if (!expectation_) return std::nullopt;
    return expectation_->plan_id;
  }
  // The plan the last observe() judged ("success" or "failure"), or none (that observe
  // judged no plan; also after reset_history and in a copy loaded from a file).
  const std::optional<Judgement>& last_judgement() const { return last_judgement_; }
  // States observed since follow() (0 right after it, and when no plan is followed).
  std::size_t steps_followed() const { return expectation_ ? expectation_->elapsed() : 0; }
  const std::optional<Expectation<W>>& expectation() const { return expectation_; }

  // The last max_length observed states, oldest first.
  const std::deque<State<W>>& history() const { return history_; }

  // Forgets the history and the plan being followed (e.g. between episodes); keeps the library.
  void reset_history() {
    history_.clear();
    expectation_.reset();
    last_judgement_.reset();
  }

 private:
  friend class detail::EngineCodec<W>;

  const State<W>& current_state(const char* caller) const {
    if (history_.empty()) throw std::logic_error(std::string(caller) + ": no state observed yet (call observe first)");
    return history_.back();
  }

  Event observe_impl(const State<W>& state, const Goal<W>* goal, const Hazard<W>* hazard = nullptr) {
    if (!fits_in<W>(state, n_bits()))
      throw std::invalid_argument("state has a bit set at or above n_bits = " + std::to_string(n_bits()));
    history_.push_back(state);
    while (history_.size() > params().max_length) history_.pop_front();
    const bool hit = hazard != nullptr && hazard->states.satisfied(state) && !(goal != nullptr && goal->satisfied(state));
    const Event event = hit ? learn_hazard(*hazard) : learn(state, goal);
    // After the goal-triggered rules, so their outcome (the event) is the same with or
    // without recording; a no-op when recording is off.
    recorder_.observe(history_, library_);
    return event;
  }

  // The goal-triggered learning rules for the state just pushed into the history.
  Event learn(const State<W>& state, const Goal<W>* goal) {
    const bool reached = goal != nullptr && goal->satisfied(state);
    last_judgement_.reset();

    if (expectation_) {
      Expectation<W>& e = *expectation_;
      e.observed.push_back(state);
      const std::size_t elapsed = e.elapsed();
      if (reached && elapsed <= e.steps_to_goal) {
        if (library_.contains(e.plan_id)) library_.reinforce(e.plan_id);
        store_intersection(e);
        last_judgement_ = Judgement{e.plan_id, true};
        expectation_.reset();
        return Event::success;
      }
      if (elapsed >= e.steps_to_goal) {
        if (library_.contains(e.plan_id)) library_.weaken(e.plan_id);
        library_.add(e.observed);  // k + 1 states: predicts this failure next time
        last_judgement_ = Judgement{e.plan_id, false};
        expectation_.reset();
        return Event::failure;
      }
      return Event::following;
    }

    if (reached && history_.size() >= 2) {
      const std::vector<State<W>> sequence(history_.begin(), history_.end());
      library_.add(sequence);
      return Event::stored;
    }
    return Event::none;
  }

  // A hazard state was just pushed (and it does not satisfy the goal): see observe() above.
  Event learn_hazard(const Hazard<W>& hazard) {
    last_judgement_.reset();
    Event event = Event::hazard;
    if (expectation_) {
      Expectation<W>& e = *expectation_;
      e.observed.push_back(history_.back());
      if (library_.contains(e.plan_id)) library_.weaken(e.plan_id);
      library_.add(e.observed);  // ends in the hazard: predicts this failure next time
      last_judgement_ = Judgement{e.plan_id, false};
      expectation_.reset();
      event = Event::failure;
    }
    const std::size_t n = history_.size();
    for (std::size_t i = 0; i + 1 < n; ++i) {
      std::vector<State<W>> tail(history_.begin() + static_cast<std::ptrdiff_t>(i), history_.end());
      tail.front() &= hazard.first_view;
      if (tail.front().none()) continue;  // would match every state
      library_.add(tail);
    }
    return event;
  }

  // Paper II.B: "the successful sequence is compared against the sequence used in prediction,
  // and their common elements are used to form a new sequence". Both are aligned at the
  // state where following began; the intersection is as long as what was observed.
  void store_intersection(const Expectation<W>& e) {
    const std::size_t length = e.observed.size();
    if (length < 2) return;
    std::vector<State<W>> intersection(length);
    for (std::size_t i = 0; i < length; ++i) intersection[i] = e.plan[i] & e.observed[i];
    if (intersection.front().none()) return;  // would match every state: carries no condition
    if (intersection == e.plan) return;       // nothing new; adding would reinforce the plan twice
    library_.add(intersection);
  }

  SequenceLibrary<W> library_;
  Recorder<W> recorder_;
  std::deque<State<W>> history_;
  std::optional<Expectation<W>> expectation_;
  std::optional<Judgement> last_judgement_;
};

extern template class Engine<64>;
extern template class Engine<256>;
extern template class Engine<1024>;

}  // namespace becca

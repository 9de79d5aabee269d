// The coarse recording view (beyond the paper; docs/algorithm.md, "Coarse recording view"):
// the Agent's keyword coarse_record_view, ported from python/becca_cpp/agent.py (issue 34),
// bit for bit.
//
// The agent counts how often each pair of bits is on together (becca::CoActivation). At steps
// first_update, 2 x first_update, 4 x first_update ... it sets the engine's recording view to
// every non-command bit except those that only refine a coarser bit (CoActivation::coarse_view),
// when that view differs from the engine's. Until the first update, recorded windows keep whole
// states. A goal replay with hold_view may hold the view (held): its updates then stop.
//
// The bit-pair counts are not owned here: the Agent shares them with the goal replay, so each
// hook takes them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "becca/core/co_activation.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/state.hpp"

namespace becca::agent {

// The rule (the "learned" preset's, docs/lab/decisions/coarse-record-view.md; the Python names
// are the fields', keyword coarse_record_view).
struct CoarseRecordViewConfig {
  // Times a refining bit must have been seen (1 .. 2**31 - 1): a bit seen a few times is on
  // only with the bits of those few states, which proves nothing.
  std::int64_t min_support = 30;
  // The largest share of the states a coarser bit may be set in, in [0, 1]: a bit that is
  // (nearly) always on is implied by every bit and refines nothing.
  double max_frequency = 0.8;
  // The first step (1 .. 2**31 - 1) at which the view is computed; then at 2 x, 4 x ...
  std::int64_t first_update = 1000;
  // True: the finer bits must partition the coarser one; false (the rule's): every bit that is
  // only ever on with a coarser bit is left out.
  bool require_cover = false;
  // True: a view that leaves out no bit is not set (whole states are recorded instead).
  bool only_if_refined = true;

  // std::invalid_argument naming the field ("coarse_record_view['min_support']: ...") unless valid.
  void validate() const;
};

template <std::size_t W>
class CoarseRecordingView {
 public:
  // Throws std::invalid_argument for an invalid config, n_bits outside 1..W or a command bit at
  // or above n_bits.
  CoarseRecordingView(const CoarseRecordViewConfig& config, std::size_t n_bits, const State<W>& command_mask)
      : config_(config), n_bits_(n_bits), command_mask_(command_mask) {
    config.validate();
    if (n_bits < 1 || n_bits > W)
      throw std::invalid_argument("coarse_record_view: n_bits must be from 1 to " + std::to_string(W) + ", got " +
                                  std::to_string(n_bits));
    if (!fits_in<W>(command_mask, n_bits))
      throw std::invalid_argument("coarse_record_view: a command bit is set at or above n_bits = " +
                                  std::to_string(n_bits));
    non_command_ = (~command_mask) & low_bits_mask<W>(n_bits);
  }

  const CoarseRecordViewConfig& config() const { return config_; }
  std::size_t n_bits() const { return n_bits_; }
  const State<W>& command_mask() const { return command_mask_; }

  // Set by a goal replay with hold_view: the view is no longer updated.
  bool held() const { return held_; }
  void set_held(bool held) { held_ = held; }

  // True at the steps where the view is recomputed: first_update x 2**k.
  bool due(std::uint64_t steps) const {
    const auto first = static_cast<std::uint64_t>(config_.first_update);
    if (steps < first || steps % first) return false;
    const std::uint64_t k = steps / first;
    return (k & (k - 1)) == 0;
  }

  // Before engine.observe at step `steps` (the agent's step count): count `state`'s bit pairs;
  // at a due step, unless held, set the engine's recording view (update).
  template <std::size_t EW>
  void before_observe(CoActivation<W>& counts, const State<W>& state, Engine<EW>& engine, std::uint64_t steps) const {
    counts.observe(state);
    if (held_ || !due(steps)) return;
    update(counts, engine);
  }

  // Sets the engine's recording view to the coarse view of `counts` (first element: the view;
  // the others: the view and the command bits); with only_if_refined, when the view leaves
  // out no bit, back to whole states instead. Nothing when the view is empty or already set.
  // Throws std::invalid_argument if the engine's n_bits differs or its recording is off.
  template <std::size_t EW>
  void update(const CoActivation<W>& counts, Engine<EW>& engine) const {
    if (engine.n_bits() != n_bits_ || counts.n_bits() != n_bits_)
      throw std::invalid_argument("coarse_record_view: the engine has n_bits = " + std::to_string(engine.n_bits()) +
                                  ", the counts " + std::to_string(counts.n_bits()) + ", the view " +
                                  std::to_string(n_bits_));
    const State<W> view = counts.coarse_view(command_mask_, static_cast<std::uint64_t>(config_.min_support),
                                             config_.max_frequency, config_.require_cover);
    const RecordingView<EW>* current = engine.recording_view();
    if (config_.only_if_refined && view.count() == non_command_.count()) {
      // nothing refines anything: record whole states, as without the view
      if (current != nullptr) engine.clear_recording_view();
      return;
    }
    if (view.none()) return;
    const State<EW> first = resize_state<EW>(view);
    if (current != nullptr && current->first == first) return;
    if (!engine.recording_params().enabled)
      throw std::invalid_argument("coarse_record_view: needs continual recording (record=True)");
    engine.set_recording_view(first, resize_state<EW>(view | command_mask_));
  }

 private:
  CoarseRecordViewConfig config_;
  std::size_t n_bits_;
  State<W> command_mask_;
  State<W> non_command_;
  bool held_ = false;
};

}  // namespace becca::agent

// An Engine built with its recording view in one call, with the rules the options must keep
// (Python's bc.Engine(n_bits, ..., record_view=..., record_first_view=...) calls this).
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>

#include "becca/core/engine.hpp"
#include "becca/core/state.hpp"

namespace becca {

// An Engine<W> over n_bits bits with `learning` and `recording`, recording over the view
// (record_first_view for a window's first element, default record_view; record_view for the
// others) when record_view is given. Throws std::invalid_argument for a record_view without
// recording.enabled, a record_first_view without a record_view, a first-element mask with no
// bit set (no window could be recorded), or what Engine's constructor and set_recording_view
// throw.
template <std::size_t W>
Engine<W> make_engine(const LearningParams& learning, std::size_t n_bits, const RecordingParams& recording,
                      const std::optional<State<W>>& record_view = std::nullopt,
                      const std::optional<State<W>>& record_first_view = std::nullopt) {
  if (record_view && !recording.enabled)
    throw std::invalid_argument("record_view is given but record is False (the view is for continual recording)");
  if (!record_view && record_first_view)
    throw std::invalid_argument("record_first_view needs record_view (the mask of the other elements)");
  Engine<W> engine(learning, n_bits, recording);
  if (record_view) set_recording_view(engine, *record_view, record_first_view);
  return engine;
}

// Records windows over a view from now on (Engine::set_recording_view, with the first
// element's mask defaulting to record_view). Throws std::invalid_argument for a first-element
// mask with no bit set or when the engine does not record (recording off), and what
// set_recording_view throws.
template <std::size_t W>
void set_recording_view(Engine<W>& engine, const State<W>& record_view,
                        const std::optional<State<W>>& record_first_view = std::nullopt) {
  const State<W>& first = record_first_view ? *record_first_view : record_view;
  if (first.none()) throw std::invalid_argument("record_first_view: no bit set (no window could be recorded)");
  if (!engine.recording_params().enabled)
    throw std::invalid_argument("set_recording_view: recording is off (record=False)");
  engine.set_recording_view(first, record_view);
}

}  // namespace becca

// The one translation unit that instantiates the engine templates for the widths the Python
// module carries (64, 256, 1024 bits); the headers declare them `extern template` so other
// translation units link against these instead of compiling their own. Other widths (any
// multiple of 64) still work from the headers alone.
#include "becca/core/chain_search.hpp"
#include "becca/core/engine.hpp"
#include "becca/core/goal.hpp"
#include "becca/core/persistence.hpp"
#include "becca/core/recorder.hpp"
#include "becca/core/sequence_library.hpp"

namespace becca {

// The chain search memoises each slot's goal index (< max_length) in one byte, 0xFF = unknown.
static_assert(kMaxSequenceLength < 0xFF, "ChainSearcher's goal-index memo needs indices below 0xFF");
// Its per-junction cost order counts costs (<= kMaxSequenceLength) in 32 slots.
static_assert(kMaxSequenceLength < 31, "ChainSearcher's cost order needs costs below 31");

#define BECCA_INSTANTIATE(W)                                                              \
  template class Goal<W>;                                                                 \
  template class SequenceLibrary<W>;                                                      \
  template class detail::ChainSearcher<W>;                                                \
  template class Recorder<W>;                                                             \
  template class Engine<W>;                                                               \
  template std::vector<std::uint8_t> serialize<W>(const SequenceLibrary<W>&);             \
  template std::vector<std::uint8_t> serialize<W>(const Engine<W>&);                      \
  template SequenceLibrary<W> deserialize_library<W>(const std::uint8_t*, std::size_t);   \
  template Engine<W> deserialize_engine<W>(const std::uint8_t*, std::size_t);

BECCA_INSTANTIATE(64)
BECCA_INSTANTIATE(256)
BECCA_INSTANTIATE(1024)

#undef BECCA_INSTANTIATE

}  // namespace becca

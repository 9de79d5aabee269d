// States of the S-Learning Engine: binary vectors (paper II.C: "a vector of ones and zeros,
// representing an array of neurons that are either firing or at rest").
//
// A State<W> is a std::bitset<W>; a problem with n_bits < W leaves bits [n_bits, W) at zero.
// The sequence library keeps its states as arrays of 64-bit words for its hot loops; the
// helpers here convert between the two and test "is a subset of", the one relation the
// engine matches on.
#pragma once

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace becca {

template <std::size_t W>
using State = std::bitset<W>;

// The splitmix64 finalizer: a 64-bit mixing function for the hashes of states and windows
// (the library's duplicate index, the recorder's candidate table).
inline std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return x;
}

// Number of 64-bit words of a W-bit state (the library requires W to be a multiple of 64).
template <std::size_t W>
inline constexpr std::size_t kWordsPerState = W / 64;

// A state as little-endian 64-bit words: bit i of the state is bit (i % 64) of word i / 64.
template <std::size_t W>
using StateWords = std::array<std::uint64_t, kWordsPerState<W>>;

// True when every bit set in `part` is also set in `whole` (part ⊆ whole).
template <std::size_t W>
bool is_subset(const State<W>& part, const State<W>& whole) {
  return (part & ~whole).none();
}

// The same test on word arrays of `n_words` words each.
inline bool words_subset(const std::uint64_t* part, const std::uint64_t* whole, std::size_t n_words) {
  for (std::size_t j = 0; j < n_words; ++j)
    if (part[j] & ~whole[j]) return false;
  return true;
}

// True when the two word arrays of `n_words` words are equal (an inline loop: std::array's
// operator== calls memcmp, which costs more than the compare for one to sixteen words).
inline bool words_equal(const std::uint64_t* a, const std::uint64_t* b, std::size_t n_words) {
  for (std::size_t j = 0; j < n_words; ++j)
    if (a[j] != b[j]) return false;
  return true;
}

namespace detail {
// A hint to fetch the memory at `address` into the caches (no effect where unsupported, and
// never a fault); used by the library's scans to ask for the matches ahead.
inline void prefetch(const void* address) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(address);
#else
  (void)address;
#endif
}
}  // namespace detail

inline bool words_any(const std::uint64_t* words, std::size_t n_words) {
  for (std::size_t j = 0; j < n_words; ++j)
    if (words[j]) return true;
  return false;
}

namespace detail {
// Whether a State<W>'s object representation is its words, little-endian (bit i of the state
// is bit i % 64 of word i / 64), as in libstdc++ and libc++ on 64-bit targets. The standard
// does not promise it, so it is checked once, on a state with bits in both words and at their
// edges; where it fails, the conversions below take the portable path.
inline bool bitset_is_words() {
  static const bool native = [] {
    if (sizeof(State<128>) != 2 * sizeof(std::uint64_t) || !std::is_trivially_copyable<State<128>>::value)
      return false;
    State<128> probe;
    for (const std::size_t bit : {0, 1, 63, 64, 66, 127}) probe.set(bit);
    std::uint64_t words[2];
    std::memcpy(words, &probe, sizeof words);
    return words[0] == (std::uint64_t{1} | std::uint64_t{2} | (std::uint64_t{1} << 63)) &&
           words[1] == (std::uint64_t{1} | std::uint64_t{4} | (std::uint64_t{1} << 63));
  }();
  return native;
}

template <std::size_t W>
constexpr bool kBitsetSizeIsWords = sizeof(State<W>) == sizeof(StateWords<W>) &&
                                    std::is_trivially_copyable<State<W>>::value;

// The portable conversions (std::bitset exposes no word access): (W/64)^2 word operations.
template <std::size_t W>
StateWords<W> to_words_portable(const State<W>& state) {
  StateWords<W> words{};
  const State<W> low(~std::uint64_t{0});
  for (std::size_t j = 0; j < words.size(); ++j) words[j] = ((state >> (64 * j)) & low).to_ullong();
  return words;
}
template <std::size_t W>
State<W> from_words_portable(const std::uint64_t* words) {
  State<W> state;
  for (std::size_t j = 0; j < kWordsPerState<W>; ++j) state |= State<W>(words[j]) << (64 * j);
  return state;
}
}  // namespace detail

template <std::size_t W>
StateWords<W> to_words(const State<W>& state) {
  static_assert(W % 64 == 0, "state width must be a multiple of 64");
  StateWords<W> words{};
  if constexpr (W == 64) {
    words[0] = state.to_ullong();
  } else {
    if constexpr (detail::kBitsetSizeIsWords<W>) {
      if (detail::bitset_is_words()) {  // a copy: W / 64 words
        std::memcpy(words.data(), &state, sizeof words);
        return words;
      }
    }
    words = detail::to_words_portable<W>(state);
  }
  return words;
}

template <std::size_t W>
State<W> from_words(const std::uint64_t* words) {
  static_assert(W % 64 == 0, "state width must be a multiple of 64");
  State<W> state;
  if constexpr (W == 64) {
    state = State<W>(words[0]);
  } else {
    if constexpr (detail::kBitsetSizeIsWords<W>) {
      if (detail::bitset_is_words()) {
        std::memcpy(static_cast<void*>(&state), words, sizeof(StateWords<W>));
        return state;
      }
    }
    state = detail::from_words_portable<W>(words);
  }
  return state;
}

// `state` at another width: bits [0, min(To, From)) copied, any others zero. Word by word
// (min(To, From) / 64 words).
template <std::size_t To, std::size_t From>
State<To> resize_state(const State<From>& state) {
  if constexpr (To == From) {
    return state;
  } else {
    const auto from = to_words<From>(state);
    std::uint64_t words[kWordsPerState<To>] = {};
    constexpr std::size_t n = (To < From ? To : From) / 64;
    for (std::size_t j = 0; j < n; ++j) words[j] = from[j];
    return from_words<To>(words);
  }
}

// A mask of bits [0, n_bits): used to check that nothing is set at or above n_bits.
template <std::size_t W>
State<W> low_bits_mask(std::size_t n_bits) {
  State<W> mask;
  for (std::size_t i = 0; i < n_bits && i < W; ++i) mask.set(i);
  return mask;
}

// True when no bit at index >= n_bits is set.
template <std::size_t W>
bool fits_in(const State<W>& state, std::size_t n_bits) {
  if (n_bits >= W) return true;
  const auto words = to_words<W>(state);
  if (words[n_bits / 64] >> (n_bits % 64)) return false;  // the bits of n_bits' word from it on
  for (std::size_t j = n_bits / 64 + 1; j < words.size(); ++j)
    if (words[j]) return false;
  return true;
}

}  // namespace becca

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

template <std::size_t W>
StateWords<W> to_words(const State<W>& state) {
  static_assert(W % 64 == 0, "state width must be a multiple of 64");
  StateWords<W> words{};
  if constexpr (W == 64) {
    words[0] = state.to_ullong();
  } else {
    // Portable: std::bitset exposes no word access. Cost (W/64)^2 word operations, paid once
    // per state crossing the API, never inside a scan.
    const State<W> low(~std::uint64_t{0});
    for (std::size_t j = 0; j < words.size(); ++j) words[j] = ((state >> (64 * j)) & low).to_ullong();
  }
  return words;
}

template <std::size_t W>
State<W> from_words(const std::uint64_t* words) {
  static_assert(W % 64 == 0, "state width must be a multiple of 64");
  State<W> state;
  for (std::size_t j = 0; j < kWordsPerState<W>; ++j) state |= State<W>(words[j]) << (64 * j);
  return state;
}

// `state` at another width: bits [0, min(To, From)) copied, any others zero. Costs one bit
// test per bit of the narrower width.
template <std::size_t To, std::size_t From>
State<To> resize_state(const State<From>& state) {
  if constexpr (To == From) {
    return state;
  } else {
    State<To> out;
    constexpr std::size_t n = To < From ? To : From;
    for (std::size_t i = 0; i < n; ++i)
      if (state[i]) out.set(i);
    return out;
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
  return (state >> n_bits).none();
}

}  // namespace becca

// The agent's random numbers: numpy's default generator, written anew in C++ so the C++ Agent
// draws exactly the stream the Python Agent draws (issue 34, "Behaviour unchanged").
//
// The Python Agent makes its generator with `np.random.default_rng(seed)` and draws only
// `rng.random()` (the Planner's exploration coin and its choice of an exploratory command).
// Three pieces reproduce that, bit for bit:
//
// - SeedSequence: numpy's seeding of a bit generator from an int (or a list of ints). The seed
//   is cut into 32-bit words (least significant first), hashed into a pool of 4 words, and the
//   pool is hashed again into as many words as the generator's state needs. The hash is
//   Melissa O'Neill's seed_seq replacement ("Developing a seed_seq alternative", pcg-random.org,
//   2015) with numpy's constants; numpy's documentation of numpy.random.SeedSequence describes
//   the entropy pool. Spawned children (spawn_key) are not supported: default_rng(int) has none.
// - PCG64: O'Neill's PCG family member "XSL RR 128/64" (M. E. O'Neill, "PCG: A Family of Simple
//   Fast Space-Efficient Statistically Good Algorithms for Random Number Generation", 2014):
//   a 128-bit linear congruential generator, state' = state * M + inc, whose 64-bit output is
//   the xor of the new state's two halves rotated right by the state's top 6 bits. numpy's
//   conventions: the state is advanced before each output; seeding from (initstate, initseq)
//   sets inc = 2 * initseq + 1, state = 0, steps once, adds initstate and steps again;
//   `advance(delta)` jumps delta steps (delta modulo 2^128) and forgets a buffered 32-bit half;
//   a 32-bit draw uses the low half of a 64-bit output and keeps the high half for the next one
//   (has_uint32, uinteger).
// - random(): numpy's Generator.random(), a double in [0, 1): the top 53 bits of a 64-bit draw
//   times 2^-53.
//
// The state exports and imports in numpy's terms (PCG64's `bit_generator.state` dict: state, inc,
// has_uint32, uinteger), so an Agent's generator saved from Python continues in C++ and back.
// Needs a compiler with unsigned __int128 (GCC, Clang).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if !defined(__SIZEOF_INT128__)
#error "becca/agent/random.hpp needs a compiler with unsigned __int128 (GCC or Clang)"
#endif

namespace becca::agent {

using uint128 = unsigned __int128;

// A 128-bit value from its two 64-bit halves, and the halves back (numpy writes the 128-bit
// state and increment as Python ints; the bindings pass them as halves).
constexpr uint128 make_uint128(std::uint64_t high, std::uint64_t low) {
  return (static_cast<uint128>(high) << 64) | low;
}
constexpr std::uint64_t high_half(uint128 value) { return static_cast<std::uint64_t>(value >> 64); }
constexpr std::uint64_t low_half(uint128 value) { return static_cast<std::uint64_t>(value); }

// numpy's SeedSequence for a given entropy (no spawn key).
class SeedSequence {
 public:
  static constexpr std::size_t kDefaultPoolSize = 4;  // 32-bit words (numpy's DEFAULT_POOL_SIZE)

  // `entropy`: the seed as 32-bit words, least significant first (entropy_words() cuts a
  // 64-bit seed; a list seed is the concatenation of its elements' words). An empty entropy
  // is numpy's empty list seed (the seed 0 is one word 0). `pool_size` >= 4, else
  // std::invalid_argument.
  explicit SeedSequence(std::vector<std::uint32_t> entropy, std::size_t pool_size = kDefaultPoolSize);
  explicit SeedSequence(std::uint64_t seed) : SeedSequence(entropy_words(seed)) {}

  // The 32-bit words numpy makes of a non-negative int: one word below 2^32, else as many as
  // it needs (0 is one word 0).
  static std::vector<std::uint32_t> entropy_words(std::uint64_t seed);

  // 128 bits from the operating system (std::random_device), as numpy takes for seed=None.
  static std::vector<std::uint32_t> fresh_entropy();

  const std::vector<std::uint32_t>& entropy() const { return entropy_; }
  const std::vector<std::uint32_t>& pool() const { return pool_; }

  // numpy's generate_state(n_words, np.uint32) and generate_state(n_words, np.uint64) (the
  // 64-bit words are pairs of 32-bit ones, the first the low half).
  std::vector<std::uint32_t> generate_state32(std::size_t n_words) const;
  std::vector<std::uint64_t> generate_state64(std::size_t n_words) const;

 private:
  std::vector<std::uint32_t> entropy_;
  std::vector<std::uint32_t> pool_;
};

// PCG64's whole state, as numpy's `PCG64().state` names it.
struct PCG64State {
  uint128 state = 0;
  uint128 inc = 1;        // numpy does not require it to be odd; an odd one gives the full period
  bool has_uint32 = false;  // a 32-bit half is buffered for the next 32-bit draw
  std::uint32_t uinteger = 0;  // that half (numpy keeps it even when has_uint32 is false)

  friend bool operator==(const PCG64State& a, const PCG64State& b) {
    return a.state == b.state && a.inc == b.inc && a.has_uint32 == b.has_uint32 && a.uinteger == b.uinteger;
  }
  friend bool operator!=(const PCG64State& a, const PCG64State& b) { return !(a == b); }
};

// numpy's PCG64 bit generator with Generator.random() on top. Not thread-safe: one per Agent,
// used under the Agent's lock.
class PCG64 {
 public:
  // The 128-bit LCG multiplier of PCG's 128-bit generators (O'Neill's default).
  static constexpr uint128 kMultiplier = make_uint128(0x2360ED051FC65DA4ULL, 0x4385DF649FCCF645ULL);
  // numpy's PCG64.jumped() step, 210306068529402873165736369884012333109 draws (numpy's docs).
  static constexpr uint128 kJumpStep = make_uint128(0x9E3779B97F4A7C15ULL, 0xF39CC0605CEDC835ULL);

  // The generator of np.random.PCG64(seed) / np.random.default_rng(seed).
  explicit PCG64(std::uint64_t seed) : PCG64(SeedSequence(seed)) {}
  explicit PCG64(const SeedSequence& seeds);
  // A generator seeded from the operating system (np.random.default_rng() without a seed).
  static PCG64 from_fresh_entropy();
  // A generator continuing from `state` (numpy's `bit_generator.state = ...`).
  static PCG64 from_state(const PCG64State& state);

  // PCG's seeding from an initial state and a stream selector (numpy's pcg64_set_seed).
  void seed(uint128 initstate, uint128 initseq);

  std::uint64_t next64() {
    step();
    return output(state_.state);
  }
  std::uint32_t next32();
  // Generator.random(): a double in [0, 1) with 53 random bits.
  double random() { return static_cast<double>(next64() >> 11) * (1.0 / 9007199254740992.0); }

  // Jump `delta` steps ahead (delta is taken modulo 2^128, so a "negative" one goes back) in
  // O(log delta), as numpy's advance(); the buffered 32-bit half is dropped.
  void advance(uint128 delta);
  // A copy jumped `jumps` * kJumpStep steps ahead (numpy's jumped(jumps)).
  PCG64 jumped(std::uint64_t jumps = 1) const;

  const PCG64State& state() const { return state_; }
  void set_state(const PCG64State& state) { state_ = state; }

 private:
  PCG64() = default;
  void step() { state_.state = state_.state * kMultiplier + state_.inc; }
  static std::uint64_t output(uint128 state) {
    const auto folded = static_cast<std::uint64_t>(state >> 64) ^ static_cast<std::uint64_t>(state);
    const unsigned rotation = static_cast<unsigned>(state >> 122);
    return (folded >> rotation) | (folded << ((64U - rotation) & 63U));
  }

  PCG64State state_;
};

}  // namespace becca::agent

// numpy's SeedSequence and PCG64 (see random.hpp for the algorithms and their sources).
#include "becca/agent/random.hpp"

#include <random>
#include <stdexcept>
#include <string>
#include <utility>

namespace becca::agent {

namespace {

// The hash constants of numpy's SeedSequence (O'Neill's seed_seq alternative).
constexpr std::uint32_t kInitA = 0x43b0d7e5U;      // first multiplier of the entropy hash
constexpr std::uint32_t kMultA = 0x931e8875U;      // its step
constexpr std::uint32_t kInitB = 0x8b51f9ddU;      // first multiplier of the output hash
constexpr std::uint32_t kMultB = 0x58f38dedU;      // its step
constexpr std::uint32_t kMixLeft = 0xca01f9ddU;    // weights of the pool mix
constexpr std::uint32_t kMixRight = 0x4973f715U;
constexpr unsigned kXorShift = 16;                 // half a 32-bit word

// Hashes one word with a multiplier that changes at every call (the caller keeps it).
std::uint32_t hash_word(std::uint32_t value, std::uint32_t& multiplier) {
  value ^= multiplier;
  multiplier *= kMultA;
  value *= multiplier;
  return value ^ (value >> kXorShift);
}

std::uint32_t mix(std::uint32_t into, std::uint32_t from) {
  const std::uint32_t result = kMixLeft * into - kMixRight * from;
  return result ^ (result >> kXorShift);
}

}  // namespace

SeedSequence::SeedSequence(std::vector<std::uint32_t> entropy, std::size_t pool_size)
    : entropy_(std::move(entropy)), pool_(pool_size, 0U) {
  if (pool_size < kDefaultPoolSize) {
    throw std::invalid_argument("SeedSequence: pool_size must be at least " + std::to_string(kDefaultPoolSize) +
                                ", got " + std::to_string(pool_size));
  }
  // Fill the pool with the hashed entropy (zeros where it is shorter), let every pool word mix
  // into every other, then fold in the entropy words the pool had no room for.
  std::uint32_t multiplier = kInitA;
  for (std::size_t i = 0; i < pool_.size(); ++i) {
    pool_[i] = hash_word(i < entropy_.size() ? entropy_[i] : 0U, multiplier);
  }
  for (std::size_t source = 0; source < pool_.size(); ++source) {
    for (std::size_t target = 0; target < pool_.size(); ++target) {
      if (source != target) pool_[target] = mix(pool_[target], hash_word(pool_[source], multiplier));
    }
  }
  for (std::size_t source = pool_.size(); source < entropy_.size(); ++source) {
    for (std::size_t target = 0; target < pool_.size(); ++target) {
      pool_[target] = mix(pool_[target], hash_word(entropy_[source], multiplier));
    }
  }
}

std::vector<std::uint32_t> SeedSequence::entropy_words(std::uint64_t seed) {
  std::vector<std::uint32_t> words{static_cast<std::uint32_t>(seed)};
  if (seed >> 32) words.push_back(static_cast<std::uint32_t>(seed >> 32));
  return words;
}

std::vector<std::uint32_t> SeedSequence::fresh_entropy() {
  std::random_device device;
  std::vector<std::uint32_t> words(4);
  for (auto& word : words) word = static_cast<std::uint32_t>(device());
  return words;
}

std::vector<std::uint32_t> SeedSequence::generate_state32(std::size_t n_words) const {
  std::vector<std::uint32_t> out(n_words);
  std::uint32_t multiplier = kInitB;
  for (std::size_t i = 0; i < n_words; ++i) {
    std::uint32_t value = pool_[i % pool_.size()] ^ multiplier;  // the pool, cycled
    multiplier *= kMultB;
    value *= multiplier;
    out[i] = value ^ (value >> kXorShift);
  }
  return out;
}

std::vector<std::uint64_t> SeedSequence::generate_state64(std::size_t n_words) const {
  const std::vector<std::uint32_t> halves = generate_state32(2 * n_words);
  std::vector<std::uint64_t> out(n_words);
  for (std::size_t i = 0; i < n_words; ++i) {
    out[i] = static_cast<std::uint64_t>(halves[2 * i]) | (static_cast<std::uint64_t>(halves[2 * i + 1]) << 32);
  }
  return out;
}

PCG64::PCG64(const SeedSequence& seeds) {
  // numpy draws four 64-bit words: the first two (high, low) are the initial state, the other
  // two the stream selector.
  const std::vector<std::uint64_t> words = seeds.generate_state64(4);
  seed(make_uint128(words[0], words[1]), make_uint128(words[2], words[3]));
}

PCG64 PCG64::from_fresh_entropy() { return PCG64(SeedSequence(SeedSequence::fresh_entropy())); }

PCG64 PCG64::from_state(const PCG64State& state) {
  PCG64 generator;
  generator.state_ = state;
  return generator;
}

void PCG64::seed(uint128 initstate, uint128 initseq) {
  state_ = PCG64State{};
  state_.state = 0;
  state_.inc = (initseq << 1) | 1U;
  step();
  state_.state += initstate;
  step();
}

std::uint32_t PCG64::next32() {
  if (state_.has_uint32) {
    state_.has_uint32 = false;
    return state_.uinteger;
  }
  const std::uint64_t draw = next64();
  state_.has_uint32 = true;
  state_.uinteger = static_cast<std::uint32_t>(draw >> 32);
  return static_cast<std::uint32_t>(draw);
}

void PCG64::advance(uint128 delta) {
  // n steps of x -> a x + c are x -> A x + C with A = a^n and C = c (a^(n-1) + ... + 1); both
  // are built by squaring (F. Brown, "Random number generation with arbitrary strides", 1994).
  uint128 total_multiplier = 1;
  uint128 total_increment = 0;
  uint128 multiplier = kMultiplier;
  uint128 increment = state_.inc;
  while (delta != 0) {
    if (delta & 1U) {
      total_multiplier *= multiplier;
      total_increment = total_increment * multiplier + increment;
    }
    increment *= multiplier + 1;
    multiplier *= multiplier;
    delta >>= 1;
  }
  state_.state = total_multiplier * state_.state + total_increment;
  state_.has_uint32 = false;
  state_.uinteger = 0;
}

PCG64 PCG64::jumped(std::uint64_t jumps) const {
  PCG64 copy = *this;
  copy.advance(kJumpStep * jumps);
  return copy;
}

}  // namespace becca::agent

// The benchmark workload shared by bench_library and bench_chains: states imitating the arm
// world's (paper Table I), 246 bits in 15 groups, one bit set per group (15 bits per state).
// A stored sequence starts at a state drawn from a pool of visited states, either the full
// state or (like an intersection sequence) a subset of it with each bit kept with probability
// 1/2; its other 1..4 elements are random full states (or, with rest_from_pool, further visited
// states, so that sequences end where others begin), and about a third of the sequences end in
// the goal ("hand within 4 cm", radial-error bin 0).
#pragma once

#include <becca/core/sequence_library.hpp>
#include <becca/core/state.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <random>
#include <vector>

namespace bench {

constexpr std::size_t W = 256;
using State = becca::State<W>;
using Library = becca::SequenceLibrary<W>;

// Table I of the paper: sizes of the 15 groups of the 246-bit state, in order.
constexpr std::array<std::size_t, 15> kGroupSizes = {4, 4, 4, 4, 10, 10, 10, 8, 36, 11, 13, 55, 65, 6, 6};
constexpr std::size_t kNBits = 246;
constexpr std::size_t kRadialErrorGroup = 6;  // its bin 0 is the goal bit
constexpr std::size_t kPoolSize = 5000;       // visited states that sequences start from

inline std::size_t group_start(std::size_t group) {
  std::size_t start = 0;
  for (std::size_t g = 0; g < group; ++g) start += kGroupSizes[g];
  return start;
}

inline State random_full_state(std::mt19937_64& rng) {
  State s;
  std::size_t start = 0;
  for (const std::size_t size : kGroupSizes) {
    s.set(start + std::uniform_int_distribution<std::size_t>(0, size - 1)(rng));
    start += size;
  }
  return s;
}

struct Workload {
  std::vector<std::vector<State>> sequences;
  std::vector<State> queries;
};

inline Workload make_workload(std::size_t size, std::size_t n_queries, const std::vector<State>& pool,
                       std::mt19937_64& rng, std::size_t goal_bit, bool rest_from_pool = false) {
  Workload w;
  w.sequences.reserve(size);
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1), length(2, 5);
  std::bernoulli_distribution half(0.5), third(0.3);
  for (std::size_t i = 0; i < size; ++i) {
    std::vector<State> seq;
    State first = pool[pick(rng)];
    if (half(rng))
      for (std::size_t b = 0; b < kNBits; ++b)
        if (first[b] && half(rng)) first.reset(b);
    seq.push_back(first);
    const std::size_t n = length(rng);
    for (std::size_t k = 1; k < n; ++k) seq.push_back(rest_from_pool ? pool[pick(rng)] : random_full_state(rng));
    if (third(rng)) seq.back().set(goal_bit);
    w.sequences.push_back(std::move(seq));
  }
  for (std::size_t q = 0; q < n_queries; ++q) w.queries.push_back(pool[pick(rng)]);
  return w;
}

using Clock = std::chrono::steady_clock;

template <class F>
double median_seconds(std::size_t repeats, F&& f) {
  std::vector<double> t;
  for (std::size_t r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace bench

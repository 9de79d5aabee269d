// Helpers shared by the engine's C++ tests.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <random>

#include "becca/core/state.hpp"

namespace becca_test {

// The state of width W with exactly the listed bits set.
template <std::size_t W = 64>
becca::State<W> bits(std::initializer_list<int> set) {
  becca::State<W> s;
  for (int b : set) s.set(static_cast<std::size_t>(b));
  return s;
}

// A random state of width W: up to most_bits draws (with repeats) among bits 0..n_bits-1.
template <std::size_t W>
becca::State<W> random_state(std::mt19937_64& rng, std::size_t n_bits, std::size_t most_bits) {
  becca::State<W> s;
  const std::size_t count = std::uniform_int_distribution<std::size_t>(0, most_bits)(rng);
  for (std::size_t i = 0; i < count; ++i) s.set(std::uniform_int_distribution<std::size_t>(0, n_bits - 1)(rng));
  return s;
}

}  // namespace becca_test

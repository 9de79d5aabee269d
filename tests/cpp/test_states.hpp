// Helpers shared by the engine's C++ tests.
#pragma once

#include <cstddef>
#include <initializer_list>

#include "becca/core/state.hpp"

namespace becca_test {

// The state of width W with exactly the listed bits set.
template <std::size_t W = 64>
becca::State<W> bits(std::initializer_list<int> set) {
  becca::State<W> s;
  for (int b : set) s.set(static_cast<std::size_t>(b));
  return s;
}

}  // namespace becca_test

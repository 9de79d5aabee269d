// Which state width carries n_bits bits. The engine's objects are templates over the state
// width W (a multiple of 64); the library instantiates three of them (64, 256, 1024:
// engine_instantiations.cpp) and an object of n_bits bits is built at the smallest of those
// that holds n_bits. This header is the one place that says so: the Python bindings, the
// Agent and a C++ controller all choose through width_for() / at_width().
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

namespace becca {

// The widest state: the most bits a state can have (Python's bc.MAX_BITS).
inline constexpr std::size_t kMaxBits = 1024;

// The instantiated widths, narrowest first.
inline constexpr std::array<std::size_t, 3> kStateWidths{64, 256, 1024};

// Throws std::invalid_argument ("n_bits must be between 1 and 1024, got ...") unless
// 1 <= n_bits <= kMaxBits.
inline std::size_t checked_n_bits(long long n_bits) {
  if (n_bits < 1 || n_bits > static_cast<long long>(kMaxBits))
    throw std::invalid_argument("n_bits must be between 1 and " + std::to_string(kMaxBits) + ", got " +
                                std::to_string(n_bits));
  return static_cast<std::size_t>(n_bits);
}

// The smallest instantiated width that carries n_bits bits. Throws std::invalid_argument
// unless 1 <= n_bits <= kMaxBits.
inline std::size_t width_for(std::size_t n_bits) {
  if (n_bits < 1 || n_bits > kMaxBits)
    throw std::invalid_argument("n_bits must be between 1 and " + std::to_string(kMaxBits) + ", got " +
                                std::to_string(n_bits));
  for (std::size_t w : kStateWidths)
    if (n_bits <= w) return w;
  return kMaxBits;  // not reached
}

// A compile-time width, passed to the callable of at_width().
template <std::size_t W>
using Width = std::integral_constant<std::size_t, W>;

// Calls f(Width<W>{}) for W = width_for(n_bits) and returns what it returns. Throws as
// width_for() does.
template <class F>
decltype(auto) at_width(std::size_t n_bits, F&& f) {
  switch (width_for(n_bits)) {
    case 64:
      return std::forward<F>(f)(Width<64>{});
    case 256:
      return std::forward<F>(f)(Width<256>{});
    default:
      return std::forward<F>(f)(Width<1024>{});
  }
}

// One T<W> for each instantiated width (a std::variant): an object whose width is chosen at
// run time by width_for().
template <template <std::size_t> class T>
using ByWidth = std::variant<T<64>, T<256>, T<1024>>;

static_assert(kStateWidths.back() == kMaxBits, "the widest width is kMaxBits");

}  // namespace becca

// The C++ learner's random numbers (becca::agent::PCG64) are numpy's: this prints the first
// draws of np.random.default_rng(seed).random(), computed in C++.
//   ./random_stream 10 3
//   python -c "import numpy as np; print(*np.random.default_rng(10).random(3), sep='\n')"
// print the same numbers (the first with 17 significant digits, so they round-trip exactly).
#include <becca/agent/random.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SEED COUNT  (SEED an int >= 0 below 2**64)\n", argv[0]);
    return 2;
  }
  try {
    const std::uint64_t seed = std::stoull(argv[1]);
    const long count = std::stol(argv[2]);
    becca::agent::PCG64 generator(seed);
    for (long i = 0; i < count; ++i) std::printf("%.17g\n", generator.random());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "random_stream: %s\n", e.what());
    return 2;
  }
  return 0;
}

// Fuzz target for the library and engine file parsers (persistence.hpp, docs/file-formats.md).
//
// One input is tried as a library file and as an engine file, at every width (64, 256, 1024),
// from memory (deserialize_*) and streamed from a file (load_*). The oracle, beyond "no
// crash, no sanitizer report, only FormatError / IoError":
//   - the in-memory and the streamed loader agree (both refuse, or both load the same bytes);
//   - whatever loads saves bytes that load again to the same bytes (a file the library
//     writes always loads);
//   - a loaded engine keeps working: observe, plans, chains and another round trip.
//
// Built two ways:
//   - with libFuzzer (clang -fsanitize=fuzzer, BECCA_FUZZ_LIBFUZZER): LLVMFuzzerTestOneInput
//     plus LLVMFuzzerCustomMutator, which recomputes the CRC-32 trailer after libFuzzer's
//     mutation so the parser itself is reached, not only the checksum;
//   - standalone (any compiler; CI builds it under ASan/UBSan): `fuzz_persistence CORPUS_DIR
//     [CASES] [SEED]` mutates the corpus files with the same CRC-fixing mutator, CASES times
//     (default 2000), deterministically from SEED.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <unistd.h>

#include "becca/core/checksum.hpp"
#include "becca/core/persistence.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "fuzz_persistence: property violated: " << what << "\n";
  std::abort();
}

std::string temp_path() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("becca-fuzz-" + std::to_string(::getpid()) + ".bin")).string();
  return path;
}

void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// Exercises a loaded engine a little: nothing may throw but the documented errors.
template <std::size_t W>
void exercise_unguarded(becca::Engine<W>& engine) {
  const std::size_t n_bits = engine.n_bits();
  becca::State<W> state, goal_mask;
  state.set(0);
  goal_mask.set(n_bits - 1);
  const becca::Goal<W> goal(goal_mask);
  engine.observe(state, goal);
  const auto plans = engine.plans(goal, true);
  if (!plans.empty() && plans[0].reaches_goal) engine.follow(plans[0].id, plans[0].steps_to_goal);
  becca::ChainLimits limits;
  limits.node_budget = 50;
  engine.chains(goal, limits);
  engine.observe(goal_mask, goal);
  const Bytes again = becca::serialize(engine);
  const Bytes twice = becca::serialize(becca::deserialize_engine<W>(again.data(), again.size()));
  if (again != twice) fail("an exercised engine does not round-trip");
}

template <std::size_t W>
void exercise(becca::Engine<W>& engine) {
  try {
    exercise_unguarded(engine);
  } catch (const std::overflow_error&) {
    // a file whose next_id is the last id: a new sequence is refused (documented)
  }
}

template <std::size_t W, class Object, class FromMemory, class FromFile>
void try_kind(const std::uint8_t* data, std::size_t size, FromMemory from_memory, FromFile from_file) {
  bool memory_ok = false, file_ok = false;
  Bytes memory_bytes, file_bytes;
  try {
    const Object loaded = from_memory(data, size);
    memory_bytes = becca::serialize(loaded);
    memory_ok = true;
  } catch (const becca::FormatError&) {
  }
  write_file(temp_path(), data, size);
  try {
    const Object loaded = from_file(temp_path());
    file_bytes = becca::serialize(loaded);
    file_ok = true;
  } catch (const becca::FormatError&) {
  } catch (const becca::IoError&) {
  }
  if (memory_ok != file_ok) fail("the in-memory and the streamed loader disagree on acceptance");
  if (!memory_ok) return;
  if (memory_bytes != file_bytes) fail("the in-memory and the streamed loader load different contents");
  // What was loaded saves bytes that load again to the same bytes.
  Object reloaded = from_memory(memory_bytes.data(), memory_bytes.size());
  if (becca::serialize(reloaded) != memory_bytes) fail("a loaded object does not round-trip");
  if constexpr (std::is_same_v<Object, becca::Engine<W>>) exercise<W>(reloaded);
}

template <std::size_t W>
void try_width(const std::uint8_t* data, std::size_t size) {
  try_kind<W, becca::SequenceLibrary<W>>(
      data, size, [](const std::uint8_t* d, std::size_t n) { return becca::deserialize_library<W>(d, n); },
      [](const std::string& p) { return becca::load_library<W>(p); });
  try_kind<W, becca::Engine<W>>(
      data, size, [](const std::uint8_t* d, std::size_t n) { return becca::deserialize_engine<W>(d, n); },
      [](const std::string& p) { return becca::load_engine<W>(p); });
}

void fix_crc(std::uint8_t* data, std::size_t size) {
  if (size < 4) return;
  const std::uint32_t crc = becca::crc32(data, size - 4);
  for (int i = 0; i < 4; ++i) data[size - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

// Values that sit on the bounds the loader checks.
constexpr std::uint64_t kInteresting[] = {0,
                                          1,
                                          2,
                                          5,
                                          16,
                                          17,
                                          64,
                                          255,
                                          256,
                                          1024,
                                          1u << 31,
                                          0xFFFFFFFFull,
                                          1ull << 33,
                                          becca::kMaxId - 1,
                                          becca::kMaxId,
                                          becca::kMaxId + 1,
                                          ~std::uint64_t{0}};

// One mutation of `bytes` (resized as needed, at most max_size), then usually the CRC fixed.
Bytes mutate(Bytes bytes, std::mt19937_64& rng, std::size_t max_size) {
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const int mutations = 1 + static_cast<int>(pick(4));
  for (int m = 0; m < mutations; ++m) {
    switch (pick(7)) {
      case 0:  // flip a bit
        if (!bytes.empty()) bytes[pick(bytes.size())] ^= static_cast<std::uint8_t>(1u << pick(8));
        break;
      case 1:  // set a byte
        if (!bytes.empty()) bytes[pick(bytes.size())] = static_cast<std::uint8_t>(rng());
        break;
      case 2:  // an interesting 64-bit or 32-bit value at a random offset
        if (bytes.size() >= 8) {
          const std::uint64_t v = kInteresting[pick(std::size(kInteresting))];
          const std::size_t width = pick(2) ? 8 : 4;
          const std::size_t at = pick(bytes.size() - width + 1);
          for (std::size_t i = 0; i < width; ++i) bytes[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
        }
        break;
      case 3:  // truncate
        bytes.resize(pick(bytes.size() + 1));
        break;
      case 4: {  // insert a few bytes
        const std::size_t at = pick(bytes.size() + 1);
        const std::size_t n = 1 + pick(24);
        Bytes extra(n);
        for (auto& b : extra) b = static_cast<std::uint8_t>(rng());
        bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at), extra.begin(), extra.end());
        break;
      }
      case 5: {  // erase a few bytes
        if (bytes.empty()) break;
        const std::size_t at = pick(bytes.size());
        const std::size_t n = std::min(bytes.size() - at, 1 + pick(24));
        bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.begin() + static_cast<std::ptrdiff_t>(at + n));
        break;
      }
      default:  // duplicate a block (repeats records, states, candidates)
        if (bytes.size() > 8) {
          const std::size_t at = pick(bytes.size() - 8);
          const std::size_t n = std::min(bytes.size() - at, 8 + pick(64));
          Bytes block(bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.begin() + static_cast<std::ptrdiff_t>(at + n));
          bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at), block.begin(), block.end());
        }
        break;
    }
  }
  if (bytes.size() > max_size) bytes.resize(max_size);
  if (pick(16) != 0) fix_crc(bytes.data(), bytes.size());  // 15 in 16: reach the parser
  return bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try_width<64>(data, size);
  try_width<256>(data, size);
  try_width<1024>(data, size);
  return 0;
}

#ifdef BECCA_FUZZ_LIBFUZZER
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

// libFuzzer's own mutation, then the CRC trailer recomputed (3 times in 4).
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  const std::size_t n = LLVMFuzzerMutate(data, size, max_size);
  if (seed % 4 != 0) fix_crc(data, n);
  return n;
}
#else
int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: fuzz_persistence CORPUS_DIR [CASES] [SEED]\n";
    return 2;
  }
  const long cases = argc > 2 ? std::atol(argv[2]) : 2000;
  std::mt19937_64 rng(argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1);
  std::vector<Bytes> corpus;
  for (const auto& entry : std::filesystem::directory_iterator(argv[1])) {
    std::ifstream file(entry.path(), std::ios::binary);
    corpus.emplace_back(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  }
  if (corpus.empty()) {
    std::cerr << "fuzz_persistence: empty corpus " << argv[1] << "\n";
    return 2;
  }
  for (const Bytes& seed_file : corpus) LLVMFuzzerTestOneInput(seed_file.data(), seed_file.size());
  long loaded = 0;
  for (long i = 0; i < cases; ++i) {
    const Bytes& base = corpus[static_cast<std::size_t>(rng() % corpus.size())];
    const Bytes input = mutate(base, rng, 1 << 16);
    LLVMFuzzerTestOneInput(input.data(), input.size());
    try {
      becca::deserialize_engine<1024>(input.data(), input.size());
      ++loaded;
    } catch (const becca::FormatError&) {
    }
  }
  std::filesystem::remove(temp_path());
  std::cout << "fuzz_persistence: " << cases << " mutated inputs from " << corpus.size()
            << " corpus files, no property violated (" << loaded << " loaded as an engine)\n";
  return 0;
}
#endif

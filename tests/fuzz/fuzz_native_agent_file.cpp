// Fuzz target for the C++ agent file reader (becca/agent/agent_file.hpp, version 2;
// docs/file-formats.md, "Agent files").
//
// One input is loaded from memory (from_bytes) and from a file (load). The oracle, beyond "no
// crash, no sanitizer report, only AgentFileError / IoError":
//   - the two loaders agree (both refuse, or both load an agent that saves the same bytes);
//   - a loaded agent saves bytes that load again to the same bytes;
//   - a loaded agent runs: 40 steps on states within its n_bits, a reset, a goal set again,
//     then another round trip, and nothing throws (a file that loads must be an agent that runs;
//     the one refusal allowed then is a counter pushed past its bound of 2^62 by those steps).
//
// Built two ways, as fuzz_persistence.cpp: with libFuzzer (BECCA_FUZZ_LIBFUZZER; a custom
// mutator recomputes the CRC-32 trailer so the parser is reached), or standalone:
//   fuzz_native_agent_file CORPUS_DIR [CASES] [SEED]
// mutates the corpus with a CRC-fixing mutator, deterministically from SEED.
//   fuzz_native_agent_file --make-corpus DIR
// writes the corpus (tests/fuzz/corpus_native_agent/): small agents of each preset, with a
// hazard and with extras, at widths 64, 256 and 1024, saved mid-run (one in the middle of a
// chain: a sub-goal set, the last decision a follow_chain).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include "becca/agent/agent_file.hpp"
#include "becca/core/checksum.hpp"

namespace {

using Bytes = std::vector<std::uint8_t>;
namespace ba = becca::agent;

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "fuzz_native_agent_file: property violated: " << what << "\n";
  std::abort();
}

std::string temp_path() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("becca-fuzz-agent-" + std::to_string(::getpid()) + ".bin")).string();
  return path;
}

void write_file(const std::string& path, const Bytes& bytes) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

Bytes bytes_of(const ba::LoadedAgent& loaded) {
  return std::visit([&](const auto& a) { return ba::to_bytes(*a, loaded.extras); }, loaded.agent);
}

// Steps an agent on states made from its own commands and a counter (within n_bits).
template <std::size_t W>
void exercise(ba::Agent<W>& agent) {
  const std::size_t n = agent.n_bits();
  becca::State<W> state;
  for (int t = 0; t < 40; ++t) {
    const becca::State<W> command = agent.step(state);
    state = command;
    state.set(static_cast<std::size_t>(t * 7) % n);
    if (t == 20) agent.reset();
  }
  if (agent.goal()) agent.set_goal(*agent.goal());
}

// Whether `what` refuses one of the counters that steps increment for passing 2^62.
bool step_counter_past_bound(const std::string& what) {
  static const char* const kCounters[] = {
      "agent file: steps: above 2^62", "agent file: projections_added: above 2^62",
      "planner state: 'steps' must be", "planner state: 'chains_started' must be",
      "planner state: 'junctions_reached' must be", "planner state: 'replans' must be",
      "planner state: 'empty_searches' must be", "goal_replay: 'seen' must be"};
  if (what.find("4611686018427387904") == std::string::npos && what.find("2^62") == std::string::npos) return false;
  for (const char* counter : kCounters)
    if (what.find(counter) != std::string::npos) return true;
  return false;
}

void try_input(const std::uint8_t* data, std::size_t size) {
  const Bytes input(data, data + size);
  bool memory_ok = false, file_ok = false;
  Bytes memory_bytes, file_bytes;
  try {
    memory_bytes = bytes_of(ba::from_bytes(input));
    memory_ok = true;
  } catch (const ba::AgentFileError&) {
  }
  write_file(temp_path(), input);
  try {
    file_bytes = bytes_of(ba::load(temp_path()));
    file_ok = true;
  } catch (const ba::AgentFileError&) {
  } catch (const becca::IoError&) {
  }
  if (memory_ok != file_ok) fail("the in-memory and the file loader disagree on acceptance");
  if (!memory_ok) return;
  if (memory_bytes != file_bytes) fail("the in-memory and the file loader load different agents");
  ba::LoadedAgent again = ba::from_bytes(memory_bytes);
  if (bytes_of(again) != memory_bytes) fail("a loaded agent does not round-trip");
  std::visit([](auto& a) { exercise(*a); }, again.agent);
  const Bytes after = bytes_of(again);
  try {
    if (bytes_of(ba::from_bytes(after)) != after) fail("an exercised agent does not round-trip");
  } catch (const ba::AgentFileError& e) {
    // A file may hold a counter at its bound (2^62); the 40 steps then pass it. (No run reaches
    // 2^62 steps.) Only the counters a step increments may be refused so; any other refusal is a
    // violation.
    const std::string what = e.what();
    if (!step_counter_past_bound(what)) fail("an exercised agent saves a file that does not load: " + what);
  }
}

void fix_crc(Bytes& bytes) {
  if (bytes.size() < 4) return;
  const std::uint32_t crc = becca::crc32(bytes.data(), bytes.size() - 4);
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

constexpr std::uint64_t kInteresting[] = {0, 1, 2, 3, 5, 16, 17, 63, 64, 255, 256, 1024, 1u << 31, 0xFFFFFFFFull,
                                          1ull << 40, 1ull << 62, (1ull << 63) - 1, ~std::uint64_t{0}};

Bytes mutate(Bytes bytes, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const int mutations = 1 + static_cast<int>(pick(3));
  for (int m = 0; m < mutations; ++m) {
    switch (pick(6)) {
      case 0:
        if (!bytes.empty()) bytes[pick(bytes.size())] ^= static_cast<std::uint8_t>(1u << pick(8));
        break;
      case 1:
        if (!bytes.empty()) bytes[pick(bytes.size())] = static_cast<std::uint8_t>(rng());
        break;
      case 2:
        if (bytes.size() >= 8) {
          const std::uint64_t v = kInteresting[pick(std::size(kInteresting))];
          const std::size_t width = pick(2) ? 8 : 1;
          const std::size_t at = pick(bytes.size() - width + 1);
          for (std::size_t i = 0; i < width; ++i) bytes[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
        }
        break;
      case 3:
        bytes.resize(pick(bytes.size() + 1));
        break;
      case 4: {
        const std::size_t at = pick(bytes.size() + 1);
        Bytes extra(1 + pick(16));
        for (auto& b : extra) b = static_cast<std::uint8_t>(rng());
        bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at), extra.begin(), extra.end());
        break;
      }
      default:
        if (!bytes.empty()) {
          const std::size_t at = pick(bytes.size());
          const std::size_t n = std::min(bytes.size() - at, 1 + pick(16));
          bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.begin() + static_cast<std::ptrdiff_t>(at + n));
        }
        break;
    }
  }
  // The header's body length follows the size most of the time, so the body is reached.
  if (bytes.size() >= ba::kAgentFileHeaderSize + 4 && pick(8) != 0) {
    const std::uint64_t body = bytes.size() - ba::kAgentFileHeaderSize - 4;
    for (int i = 0; i < 8; ++i) bytes[20 + i] = static_cast<std::uint8_t>(body >> (8 * i));
  }
  if (pick(16) != 0) fix_crc(bytes);
  return bytes;
}

// A corridor agent of n_bits bits: bits 0-1 the commands, the rest the position one-hot.
// With `until_chain`: stops early, once the agent follows a chain with more to come (a sub-goal
// set, the last decision a follow_chain); `steps` is then the most it runs.
template <std::size_t W>
Bytes corpus_file(ba::AgentConfig config, std::size_t n_bits, bool hazard, bool goal, int steps,
                  const ba::AgentFileExtras& extras, bool until_chain = false) {
  becca::State<W> commands, target, danger;
  commands.set(0);
  commands.set(1);
  target.set(n_bits - 1);
  danger.set(2);
  std::optional<becca::Goal<W>> g, h;
  if (goal) g = becca::Goal<W>(target);
  if (hazard) h = becca::Goal<W>(danger);
  ba::Agent<W> agent(n_bits, commands, g, h, 3, std::move(config));
  std::size_t position = 3;
  becca::State<W> state;
  state.set(position);
  for (int t = 0; t < steps; ++t) {
    const becca::State<W> command = agent.step(state);
    if (position == n_bits - 1 || position == 2)  // the goal or the hazard was observed: start again
      position = 3 + static_cast<std::size_t>(t) % (n_bits - 4);
    else if (command[0] && !command[1])
      --position;
    else if (command[1] && !command[0])
      ++position;
    state = command;
    state.set(position);
    if (until_chain && agent.last_decision() == ba::DecisionKind::follow_chain &&
        !agent.saved().planner.chain_rest.empty())
      return ba::to_bytes(agent, extras);
  }
  if (until_chain) fail("no chain in progress within the steps given");
  return ba::to_bytes(agent, extras);
}

int make_corpus(const std::string& dir) {
  std::filesystem::create_directories(dir);
  ba::AgentConfig small = ba::AgentConfig::learned();
  small.goal_replay->history = 64;  // small files: the replay's states are most of a learned agent's
  small.coarse_record_view->first_update = 50;
  small.learned_context->narrow_after = 2;
  const std::vector<std::pair<std::string, Bytes>> files = {
      {"paper_8.agent", corpus_file<64>(ba::AgentConfig::paper(), 8, false, true, 0, {})},
      {"paper_10_300.agent", corpus_file<64>(ba::AgentConfig::paper(), 10, false, true, 300, {})},
      {"learned_12_400.agent", corpus_file<64>(small, 12, false, true, 400, {{"python", {1, 2, 3}}})},
      {"learned_hazard_12_300.agent", corpus_file<64>(small, 12, true, true, 300, {})},
      {"hazard_only_9_200.agent", corpus_file<64>(ba::AgentConfig::paper(), 9, true, false, 200, {})},
      {"learned_70_150.agent", corpus_file<256>(small, 70, false, true, 150, {{"a", {}}, {"b", {7}}})},
      {"learned_w1024_8_300.agent", corpus_file<1024>(small, 8, false, true, 300, {})},
      {"learned_chain_12.agent", corpus_file<64>(small, 12, false, true, 20000, {}, true)},
  };
  for (const auto& [name, bytes] : files) {
    write_file(dir + "/" + name, bytes);
    const auto loaded = ba::from_bytes(bytes);
    std::visit([&](const auto& a) { std::cout << name << ": library " << a->engine().library().size() << "\n"; },
               loaded.agent);
  }
  std::cout << "fuzz_native_agent_file: wrote " << files.size() << " files to " << dir << "\n";
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try_input(data, size);
  return 0;
}

#ifdef BECCA_FUZZ_LIBFUZZER
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  const std::size_t n = LLVMFuzzerMutate(data, size, max_size);
  if (seed % 4 != 0) {
    Bytes b(data, data + n);
    fix_crc(b);
    std::copy(b.begin(), b.end(), data);
  }
  return n;
}
#else
int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--make-corpus") return make_corpus(argv[2]);
  if (argc < 2) {
    std::cerr << "usage: fuzz_native_agent_file CORPUS_DIR [CASES] [SEED] | --make-corpus DIR\n";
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
    std::cerr << "fuzz_native_agent_file: empty corpus " << argv[1] << "\n";
    return 2;
  }
  for (const Bytes& file : corpus) {
    try {
      ba::from_bytes(file);
    } catch (const ba::AgentFileError& e) {
      fail(std::string("a corpus file does not load: ") + e.what());
    }
    try_input(file.data(), file.size());
  }
  long loaded = 0;
  for (long i = 0; i < cases; ++i) {
    const Bytes input = mutate(corpus[static_cast<std::size_t>(rng() % corpus.size())], rng);
    try_input(input.data(), input.size());
    try {
      ba::from_bytes(input);
      ++loaded;
    } catch (const ba::AgentFileError&) {
    }
  }
  std::filesystem::remove(temp_path());
  std::cout << "fuzz_native_agent_file: " << cases << " mutated inputs from " << corpus.size()
            << " corpus files, no property violated (" << loaded << " loaded)\n";
  return 0;
}
#endif

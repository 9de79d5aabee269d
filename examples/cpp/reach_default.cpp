// The paper's reaching experiment (Sec. II.D) in C++ with the real learner: the default agent
// (becca::agent::Agent with AgentConfig::learned(), the agent of `becca reach --agent default`)
// on the arm World, through the paper's protocol: epoch A1 (10 blocks of subtask A), B (5
// blocks of subtask B), A2 (5 blocks of A), blocks of 1000 iterations times --scale. Prints the
// goals reached per block, which equal those of
//
//   becca reach --agent default --seeds 1 --first-seed S [--scale X]
//
// digit for digit (.ci/run compares the two). The loop is becca reach's (run_job in
// python/becca_cpp/experiments/reach.py): ArmWorld(seed=S), its task set to A, reset(seed=S);
// the agent's seed is derive_seed(S, crc32("default")) (experiments/agents.py: the first 32-bit
// word of numpy's SeedSequence([S, crc32("default")])); at each epoch only the world's task
// changes; each iteration is command = agent.step(state), state = world.step(command), and a
// goal counts when the world reports the hand within reach of the target (info().reached).
//
//   reach_default --seed S [--scale X]
#include "becca/agent/agent.hpp"
#include "becca/agent/random.hpp"
#include "becca/arm/arm_world.hpp"
#include "becca/arm/reaching_task.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using becca::arm::ArmState;
using becca::arm::ArmWorld;

struct Options {
  std::uint64_t seed = 0;
  bool has_seed = false;
  double scale = 1.0;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--seed") {
      const std::string v = value();
      char* end = nullptr;
      if (v.empty() || v[0] == '-') throw std::invalid_argument("--seed: expected an int >= 0, got " + v);
      o.seed = std::strtoull(v.c_str(), &end, 10);
      if (*end != '\0') throw std::invalid_argument("--seed: expected an int >= 0, got " + v);
      o.has_seed = true;
    } else if (arg == "--scale") {
      const std::string v = value();
      char* end = nullptr;
      o.scale = std::strtod(v.c_str(), &end);
      if (*end != '\0' || !(o.scale >= 0.001 && o.scale <= 100.0))
        throw std::invalid_argument("--scale: expected a number from 0.001 to 100, got " + v);
    } else if (arg == "--help" || arg == "-h") {
      std::printf("usage: reach_default --seed S [--scale X]\n");
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument " + arg + " (usage: reach_default --seed S [--scale X])");
    }
  }
  if (!o.has_seed) throw std::invalid_argument("--seed is required (usage: reach_default --seed S [--scale X])");
  return o;
}

// CRC-32 (the zlib / PNG polynomial, reflected 0xEDB88320), as Python's zlib.crc32.
std::uint32_t crc32(const std::string& text) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const unsigned char c : text) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// The experiments' seed derivation: the first 32-bit word of SeedSequence([world_seed, key]).
std::uint32_t derive_seed(std::uint64_t world_seed, std::uint32_t key) {
  std::vector<std::uint32_t> entropy = becca::agent::SeedSequence::entropy_words(world_seed);
  const auto key_words = becca::agent::SeedSequence::entropy_words(key);
  entropy.insert(entropy.end(), key_words.begin(), key_words.end());
  return becca::agent::SeedSequence(entropy).generate_state32(1)[0];
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse(argc, argv);
    // Protocol.paper(scale): the block is round(1000 * scale) (Python's round: half to even,
    // std::nearbyint's default mode), at least 1; the epochs are 10, 5 and 5 blocks.
    const long block = std::max(1L, static_cast<long>(std::nearbyint(1000.0 * options.scale)));
    struct Epoch {
      const becca::arm::Targets* targets;
      long blocks;
    };
    const Epoch epochs[] = {{&becca::arm::subtask_a(), 10}, {&becca::arm::subtask_b(), 5}, {&becca::arm::subtask_a(), 5}};

    ArmWorld world(options.seed);
    world.set_task(becca::arm::subtask_a());
    ArmState state = world.reset(options.seed);

    constexpr std::size_t W = becca::arm::kStateWidth;
    const std::uint32_t agent_seed = derive_seed(options.seed, crc32("default"));
    becca::agent::Agent<W> agent(world.n_bits(), world.command_mask(), becca::Goal<W>(world.goal_mask()), agent_seed,
                                 becca::agent::AgentConfig::learned());

    std::vector<long> goals;
    for (const Epoch& epoch : epochs) {
      world.set_task(*epoch.targets);  // only the world changes at an epoch boundary
      for (long b = 0; b < epoch.blocks; ++b) {
        long reached = 0;
        for (long t = 0; t < block; ++t) {
          const ArmState command = agent.step(state);
          state = world.step(command);
          reached += world.info().reached ? 1 : 0;
        }
        goals.push_back(reached);
      }
    }
    std::printf("goals per block:");
    for (const long n : goals) std::printf(" %ld", n);
    std::printf("\n");
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "reach_default: %s\n", error.what());
    return 2;
  }
}

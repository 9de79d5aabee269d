// Speed of the C++ Agent's step, called from C++: the default agent (AgentConfig::learned(),
// becca reach's "default") through the arm protocol of benchmarks/bench_default_agent.py (the
// paper's A1 / B / A2, 20,000 movements times --scale; world seed S, default 10, and the agent
// seed the experiments derive for "default": derive_seed(S, crc32("default"))), so the run is
// the one that benchmark times from Python, with the same goals and library. Every agent.step is
// timed twice, by the steady clock (wall) and by the thread's CPU clock (what the step costs on
// a shared machine); printed: median, p90, p99 and maximum of both, over all steps, the first half
// and the last half (a grown library), and the CPU time by the step's decision
// (Agent::last_decision). Issue 34's target: median <= 3 us. See docs/benchmarks.md.
//
//   bench_agent_step [--seed S] [--scale X] [--preset learned|paper]
#include "becca/agent/agent.hpp"
#include "becca/agent/random.hpp"
#include "becca/arm/arm_world.hpp"
#include "becca/arm/reaching_task.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

void report(const char* what, const std::vector<double>& us) {
  std::printf("%-24s n %6zu  median %7.2f us  p90 %7.2f us  p99 %8.2f us  max %9.1f us\n", what, us.size(),
              quantile(us, 0.5), quantile(us, 0.9), quantile(us, 0.99), quantile(us, 1.0));
}

std::uint32_t crc32(const std::string& text) {  // zlib's CRC-32, as Python's zlib.crc32
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const unsigned char c : text) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::uint32_t derive_seed(std::uint64_t world_seed, std::uint32_t key) {  // experiments/agents.py
  std::vector<std::uint32_t> entropy = becca::agent::SeedSequence::entropy_words(world_seed);
  entropy.push_back(key);
  return becca::agent::SeedSequence(entropy).generate_state32(1)[0];
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t seed = 10;
  double scale = 1.0;
  std::string preset = "learned";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (arg == "--scale") scale = std::atof(argv[i + 1]);
    else if (arg == "--preset") preset = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: bench_agent_step [--seed S] [--scale X] [--preset learned|paper]\n");
      return 2;
    }
  }
  if (!(scale > 0.0)) scale = 1.0;
  constexpr std::size_t W = becca::arm::kStateWidth;
  becca::arm::ArmWorld world(seed);
  world.set_task(becca::arm::subtask_a());
  becca::arm::ArmState state = world.reset(seed);
  becca::agent::Agent<W> agent(world.n_bits(), world.command_mask(), becca::Goal<W>(world.goal_mask()),
                               derive_seed(seed, crc32("default")), becca::agent::AgentConfig::preset(preset));
  const long block = std::max(1L, static_cast<long>(std::nearbyint(1000.0 * scale)));
  const struct {
    const becca::arm::Targets* targets;
    long blocks;
  } epochs[] = {{&becca::arm::subtask_a(), 10}, {&becca::arm::subtask_b(), 5}, {&becca::arm::subtask_a(), 5}};
  std::vector<double> wall, cpu;
  std::vector<double> by_kind[becca::agent::kDecisionKinds];  // cpu time, per decision of the step
  long reached = 0;
  for (const auto& epoch : epochs) {
    world.set_task(*epoch.targets);
    for (long t = 0; t < block * epoch.blocks; ++t) {
      const double c0 = thread_cpu_us();
      const auto t0 = Clock::now();
      const becca::arm::ArmState command = agent.step(state);
      const auto t1 = Clock::now();
      cpu.push_back(thread_cpu_us() - c0);
      wall.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      if (const auto kind = agent.last_decision()) by_kind[static_cast<std::size_t>(*kind)].push_back(cpu.back());
      state = world.step(command);
      reached += world.info().reached;
    }
  }
  const std::size_t n = wall.size();
  std::printf("C++ Agent step, preset %s, arm protocol A1/B/A2, world seed %llu, %zu steps: %ld goals, library %zu\n",
              preset.c_str(), static_cast<unsigned long long>(seed), n, reached, agent.engine().library().size());
  report("wall, all steps", wall);
  report("cpu, all steps", cpu);
  report("wall, first half", std::vector<double>(wall.begin(), wall.begin() + static_cast<long>(n / 2)));
  report("wall, last half", std::vector<double>(wall.begin() + static_cast<long>(n / 2), wall.end()));
  report("cpu, last half", std::vector<double>(cpu.begin() + static_cast<long>(n / 2), cpu.end()));
  for (std::size_t k = 0; k < becca::agent::kDecisionKinds; ++k) {
    if (by_kind[k].empty()) continue;
    const auto kind = static_cast<becca::agent::DecisionKind>(k);
    const std::string what = std::string("cpu, ") + becca::agent::decision_name(kind);
    report(what.c_str(), by_kind[k]);
  }
  return 0;
}

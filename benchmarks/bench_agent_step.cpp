// Speed of the C++ Agent's step, called from C++: the default agent (AgentConfig::learned(),
// becca reach's "default") on the arm World, subtask A, world seed S (default 10) and the agent
// seed becca reach derives for it. Times every agent.step of an N-step run (default 10,000)
// with the steady clock and prints the median, p90, p99 and the maximum, over all steps and
// over the last half (a grown library). Issue 34's target: median <= 3 us. See docs/benchmarks.md.
//
//   bench_agent_step [--seed S] [--steps N] [--preset learned|paper]
#include "becca/agent/agent.hpp"
#include "becca/arm/arm_world.hpp"
#include "becca/arm/reaching_task.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

void report(const char* what, const std::vector<double>& us) {
  std::printf("%-22s n %6zu  median %7.2f us  p90 %7.2f us  p99 %8.2f us  max %9.1f us\n", what, us.size(),
              quantile(us, 0.5), quantile(us, 0.9), quantile(us, 0.99), quantile(us, 1.0));
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t seed = 10;
  long steps = 10000;
  std::string preset = "learned";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (arg == "--steps") steps = std::atol(argv[i + 1]);
    else if (arg == "--preset") preset = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: bench_agent_step [--seed S] [--steps N] [--preset learned|paper]\n");
      return 2;
    }
  }
  if (steps < 2) steps = 2;
  constexpr std::size_t W = becca::arm::kStateWidth;
  becca::arm::ArmWorld world(seed);
  world.set_task(becca::arm::subtask_a());
  becca::arm::ArmState state = world.reset(seed);
  becca::agent::Agent<W> agent(world.n_bits(), world.command_mask(), becca::Goal<W>(world.goal_mask()), seed,
                               becca::agent::AgentConfig::preset(preset));
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(steps));
  long reached = 0;
  for (long t = 0; t < steps; ++t) {
    const auto t0 = Clock::now();
    const becca::arm::ArmState command = agent.step(state);
    const auto t1 = Clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    state = world.step(command);
    reached += world.info().reached;
  }
  std::printf("C++ Agent step, preset %s, arm subtask A, seed %llu, %ld steps (%ld goals, library %zu)\n",
              preset.c_str(), static_cast<unsigned long long>(seed), steps, reached, agent.engine().library().size());
  report("all steps", us);
  report("last half", std::vector<double>(us.begin() + steps / 2, us.end()));
  return 0;
}

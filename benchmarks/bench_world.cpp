// Speed of the arm World: movements per second (one movement = one BECCA iteration) and the
// cost of one physics step, each the median of several repeats, for the default parameters and
// a few alternatives, the ODE reference and the eigen physics side by side. Prints its figures; see docs/benchmarks.md ("World").
//
//   cmake --build build/world --target bench_world && ./build/world/benchmarks/bench_world [repeats]
#include "becca/arm/arm_batch.hpp"
#include "becca/arm/arm_world.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

using namespace becca::arm;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A fixed, varied command sequence (a Weyl sequence over the 16 command bits); the arm wanders
// over its range and bounces off the stops like a babbling learner's.
CommandBits command(std::size_t i) { return CommandBits((i * 40503u + 0x9e37u) & 0xffffu); }

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU time of this thread: on a shared machine it leaves out the time other processes hold
// the core (cache effects of sharing remain).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Figures {
  double movements_per_second;      // wall clock
  double movements_per_cpu_second;  // thread CPU time
  double step_microseconds;  // one physics step (torques + ODE step), median
  double sense_microseconds; // sensing and encoding a state
};

Figures measure(const ArmParams& params, int repeats) {
  std::vector<double> rates, cpu_rates, steps, senses;
  ArmWorld world(1, params);
  const std::size_t movements = 1000;
  for (std::size_t i = 0; i < 50; ++i) world.step(command(i));  // warm up
  for (int r = 0; r < repeats; ++r) {
    world.reset(static_cast<std::uint64_t>(r));
    auto t0 = Clock::now();
    const double cpu0 = thread_cpu_seconds();
    for (std::size_t i = 0; i < movements; ++i) world.step(command(i));
    rates.push_back(static_cast<double>(movements) / seconds_since(t0));
    cpu_rates.push_back(static_cast<double>(movements) / (thread_cpu_seconds() - cpu0));

    const std::size_t n_steps = 20000;
    t0 = Clock::now();
    world.simulate_steps(n_steps);
    steps.push_back(seconds_since(t0) / static_cast<double>(n_steps) * 1e6);

    const int n_sense = 20000;
    std::size_t sink = 0;
    t0 = Clock::now();
    for (int i = 0; i < n_sense; ++i) sink += world.sense(command(static_cast<std::size_t>(i))).count();
    senses.push_back(seconds_since(t0) / n_sense * 1e6);
    if (sink == 0) std::printf("(unreachable)\n");  // keeps the loop from being optimised away
  }
  return {median(rates), median(cpu_rates), median(steps), median(senses)};
}

// Movements per CPU second of an ArmBatch of n arms, `steps` batch steps, median of repeats.
double batch_rate(const ArmParams& params, std::size_t n, std::size_t steps, int repeats) {
  std::vector<std::uint64_t> seeds(n);
  for (std::size_t i = 0; i < n; ++i) seeds[i] = i;
  ArmBatch batch(seeds, params);
  std::vector<CommandBits> commands(n);
  std::vector<ArmState> states;
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const double cpu0 = thread_cpu_seconds();
    for (std::size_t s = 0; s < steps; ++s) {
      for (std::size_t i = 0; i < n; ++i) commands[i] = command(s);  // as measure(): arms differ by seed
      batch.step(commands, states);
    }
    rates.push_back(static_cast<double>(n * steps) / (thread_cpu_seconds() - cpu0));
  }
  return median(rates);
}

void report(const char* label, const ArmParams& p, int repeats) {
  const Figures f = measure(p, repeats);
  const double steps_per_movement = p.movement_time / p.time_step;
  std::printf("%-46s %6.0f movements/s wall %6.0f /s cpu  %6.3f us/physics step  %5.3f us/sense  (%.0f steps)\n",
              label, f.movements_per_second, f.movements_per_cpu_second, f.step_microseconds, f.sense_microseconds,
              steps_per_movement);
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  std::printf("bench_world: median of %d repeats, 1000 movements each, one thread\n", repeats);
  std::printf("command: %s %d\n", argv[0], repeats);

  // The two physics side by side, interleaved (this machine is shared: compare within a run).
  ArmParams ode_params, eigen_params;
  ode_params.physics = Physics::ode;
  eigen_params.physics = Physics::eigen;
  std::vector<double> ode_rates, eigen_rates, ratios;
  for (int r = 0; r < 3; ++r) {
    const Figures fo = measure(ode_params, repeats);
    const Figures fe = measure(eigen_params, repeats);
    ode_rates.push_back(fo.movements_per_cpu_second);
    eigen_rates.push_back(fe.movements_per_cpu_second);
    ratios.push_back(fe.movements_per_cpu_second / fo.movements_per_cpu_second);
    std::printf("round %d: ode %7.0f movements/s cpu (%6.0f wall, %.3f us/step)   eigen %7.0f movements/s cpu "
                "(%6.0f wall, %.3f us/step)   ratio %.1f\n",
                r, fo.movements_per_cpu_second, fo.movements_per_second, fo.step_microseconds,
                fe.movements_per_cpu_second, fe.movements_per_second, fe.step_microseconds, ratios.back());
  }
  std::printf("median over the rounds: ode %.0f movements/s, eigen %.0f movements/s (target >= 40000), eigen/ode %.1fx\n\n",
              median(ode_rates), median(eigen_rates), median(ratios));

  std::printf("ArmBatch, eigen: %.0f movements/s cpu with 64 arms x 200 steps, %.0f with 1024 arms x 20 steps\n",
              batch_rate(eigen_params, 64, 200, repeats), batch_rate(eigen_params, 1024, 20, repeats));
  std::printf("ArmBatch, ode:   %.0f movements/s cpu with 64 arms x 20 steps\n\n", batch_rate(ode_params, 64, 20, repeats));

  ArmParams defaults;
  defaults.physics = Physics::ode;
  report("ode (dWorldStep, dt 1 ms, movement 0.4 s)", defaults, repeats);
  report("eigen (dt 1 ms, movement 0.4 s)", eigen_params, repeats);

  ArmParams quick = defaults;
  quick.use_quick_step = true;
  report("dWorldQuickStep, 20 iterations", quick, repeats);

  ArmParams short_movement = defaults;
  short_movement.movement_time = 0.3;
  report("movement_time 0.3 s", short_movement, repeats);

  ArmParams coarse = defaults;
  coarse.time_step = 0.002;
  report("time_step 2 ms", coarse, repeats);

  ArmParams no_stops = defaults;
  no_stops.joint_limits_enabled = false;
  report("no joint stops (no LCP rows for limits)", no_stops, repeats);

  ArmParams eigen_no_stops = eigen_params;
  eigen_no_stops.joint_limits_enabled = false;
  report("eigen, no joint stops", eigen_no_stops, repeats);
  return 0;
}

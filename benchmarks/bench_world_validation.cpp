// The eigen physics against ODE, the reference: the same seeds and the same random commands
// on both, compared at the end of every movement (joint angles, hand, the 246-bit state), and
// the energy of free motion. Prints the figures of docs/world.md ("Physics: validation").
//
//   ./build/cpp/benchmarks/bench_world_validation [seeds] [movements_per_seed]   (10 x 1000)
#include "becca/arm/arm_dynamics.hpp"
#include "becca/arm/arm_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

using namespace becca::arm;

namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())));
  return v[i];
}

// Largest relative deviation of the kinetic energy over `steps` physics steps of free motion
// (K = B = 0, stops off) from (0.5, 1.2) rad at (2, -3) rad/s. `from_joints`: the energy
// 1/2 q'^T M(q) q' of the joint angles and rates (what the state senses), else the world's
// own kinetic_energy() (for ODE: of its two bodies' velocities, which also carry the small
// motions of ODE's constraint stabilisation).
double free_energy_deviation(Physics physics, std::size_t steps, bool from_joints) {
  ArmParams p;
  p.physics = physics;
  p.stiffness.setZero();
  p.damping.setZero();
  p.joint_limits_enabled = false;
  ArmWorld world(0, p);
  const TwoLinkDynamics dynamics(p);
  const auto energy = [&] {
    return from_joints ? dynamics.kinetic_energy(world.joint_angles(), world.joint_velocities())
                       : world.kinetic_energy();
  };
  world.set_joint_state({0.5, 1.2}, {2.0, -3.0}, {0.5, 1.2});
  const double e0 = energy();
  double worst = 0.0;
  for (std::size_t i = 0; i < steps; ++i) {
    world.simulate_steps(1);
    worst = std::max(worst, std::abs(energy() / e0 - 1.0));
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  const int movements = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1000;
  std::printf("bench_world_validation: %d seeds x %d random movements, eigen vs ode\n", seeds, movements);
  std::printf("command: %s %d %d\n", argv[0], seeds, movements);

  ArmParams ode_params, eigen_params;
  ode_params.physics = Physics::ode;
  eigen_params.physics = Physics::eigen;
  std::vector<double> angle_errors, hand_errors;
  std::size_t identical = 0, total = 0, at_stop = 0, reached_differs = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    ArmWorld ode(static_cast<std::uint64_t>(seed), ode_params);
    ArmWorld eigen(static_cast<std::uint64_t>(seed), eigen_params);
    // Random commands: any subset of the 16 bits (large and small movements, the stops).
    std::mt19937_64 rng(1000 + static_cast<std::uint64_t>(seed));
    for (int i = 0; i < movements; ++i) {
      const CommandBits command(rng() & 0xffffu);
      const ArmState a = ode.step(command);
      const ArmState b = eigen.step(command);
      const StepInfo& ia = ode.info();
      const StepInfo& ib = eigen.info();
      angle_errors.push_back((ia.joint_angles - ib.joint_angles).cwiseAbs().maxCoeff() / kDegree);
      hand_errors.push_back((ia.hand - ib.hand).norm() * 1000.0);
      identical += a == b;
      reached_differs += ia.reached != ib.reached;
      const ArmParams& p = ode.params();
      const auto near = [](double x, double stop) { return std::abs(x - stop) < 1.0 * kDegree; };
      at_stop += near(ia.joint_angles.x(), p.shoulder_range.lower) || near(ia.joint_angles.x(), p.shoulder_range.upper) ||
                 near(ia.joint_angles.y(), p.elbow_range.lower) || near(ia.joint_angles.y(), p.elbow_range.upper);
      ++total;
    }
  }
  const double max_angle = *std::max_element(angle_errors.begin(), angle_errors.end());
  const double max_hand = *std::max_element(hand_errors.begin(), hand_errors.end());
  std::printf("movements compared: %zu (%zu end within 1 deg of a stop)\n", total, at_stop);
  std::printf("joint angle |eigen - ode|, deg: median %.2e  99th pct %.2e  max %.2e   (criterion: max <= 0.1)  %s\n",
              percentile(angle_errors, 0.5), percentile(angle_errors, 0.99), max_angle,
              max_angle <= 0.1 ? "PASS" : "FAIL");
  std::printf("hand |eigen - ode|, mm:         median %.2e  99th pct %.2e  max %.2e   (criterion: max <= 1)    %s\n",
              percentile(hand_errors, 0.5), percentile(hand_errors, 0.99), max_hand, max_hand <= 1.0 ? "PASS" : "FAIL");
  const double share = static_cast<double>(identical) / static_cast<double>(total);
  std::printf("identical 246-bit states: %zu of %zu = %.3f%%   (criterion: >= 99.5%%)  %s\n", identical, total,
              100.0 * share, share >= 0.995 ? "PASS" : "FAIL");
  std::printf("movements where 'reached' differs: %zu\n", reached_differs);
  const double e_ode_bodies = free_energy_deviation(Physics::ode, 10000, false);
  const double e_ode = free_energy_deviation(Physics::ode, 10000, true);
  const double e_eigen = free_energy_deviation(Physics::eigen, 10000, true);
  std::printf("free motion, 10 s of 1 ms steps, largest relative kinetic-energy deviation:\n");
  std::printf("  from joint angles and rates: ode %.2e  eigen %.2e  %s\n", e_ode, e_eigen,
              e_eigen <= e_ode ? "PASS (eigen as good as ode)" : "FAIL (eigen worse than ode)");
  std::printf("  ode from its bodies' velocities: %.2e\n", e_ode_bodies);
  return 0;
}

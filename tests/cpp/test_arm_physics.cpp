// Specification of the two physics of the arm World (ODE, the reference, and the closed-form
// eigen integration), of ArmBatch, and of worlds stepped from several threads.
#include "becca/arm/arm_batch.hpp"
#include "becca/arm/arm_dynamics.hpp"
#include "becca/arm/arm_world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

using namespace becca::arm;

namespace {

ArmParams with_physics(Physics physics) {
  ArmParams p;
  p.physics = physics;
  return p;
}

// The states of `movements` random commands (any subset of the 16 bits) from `seed`.
std::vector<ArmState> run(Physics physics, std::uint64_t seed, int movements, std::vector<StepInfo>* infos = nullptr) {
  ArmWorld world(seed, with_physics(physics));
  std::mt19937_64 rng(1000 + seed);
  std::vector<ArmState> states;
  for (int i = 0; i < movements; ++i) {
    states.push_back(world.step(CommandBits(rng() & 0xffffu)));
    if (infos) infos->push_back(world.info());
  }
  return states;
}

double joint_energy_deviation(Physics physics) {
  ArmParams p = with_physics(physics);
  p.stiffness.setZero();
  p.damping.setZero();
  p.joint_limits_enabled = false;
  ArmWorld world(0, p);
  const TwoLinkDynamics dynamics(p);
  world.set_joint_state({0.5, 1.2}, {2.0, -3.0}, {0.5, 1.2});
  const double e0 = dynamics.kinetic_energy(world.joint_angles(), world.joint_velocities());
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    world.simulate_steps(1);
    worst = std::max(worst, std::abs(dynamics.kinetic_energy(world.joint_angles(), world.joint_velocities()) / e0 - 1));
  }
  return worst;
}

}  // namespace

TEST(ArmPhysics, TheDefaultIsEigen) { EXPECT_EQ(ArmParams{}.physics, Physics::eigen); }

TEST(ArmPhysics, NamesParseBothWaysAndUnknownNamesThrow) {
  EXPECT_EQ(parse_physics("ode"), Physics::ode);
  EXPECT_EQ(parse_physics(physics_name(Physics::eigen)), Physics::eigen);
  EXPECT_THROW(parse_physics("bullet"), InvalidParameter);
}

TEST(ArmPhysics, EigenMatchesOdeOnAThousandRandomMovements) {
  // The short version of benchmarks/bench_world_validation (10,000 movements there).
  std::size_t identical = 0, total = 0;
  double worst_angle = 0.0, worst_hand = 0.0;
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    std::vector<StepInfo> ode_infos, eigen_infos;
    const auto ode = run(Physics::ode, seed, 500, &ode_infos);
    const auto eigen = run(Physics::eigen, seed, 500, &eigen_infos);
    for (std::size_t i = 0; i < ode.size(); ++i) {
      identical += ode[i] == eigen[i];
      ++total;
      worst_angle = std::max(worst_angle, (ode_infos[i].joint_angles - eigen_infos[i].joint_angles).cwiseAbs().maxCoeff());
      worst_hand = std::max(worst_hand, (ode_infos[i].hand - eigen_infos[i].hand).norm());
    }
  }
  EXPECT_LT(worst_angle, 0.1 * kDegree);  // the required agreement of the two physics
  EXPECT_LT(worst_hand, 1e-3);
  EXPECT_LT(worst_angle, 1e-6 * kDegree);  // in fact rounding: measured 7e-11 deg
  EXPECT_LT(worst_hand, 1e-9);
  EXPECT_GE(static_cast<double>(identical), 0.995 * static_cast<double>(total));
}

TEST(ArmPhysics, EigenFreeMotionKeepsTheEnergyAsOdeDoes) {
  // Free motion (K = B = 0, no stops) for 10 s. From the joint angles and rates: 1.52e-3 for
  // both; of the bodies (kinetic_energy()): 8.3e-5 for both (docs/world.md, "Physics").
  const double ode = joint_energy_deviation(Physics::ode);
  const double eigen = joint_energy_deviation(Physics::eigen);
  EXPECT_LE(eigen, ode * (1.0 + 1e-6));
  for (Physics physics : {Physics::ode, Physics::eigen}) {
    ArmParams p = with_physics(physics);
    p.stiffness.setZero();
    p.damping.setZero();
    p.joint_limits_enabled = false;
    ArmWorld world(0, p);
    world.set_joint_state({0.5, 1.2}, {2.0, -3.0}, {0.5, 1.2});
    const double e0 = world.kinetic_energy();
    double worst = 0.0;
    for (int i = 0; i < 10000; ++i) {
      world.simulate_steps(1);
      worst = std::max(worst, std::abs(world.kinetic_energy() / e0 - 1.0));
    }
    EXPECT_LT(worst, 1e-4) << physics_name(physics);
  }
}

TEST(ArmPhysics, EigenBodiesFollowOdesBodiesIncludingTheirDrift) {
  // The bodies' centres of mass drift micrometres off the links in ODE (constraint
  // stabilisation); the eigen physics reproduces that drift, not just the joint angles.
  ArmWorld ode(4, with_physics(Physics::ode)), eigen(4, with_physics(Physics::eigen));
  for (int i = 0; i < 60; ++i) {
    const CommandBits c((i * 2654435761u) & 0xffffu);
    ode.step(c);
    eigen.step(c);
    EXPECT_LT((ode.upper_arm_body_position() - eigen.upper_arm_body_position()).norm(), 1e-12) << i;
    EXPECT_LT((ode.forearm_body_position() - eigen.forearm_body_position()).norm(), 1e-12) << i;
  }
}

TEST(ArmPhysics, EigenJointLimitsHoldLikeOdes) {
  for (Physics physics : {Physics::ode, Physics::eigen}) {
    ArmWorld world(0, with_physics(physics));
    const ArmParams& p = world.params();
    world.set_joint_state({p.shoulder_range.upper - 0.05, p.elbow_range.lower + 0.05}, {6.0, -8.0},
                          {p.shoulder_range.upper + 1.5, p.elbow_range.lower - 1.5});
    double highest = -10, lowest = 10;
    for (int i = 0; i < 1000; ++i) {
      world.simulate_steps(1);
      highest = std::max(highest, world.joint_angles().x());
      lowest = std::min(lowest, world.joint_angles().y());
    }
    EXPECT_LT(highest, p.shoulder_range.upper + 0.5 * kDegree) << physics_name(physics);
    EXPECT_GT(lowest, p.elbow_range.lower - 0.5 * kDegree) << physics_name(physics);
    EXPECT_NEAR(world.joint_angles().x(), p.shoulder_range.upper, 0.5 * kDegree) << physics_name(physics);
  }
}

TEST(ArmPhysics, EigenStopsAgreeWithOdesAfterAThrowIntoThem) {
  Eigen::Vector2d end[2];
  for (Physics physics : {Physics::ode, Physics::eigen}) {
    ArmWorld world(0, with_physics(physics));
    const ArmParams& p = world.params();
    world.set_joint_state({p.shoulder_range.lower + 0.05, p.elbow_range.upper - 0.05}, {-6.0, 8.0},
                          {p.shoulder_range.lower - 1.5, p.elbow_range.upper + 1.5});
    world.simulate_steps(300);
    end[physics == Physics::eigen] = world.joint_angles();
  }
  EXPECT_LT((end[0] - end[1]).cwiseAbs().maxCoeff(), 1e-9 * kDegree);
}

TEST(ArmPhysics, TheMassMatrixGivesTheKineticEnergyOfTheTwoBodies) {
  // 1/2 q'^T M q' equals ODE's energy of its two bodies right after the state is set.
  ArmWorld ode(0, with_physics(Physics::ode));
  const TwoLinkDynamics dynamics{ArmParams{}};
  ode.set_joint_state({0.3, 1.1}, {1.5, -2.5}, {0.3, 1.1});
  EXPECT_NEAR(dynamics.kinetic_energy({0.3, 1.1}, {1.5, -2.5}), ode.kinetic_energy(), 1e-12);
}

TEST(ArmPhysics, SeparateWorldsInThreadsMatchASerialRun) {
  // ODE worlds share ODE's process-wide state; they are serialised inside, and eigen worlds
  // share nothing. Either way each thread's run equals the same run done alone.
  for (Physics physics : {Physics::ode, Physics::eigen}) {
    std::vector<std::vector<ArmState>> serial, threaded(4);
    for (std::uint64_t seed = 0; seed < 4; ++seed) serial.push_back(run(physics, seed, 300));
    std::vector<std::thread> threads;
    for (std::uint64_t seed = 0; seed < 4; ++seed)
      threads.emplace_back([&, seed] { threaded[seed] = run(physics, seed, 300); });
    for (auto& t : threads) t.join();
    EXPECT_EQ(serial, threaded) << physics_name(physics);
  }
}

TEST(ArmBatch, AStepIsEachArmsOwnStep) {
  const std::vector<std::uint64_t> seeds{3, 1, 4, 1, 5};
  ArmBatch batch(seeds);
  std::vector<ArmWorld> worlds;
  for (std::uint64_t s : seeds) worlds.emplace_back(s);
  std::mt19937_64 rng(7);
  std::vector<ArmState> states;
  for (int step = 0; step < 50; ++step) {
    std::vector<CommandBits> commands;
    for (std::size_t i = 0; i < seeds.size(); ++i) commands.emplace_back(rng() & 0xffffu);
    batch.step(commands, states);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      ASSERT_EQ(states[i], worlds[i].step(commands[i])) << "arm " << i << " step " << step;
      ASSERT_EQ(batch.arm(i).info().hand, worlds[i].info().hand);
    }
  }
}

TEST(ArmBatch, ResetWithNewSeedsGivesThoseSeedsPostures) {
  ArmBatch batch({0, 0});
  std::vector<ArmState> states;
  batch.reset({8, 9}, states);
  EXPECT_EQ(states[0], ArmWorld(8).state());
  EXPECT_EQ(states[1], ArmWorld(9).state());
}

TEST(ArmBatch, WrongSizesAndEmptyBatchesThrow) {
  EXPECT_THROW(ArmBatch({}), std::invalid_argument);
  ArmBatch batch({0, 1});
  std::vector<ArmState> states;
  EXPECT_THROW(batch.step({CommandBits{}}, states), std::invalid_argument);
  EXPECT_THROW(batch.reset({1, 2, 3}, states), std::invalid_argument);
  EXPECT_THROW(batch.arm(2), std::out_of_range);
  EXPECT_THROW(batch.set_task({}), InvalidParameter);
}

TEST(ArmBatch, AnArmThatBlowsUpIsNamedAndTheOthersStillMove) {
  ArmParams p;
  p.max_joint_speed = 0.5;  // rad/s: a large step of arm 1 exceeds it
  ArmBatch batch({0, 1}, p);
  std::vector<ArmState> states;
  CommandBits big;
  big.set(3);
  big.set(11);
  try {
    batch.step({CommandBits{}, big}, states);
    FAIL() << "expected SimulationError";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("arm(s) 1 "), std::string::npos) << e.what();
  }
  EXPECT_EQ(batch.arm(0).info().iteration, 1u);
}

// Specification of the arm World: physics, control, commands, the task, errors, determinism.
#include "becca/arm/arm_world.hpp"
#include "becca/arm/minimum_jerk.hpp"

#include <gtest/gtest.h>
#include <ode/ode.h>  // only to call ODE's error entry points in the handler test

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using namespace becca::arm;

namespace {

// Joint angles that put the hand on `point` (elbow flexed), or NaN if out of reach.
Eigen::Vector2d inverse_kinematics(const ArmParams& p, const Eigen::Vector2d& point) {
  const Eigen::Vector2d d = point - p.shoulder_position;
  const double l1 = p.upper_arm_length, l2 = p.forearm_length;
  const double c = (d.squaredNorm() - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  if (std::abs(c) > 1) return {std::nan(""), std::nan("")};
  const double elbow = std::acos(c);
  const double shoulder = std::atan2(d.y(), d.x()) - std::atan2(l2 * std::sin(elbow), l1 + l2 * std::cos(elbow));
  return {shoulder, elbow};
}

CommandBits bits(std::initializer_list<int> set) {
  CommandBits c;
  for (int i : set) c.set(static_cast<std::size_t>(i));
  return c;
}

ArmParams with_physics(Physics physics) {
  ArmParams p;
  p.physics = physics;
  return p;
}

ArmParams free_arm(Physics physics = Physics::ode) {
  ArmParams p = with_physics(physics);
  p.stiffness.setZero();
  p.damping.setZero();
  p.joint_limits_enabled = false;  // free rotation never stops, so no stop may take energy out
  return p;
}

}  // namespace

TEST(MinimumJerk, StartsAndEndsAtRestAndIsMonotone) {
  const double T = 0.3;
  EXPECT_DOUBLE_EQ(minimum_jerk_fraction(0.0, T), 0.0);
  EXPECT_DOUBLE_EQ(minimum_jerk_fraction(T / 2, T), 0.5);
  EXPECT_DOUBLE_EQ(minimum_jerk_fraction(T, T), 1.0);
  EXPECT_DOUBLE_EQ(minimum_jerk_fraction(2 * T, T), 1.0);
  EXPECT_DOUBLE_EQ(minimum_jerk_rate(0.0, T), 0.0);
  EXPECT_NEAR(minimum_jerk_rate(T / 2, T), 1.875 / T, 1e-12);  // peak speed 15/8 of the mean
  double last = 0.0;
  for (int i = 1; i <= 300; ++i) {
    const double t = T * i / 300.0;
    const double f = minimum_jerk_fraction(t, T);
    EXPECT_GE(f, last);
    // The rate is the derivative of the fraction (central difference).
    if (i < 300) {
      const double h = 1e-6;
      EXPECT_NEAR(minimum_jerk_rate(t, T),
                  (minimum_jerk_fraction(t + h, T) - minimum_jerk_fraction(t - h, T)) / (2 * h), 1e-6);
    }
    last = f;
  }
}

TEST(ArmWorld, KineticEnergyIsConservedWithoutControl) {
  // K = B = 0, no stops, no gravity: only the hinge constraints act, and they do no work.
  // (ODE's bodies; the eigen physics' energy is compared with ODE's in test_arm_physics.cpp.)
  ArmWorld world(0, free_arm(Physics::ode));
  world.set_joint_state({0.5, 1.2}, {2.0, -3.0}, {0.5, 1.2});
  const double e0 = world.kinetic_energy();
  ASSERT_GT(e0, 0.1);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {  // 10 s of 1 ms steps
    world.simulate_steps(1);
    worst = std::max(worst, std::abs(world.kinetic_energy() / e0 - 1.0));
  }
  EXPECT_LT(worst, 1e-3);  // measured 8e-5 with ODE's default ERP 0.2 (docs/world.md)
  // The arm really moved: the shoulder turned many times round.
  EXPECT_GT(std::abs(world.joint_angles().x() - 0.5), 10.0);
}

TEST(ArmWorld, SimulateStepsBeyondItsLimitThrowsBeforeAnyStep) {
  // The loop cannot be interrupted, so one call is bounded (as a movement is).
  ArmWorld world(0);
  const Eigen::Vector2d before = world.joint_angles();
  EXPECT_THROW(world.simulate_steps(ArmWorld::kMaxSimulateSteps + 1), std::invalid_argument);
  EXPECT_EQ(world.joint_angles(), before);
  world.simulate_steps(5);  // still usable
}

TEST(ArmWorld, SettlesAtTheEquilibriumUnderControl) {
  ArmWorld world(0);
  const Eigen::Vector2d start{40.0 * kDegree, 80.0 * kDegree};
  const Eigen::Vector2d equilibrium{55.0 * kDegree, 60.0 * kDegree};
  world.set_joint_state(start, {0.0, 0.0}, equilibrium);
  world.simulate_steps(2000);  // 2 s; the slowest mode decays with a time constant near 0.25 s
  EXPECT_LT((world.joint_angles() - equilibrium).cwiseAbs().maxCoeff(), 0.05 * kDegree);
  EXPECT_LT(world.joint_velocities().cwiseAbs().maxCoeff(), 0.01);
}

TEST(ArmWorld, AMovementEndsMostlySettled) {
  // The default movement time is chosen so that the arm has covered most of a command's step
  // when it is sensed: within 25% of a 20 deg step of both joints (docs/world.md).
  ArmWorld world(0);
  const Eigen::Vector2d before = world.info().joint_angles;
  world.step(bits({3, 11}));  // shoulder and elbow flexion, 20 deg each
  const StepInfo& info = world.info();
  EXPECT_NEAR((info.equilibrium - before).x(), 20.0 * kDegree, 1e-12);
  EXPECT_NEAR((info.equilibrium - before).y(), 20.0 * kDegree, 1e-12);
  EXPECT_LT((info.equilibrium - info.joint_angles).cwiseAbs().maxCoeff(), 5.0 * kDegree);
}

TEST(ArmWorld, CommandBitsAddUpAndOppositeDirectionsNetOut) {
  ArmWorld world(0);
  const auto& s = world.params().step_sizes;
  EXPECT_NEAR(world.command_increment(bits({0, 2})).x(), s[0] + s[2], 1e-15);
  EXPECT_NEAR(world.command_increment(bits({4, 5, 6, 7})).x(), -(s[0] + s[1] + s[2] + s[3]), 1e-15);
  EXPECT_NEAR(world.command_increment(bits({9, 13})).y(), 0.0, 1e-15);
  EXPECT_NEAR(world.command_increment(bits({11, 12})).y(), s[3] - s[0], 1e-15);
  EXPECT_EQ(world.command_increment(bits({1})).y(), 0.0);  // a shoulder bit leaves the elbow alone

  const Eigen::Vector2d eq0 = world.info().equilibrium;
  world.step(bits({1, 5, 10, 14}));  // every step cancels
  EXPECT_NEAR((world.info().equilibrium - eq0).norm(), 0.0, 1e-15);
}

TEST(ArmWorld, StateCommandBitsAreTheCommandThatProducedIt) {
  ArmWorld world(0);
  const CommandBits c = bits({0, 6, 9, 15});
  const ArmState s = world.step(c);
  for (std::size_t i = 0; i < kCommandBits; ++i) EXPECT_EQ(s[i], c[i]) << i;
  const ArmState next = world.step(CommandBits{});
  for (std::size_t i = 0; i < kCommandBits; ++i) EXPECT_FALSE(next[i]);
}

TEST(ArmWorld, EquilibriumIsClampedToTheJointRanges) {
  ArmWorld world(0);
  for (int i = 0; i < 10; ++i) world.step(bits({0, 1, 2, 3, 12, 13, 14, 15}));
  EXPECT_DOUBLE_EQ(world.info().equilibrium.x(), world.params().shoulder_range.upper);
  EXPECT_DOUBLE_EQ(world.info().equilibrium.y(), world.params().elbow_range.lower);
}

TEST(ArmWorld, JointLimitsHold) {
  // Thrown into the stops with the equilibrium far beyond them (set_joint_state does not clamp
  // it), the arm stays within a fraction of a degree of each stop.
  ArmWorld world(0);
  const ArmParams& p = world.params();
  const double slack = 0.5 * kDegree;  // ODE's stops are soft (ERP 0.2): small overshoot
  world.set_joint_state({p.shoulder_range.upper - 0.05, p.elbow_range.lower + 0.05}, {6.0, -8.0},
                        {p.shoulder_range.upper + 1.5, p.elbow_range.lower - 1.5});
  Eigen::Vector2d highest{-10, -10}, lowest{10, 10};
  for (int i = 0; i < 1000; ++i) {
    world.simulate_steps(1);
    highest = highest.cwiseMax(world.joint_angles());
    lowest = lowest.cwiseMin(world.joint_angles());
  }
  EXPECT_LT(highest.x(), p.shoulder_range.upper + slack);
  EXPECT_GT(lowest.y(), p.elbow_range.lower - slack);
  EXPECT_NEAR(world.joint_angles().x(), p.shoulder_range.upper, slack);  // resting on the stop

  world.set_joint_state({p.shoulder_range.lower + 0.05, p.elbow_range.upper - 0.05}, {-6.0, 8.0},
                        {p.shoulder_range.lower - 1.5, p.elbow_range.upper + 1.5});
  for (int i = 0; i < 1000; ++i) {
    world.simulate_steps(1);
    highest = highest.cwiseMax(world.joint_angles());
    lowest = lowest.cwiseMin(world.joint_angles());
  }
  EXPECT_GT(lowest.x(), p.shoulder_range.lower - slack);
  EXPECT_LT(highest.y(), p.elbow_range.upper + slack);
}

TEST(ArmWorld, OdeBodiesAgreeWithEigenForwardKinematics) {
  ArmWorld world(4, with_physics(Physics::ode));
  for (int i = 0; i < 60; ++i) {
    world.step(CommandBits((i * 2654435761u) & 0xffffu));
    const ArmKinematics k = forward_kinematics(world.params(), world.joint_angles());
    // ODE lets its joints drift apart by a few micrometres while moving (first-order
    // constraint stabilisation, ERP 0.2; measured up to 2.3e-6 m) - 10 um is far below a bin.
    EXPECT_LT((world.upper_arm_body_position() - k.upper_arm_com).norm(), 1e-5) << i;
    EXPECT_LT((world.forearm_body_position() - k.forearm_com).norm(), 1e-5) << i;
    EXPECT_LT((world.info().hand - k.hand).norm(), 1e-12);
  }
}

TEST(ArmWorld, ForwardKinematicsMatchesTheConventions) {
  const ArmParams p;
  // Shoulder 0, elbow 0: arm straight out to the right.
  ArmKinematics k = forward_kinematics(p, {0.0, 0.0});
  EXPECT_NEAR(k.hand.x(), p.shoulder_position.x() + 0.67, 1e-12);
  EXPECT_NEAR(k.hand.y(), p.shoulder_position.y(), 1e-12);
  // Shoulder 90 deg, elbow 90 deg: upper arm ahead, forearm across the body to the left.
  k = forward_kinematics(p, {90.0 * kDegree, 90.0 * kDegree});
  EXPECT_NEAR(k.elbow.y(), p.shoulder_position.y() + 0.33, 1e-12);
  EXPECT_NEAR(k.hand.x(), p.shoulder_position.x() - 0.34, 1e-12);
}

TEST(ArmWorld, ResetDrawsThePostureNearRestFromTheSeed) {
  ArmWorld world(11);
  const ArmParams& p = world.params();
  std::vector<double> shoulders;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    world.reset(seed);
    const StepInfo& info = world.info();
    EXPECT_LE((info.joint_angles - p.rest_posture).cwiseAbs().maxCoeff(), p.posture_noise + 1e-12);
    EXPECT_LT(info.joint_velocities.cwiseAbs().maxCoeff(), 1e-12);
    // ODE reads the angles back from the bodies' rotations: equal up to rounding.
    EXPECT_LT((info.equilibrium - info.joint_angles).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(info.iteration, 0u);
    shoulders.push_back(info.joint_angles.x());
  }
  std::sort(shoulders.begin(), shoulders.end());
  EXPECT_EQ(std::unique(shoulders.begin(), shoulders.end()), shoulders.end());  // seeds differ
}

TEST(ArmWorld, SameSeedAndCommandsGiveBitIdenticalRuns) {
  ArmWorld a(5), b(5), c(6);
  EXPECT_EQ(a.state(), b.state());
  EXPECT_NE(a.info().joint_angles, c.info().joint_angles);
  for (int i = 0; i < 200; ++i) {
    const CommandBits cmd((i * 40503u + 17u) & 0xffffu);
    const ArmState sa = a.step(cmd), sb = b.step(cmd);
    ASSERT_EQ(sa, sb) << i;
    ASSERT_EQ(a.info().joint_angles, b.info().joint_angles) << i;  // exact, not approximately
  }
  // reset() with the same seed replays the run exactly.
  const ArmState first_a = a.reset(5);
  ArmWorld fresh(5);
  EXPECT_EQ(first_a, fresh.state());
  for (int i = 0; i < 20; ++i) {
    const CommandBits cmd((i * 40503u + 17u) & 0xffffu);
    ASSERT_EQ(a.step(cmd), fresh.step(cmd));
  }
}

// Holds the arm still on the current target and steps with no command.
void reach(ArmWorld& world, const Eigen::Vector2d& point) {
  const Eigen::Vector2d q = inverse_kinematics(world.params(), point);
  ASSERT_TRUE(q.allFinite());
  world.set_joint_state(q, {0.0, 0.0}, q);
}

void expect_targets_cycle(ArmWorld& world, const Targets& targets) {
  const SensorGroup& radial = world.layout().group("target_radial_error");
  for (int lap = 0; lap < 2; ++lap) {
    for (std::size_t i = 0; i < targets.size(); ++i) {
      EXPECT_EQ(world.task().target_index(), i);
      // Far from the target: not reached, the target stays.
      reach(world, targets[(i + 1) % targets.size()]);
      ArmState s = world.step(CommandBits{});
      EXPECT_FALSE(world.info().reached);
      EXPECT_FALSE(s[radial.start]);
      EXPECT_EQ(world.task().target_index(), i);
      // On it: reached; the state still shows this target; the next one is current afterwards.
      reach(world, targets[i] + Eigen::Vector2d(0.02, -0.015));  // 2.5 cm off
      s = world.step(CommandBits{});
      EXPECT_TRUE(world.info().reached);
      EXPECT_TRUE(s[radial.start]);
      EXPECT_EQ(world.info().target, targets[i]);
      EXPECT_EQ(world.info().target_index, i);
      EXPECT_NEAR(world.info().distance, 0.025, 1e-3);
      EXPECT_EQ(world.task().target_index(), (i + 1) % targets.size());
    }
  }
}

TEST(ArmWorld, SubtaskATargetsSwitchWhenReached) {
  ArmWorld world(0);
  ASSERT_EQ(world.task().targets(), subtask_a());
  expect_targets_cycle(world, subtask_a());
}

TEST(ArmWorld, SubtaskBTargetsSwitchWhenReached) {
  ArmWorld world(0);
  world.set_task(subtask_b());
  EXPECT_EQ(world.task().target_index(), 0u);
  expect_targets_cycle(world, subtask_b());
}

TEST(ArmWorld, AllFourTargetsLieInsideTheJointRanges) {
  const ArmParams p;
  for (const Targets* task : {&subtask_a(), &subtask_b()})
    for (const auto& target : *task) {
      const Eigen::Vector2d q = inverse_kinematics(p, target);
      EXPECT_GT(q.x(), p.shoulder_range.lower);
      EXPECT_LT(q.x(), p.shoulder_range.upper);
      EXPECT_GT(q.y(), p.elbow_range.lower);
      EXPECT_LT(q.y(), p.elbow_range.upper);
    }
}

TEST(ArmWorld, BadParametersThrowNamingTheParameter) {
  const auto expect_bad = [](auto change, const std::string& name) {
    ArmParams p;
    change(p);
    try {
      ArmWorld world(0, p);
      ADD_FAILURE() << name << ": no error";
    } catch (const InvalidParameter& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  const double nan = std::nan("");
  expect_bad([](ArmParams& p) { p.upper_arm_mass = 0.0; }, "upper_arm_mass");
  expect_bad([](ArmParams& p) { p.forearm_mass = -1.0; }, "forearm_mass");
  expect_bad([nan](ArmParams& p) { p.upper_arm_length = nan; }, "upper_arm_length");
  expect_bad([](ArmParams& p) { p.forearm_inertia = 0.0; }, "forearm_inertia");
  expect_bad([](ArmParams& p) { p.upper_arm_com = 0.5; }, "upper_arm_com");
  expect_bad([](ArmParams& p) { p.elbow_range = {1.0, 0.5}; }, "elbow_range");
  expect_bad([](ArmParams& p) { p.shoulder_range = {-4.0, 1.0}; }, "shoulder_range");
  expect_bad([nan](ArmParams& p) { p.stiffness(0, 1) = nan; }, "stiffness");
  expect_bad([](ArmParams& p) { p.step_sizes[2] = 0.0; }, "step_sizes");
  expect_bad([](ArmParams& p) { p.time_step = 0.0; }, "time_step");
  expect_bad([](ArmParams& p) { p.transition_time = 1.0; }, "transition_time");
  expect_bad([](ArmParams& p) { p.rest_posture.y() = 3.0; }, "rest_posture");
  expect_bad([](ArmParams& p) { p.reach_tolerance = 0.05; }, "radial_error_edges");
  expect_bad([](ArmParams& p) { p.target_x_edges[3] = p.target_x_edges[2]; }, "target_x_edges");
  expect_bad([](ArmParams& p) { p.constraint_erp = 2.0; }, "constraint_erp");
}

TEST(ArmWorld, BadCommandsAndTasksThrow) {
  ArmWorld world(0);
  ArmState command;
  command.set(20);
  EXPECT_THROW(world.step(command), std::invalid_argument);
  EXPECT_THROW(world.set_task({}), InvalidParameter);
  EXPECT_THROW(world.set_task({{0.0, std::nan("")}}), InvalidParameter);
  EXPECT_THROW(world.set_joint_state({5.0, 1.0}, {0, 0}, {0, 0}), std::invalid_argument);
}

TEST(ArmWorld, ABlownUpSimulationRaisesUntilReset) {
  // Stiff, undamped, coarse time step: explicit-ish integration diverges.
  ArmParams p;
  p.stiffness = Eigen::Matrix2d::Identity() * 5e4;
  p.damping.setZero();
  p.time_step = 0.01;
  p.joint_limits_enabled = false;
  ArmWorld world(0, p);
  EXPECT_THROW(
      {
        for (int i = 0; i < 50; ++i) world.step(bits({3, 11}));
      },
      SimulationError);
  EXPECT_THROW(world.step(CommandBits{}), SimulationError);  // stays broken
  world.reset();
  EXPECT_NO_THROW(world.sense());
}

TEST(ArmWorld, OdeErrorsBecomeExceptionsNotAborts) {
  ArmWorld world(0, with_physics(Physics::ode));  // installs the handlers
  EXPECT_THROW(dDebug(1, "test of the debug handler %d", 42), SimulationError);
  EXPECT_THROW(dError(2, "test of the error handler"), SimulationError);
  try {
    dDebug(3, "value %d", 7);
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("value 7"), std::string::npos);
  }
}

TEST(ArmWorld, AnOdeInternalCheckInsideAStepBecomesAnException) {
#if defined(__SANITIZE_ADDRESS__)
  // ODE is not exception-safe: when our handler's exception leaves dWorldStep, ODE's per-step
  // job bookkeeping (80 bytes) is never freed, which LeakSanitizer rightly reports. Losing 80
  // bytes beats abort(); the direct handler test above still runs under ASan.
  GTEST_SKIP() << "leaks 80 bytes inside ODE by design; run without AddressSanitizer";
#endif
  // A degenerate but "valid" body (vanishing inertia) trips an ODE internal check in the first
  // step: we get an exception, the process lives on.
  ArmParams p = with_physics(Physics::ode);
  p.upper_arm_inertia = 1e-200;
  EXPECT_THROW(
      {
        ArmWorld bad(0, p);
        for (int i = 0; i < 5; ++i) bad.step(bits({3}));
      },
      SimulationError);
}

// --- Copies by replay ---------------------------------------------------------------------------
namespace {

void expect_same_info(const StepInfo& a, const StepInfo& b) {
  EXPECT_EQ(a.hand, b.hand);
  EXPECT_EQ(a.joint_angles, b.joint_angles);
  EXPECT_EQ(a.joint_velocities, b.joint_velocities);
  EXPECT_EQ(a.equilibrium, b.equilibrium);
  EXPECT_EQ(a.target_index, b.target_index);
  EXPECT_EQ(a.iteration, b.iteration);
}

void drive(ArmWorld& world, std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  for (int i = 0; i < n; ++i) world.step(bits({static_cast<int>(rng() % 16)}));
}

}  // namespace

class ArmWorldReplay : public ::testing::TestWithParam<Physics> {};

TEST_P(ArmWorldReplay, ReplayedWorldContinuesBitForBitLikeTheOriginal) {
  ArmWorld world(7, with_physics(GetParam()));
  drive(world, 1, 60);
  world.set_task(subtask_b());
  world.simulate_steps(5);
  world.set_joint_state({0.6, 1.2}, {0.1, -0.2}, {0.7, 1.1});
  drive(world, 2, 40);
  ArmWorld copy = ArmWorld::replay(world.params(), world.history());
  EXPECT_EQ(copy.state(), world.state());
  expect_same_info(copy.info(), world.info());
  std::mt19937_64 rng(3);
  for (int i = 0; i < 60; ++i) {
    const CommandBits c = bits({static_cast<int>(rng() % 16)});
    ASSERT_EQ(world.step(c), copy.step(c)) << "step " << i;
    expect_same_info(copy.info(), world.info());
  }
}

INSTANTIATE_TEST_SUITE_P(BothPhysics, ArmWorldReplay, ::testing::Values(Physics::eigen, Physics::ode));

TEST(ArmWorldHistory, ResetStartsAnEmptyHistoryWithItsSeed) {
  ArmWorld world(3);
  drive(world, 1, 5);
  EXPECT_EQ(world.history().commands.size(), 5u);
  world.reset(11);
  EXPECT_EQ(world.history().seed, 11u);
  EXPECT_TRUE(world.history().commands.empty());
  EXPECT_TRUE(world.history().events.empty());
}

TEST(ArmWorldHistory, ReplayRejectsEventsOutOfOrder) {
  ArmHistory h;
  h.commands = {1, 2};
  ArmEvent e;
  e.kind = ArmEvent::Kind::simulate_steps;
  e.at = 3;
  h.events.push_back(e);
  EXPECT_THROW(ArmWorld::replay(ArmParams{}, h), std::invalid_argument);
}

TEST(ArmWorldHistory, AWorldWhoseSimulationFailedHasNoHistory) {
  ArmParams p;
  p.max_joint_speed = 1e-6;  // any movement is "too fast"
  ArmWorld world(0, p);
  EXPECT_THROW(world.step(bits({0})), SimulationError);
  EXPECT_THROW(world.history(), SimulationError);
  world.reset();
  EXPECT_NO_THROW(world.history());
}

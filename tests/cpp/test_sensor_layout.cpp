// Specification of the 246-bit state (paper Table I) and its binning (docs/world.md).
#include "becca/arm/arm_world.hpp"
#include "becca/arm/sensor_layout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace becca::arm;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::size_t count_in(const ArmState& s, const SensorGroup& g) {
  std::size_t n = 0;
  for (std::size_t i = g.start; i < g.stop; ++i) n += s[i];
  return n;
}

// The single set bit of a one-hot group, relative to the group's start.
std::size_t hot_bin(const ArmState& s, const SensorGroup& g) {
  for (std::size_t i = g.start; i < g.stop; ++i)
    if (s[i]) return i - g.start;
  ADD_FAILURE() << g.name << " has no bit set";
  return g.size();
}

SensorReading reading_at(const Eigen::Vector2d& angles) {
  SensorReading r;
  r.joint_angles = angles;
  r.target = {0.0, 0.15};
  r.radial_error = 0.3;
  return r;
}

}  // namespace

TEST(SensorLayout, GroupsFollowTableIInOrderAndSize) {
  const std::vector<std::pair<std::string, std::size_t>> table{
      {"command_shoulder_flexion", 4}, {"command_shoulder_extension", 4}, {"command_elbow_flexion", 4},
      {"command_elbow_extension", 4},  {"target_x", 10},                  {"target_y", 10},
      {"target_radial_error", 10},     {"target_angular_error", 8},       {"target_angular_error_fine", 36},
      {"shoulder_coarse", 11},         {"elbow_coarse", 13},              {"shoulder_fine", 55},
      {"elbow_fine", 65},              {"shoulder_velocity", 6},          {"elbow_velocity", 6}};
  const SensorLayout layout{ArmParams{}};
  ASSERT_EQ(layout.groups().size(), table.size());
  std::size_t next = 0;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const SensorGroup& g = layout.groups()[i];
    EXPECT_EQ(g.name, table[i].first);
    EXPECT_EQ(g.start, next) << g.name;
    EXPECT_EQ(g.size(), table[i].second) << g.name;
    EXPECT_EQ(g.is_command, i < 4) << g.name;
    if (!g.is_command) EXPECT_EQ(g.edges.size(), g.size() + 1) << g.name;
    next = g.stop;
  }
  EXPECT_EQ(next, 246u);
  EXPECT_EQ(layout.n_bits(), 246u);
}

TEST(SensorLayout, UnknownGroupNameThrows) {
  const SensorLayout layout{ArmParams{}};
  EXPECT_THROW(layout.group("shoulder_medium"), std::out_of_range);
  EXPECT_EQ(layout.group("elbow_fine").start, 169u);
}

TEST(SensorLayout, BinIndexIsHalfOpenAndClampsOutside) {
  const std::vector<double> edges{0.0, 1.0, 2.0, 4.0};
  EXPECT_EQ(bin_index(edges, -10.0), 0u);
  EXPECT_EQ(bin_index(edges, 0.0), 0u);
  EXPECT_EQ(bin_index(edges, 0.999), 0u);
  EXPECT_EQ(bin_index(edges, 1.0), 1u);  // an edge belongs to the bin above it
  EXPECT_EQ(bin_index(edges, 3.9), 2u);
  EXPECT_EQ(bin_index(edges, 4.0), 2u);
  EXPECT_EQ(bin_index(edges, 1e9), 2u);
  EXPECT_EQ(bin_index(edges, std::nan("")), 0u);
}

TEST(SensorLayout, EverySensorGroupIsOneHotAndCommandBitsAreCopied) {
  const SensorLayout layout{ArmParams{}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-10.0, 10.0);
  for (int trial = 0; trial < 2000; ++trial) {
    SensorReading r;
    r.command = CommandBits(rng() & 0xffff);
    r.target = {wide(rng), wide(rng)};
    r.radial_error = std::abs(wide(rng));
    r.angular_error = std::fmod(std::abs(wide(rng)), 2.0 * kPi);
    r.joint_angles = {wide(rng), wide(rng)};
    r.joint_velocities = {wide(rng), wide(rng)};
    const ArmState s = layout.encode(r);
    for (std::size_t i = 0; i < kCommandBits; ++i) EXPECT_EQ(s[i], r.command[i]);
    for (const auto& g : layout.groups())
      if (!g.is_command) EXPECT_EQ(count_in(s, g), 1u) << g.name;
    for (std::size_t i = kStateBits; i < kStateWidth; ++i) EXPECT_FALSE(s[i]);
  }
}

TEST(SensorLayout, KnownJointAnglesGiveKnownBins) {
  // Default ranges: shoulder [-20, 90] deg, elbow [20, 150] deg; coarse bins 10 deg, fine 2 deg.
  const SensorLayout layout{ArmParams{}};
  const ArmState s = layout.encode(reading_at({45.0 * kDegree, 91.0 * kDegree}));
  EXPECT_EQ(hot_bin(s, layout.group("shoulder_coarse")), 6u);  // 45 + 20 = 65 deg -> 6
  EXPECT_EQ(hot_bin(s, layout.group("shoulder_fine")), 32u);   // 65 / 2 -> 32
  EXPECT_EQ(hot_bin(s, layout.group("elbow_coarse")), 7u);     // 91 - 20 = 71 deg -> 7
  EXPECT_EQ(hot_bin(s, layout.group("elbow_fine")), 35u);      // 71 / 2 -> 35
  const ArmState ends = layout.encode(reading_at({-20.0 * kDegree, 150.0 * kDegree}));
  EXPECT_EQ(hot_bin(ends, layout.group("shoulder_coarse")), 0u);
  EXPECT_EQ(hot_bin(ends, layout.group("shoulder_fine")), 0u);
  EXPECT_EQ(hot_bin(ends, layout.group("elbow_coarse")), 12u);
  EXPECT_EQ(hot_bin(ends, layout.group("elbow_fine")), 64u);
}

TEST(SensorLayout, PositionBinsFollowTheJointRanges) {
  ArmParams p;
  p.shoulder_range = {0.0, 1.1};
  const SensorLayout layout{p};
  const auto& edges = layout.group("shoulder_coarse").edges;
  EXPECT_DOUBLE_EQ(edges.front(), 0.0);
  EXPECT_DOUBLE_EQ(edges.back(), 1.1);
  EXPECT_NEAR(edges[1], 0.1, 1e-15);
  const ArmState s = layout.encode(reading_at({0.55, 1.0}));
  EXPECT_EQ(hot_bin(s, layout.group("shoulder_coarse")), 5u);
  EXPECT_EQ(hot_bin(s, layout.group("shoulder_fine")), 27u);  // 0.55 / 0.02 = 27.5
}

TEST(SensorLayout, TargetsOfSubtasksAAndBGiveKnownBins) {
  const SensorLayout layout{ArmParams{}};
  const auto bins = [&](const Eigen::Vector2d& target) {
    SensorReading r;
    r.target = target;
    const ArmState s = layout.encode(r);
    return std::pair{hot_bin(s, layout.group("target_x")), hot_bin(s, layout.group("target_y"))};
  };
  // x edges step 5 cm from -22.5 cm; y edges step 6 cm from 0.
  EXPECT_EQ(bins({0.0, 0.15}), (std::pair<std::size_t, std::size_t>{4, 2}));
  EXPECT_EQ(bins({0.0, 0.45}), (std::pair<std::size_t, std::size_t>{4, 7}));
  EXPECT_EQ(bins({0.10, 0.15}), (std::pair<std::size_t, std::size_t>{6, 2}));
  EXPECT_EQ(bins({0.10, 0.45}), (std::pair<std::size_t, std::size_t>{6, 7}));
}

TEST(SensorLayout, RadialErrorBinZeroIsWithinReachTolerance) {
  const SensorLayout layout{ArmParams{}};
  const auto bin = [&](double distance) {
    SensorReading r;
    r.radial_error = distance;
    return hot_bin(layout.encode(r), layout.group("target_radial_error"));
  };
  EXPECT_EQ(bin(0.0), 0u);
  EXPECT_EQ(bin(0.0399), 0u);
  EXPECT_EQ(bin(0.04), 1u);
  EXPECT_EQ(bin(0.13), 3u);
  EXPECT_EQ(bin(0.55), 9u);
  EXPECT_EQ(bin(3.0), 9u);
}

TEST(SensorLayout, AngularErrorBinsAre45And10Degrees) {
  const SensorLayout layout{ArmParams{}};
  const auto bins = [&](double degrees) {
    SensorReading r;
    r.angular_error = degrees * kDegree;
    const ArmState s = layout.encode(r);
    return std::pair{hot_bin(s, layout.group("target_angular_error")),
                     hot_bin(s, layout.group("target_angular_error_fine"))};
  };
  EXPECT_EQ(bins(0.0), (std::pair<std::size_t, std::size_t>{0, 0}));
  EXPECT_EQ(bins(44.0), (std::pair<std::size_t, std::size_t>{0, 4}));
  EXPECT_EQ(bins(91.0), (std::pair<std::size_t, std::size_t>{2, 9}));  // target ahead of the hand
  EXPECT_EQ(bins(359.0), (std::pair<std::size_t, std::size_t>{7, 35}));
}

TEST(SensorLayout, VelocityBinsSplitSignAndSpeed) {
  const SensorLayout layout{ArmParams{}};
  const auto bin = [&](double v) {
    SensorReading r;
    r.joint_velocities = {v, -v};
    const ArmState s = layout.encode(r);
    const std::size_t shoulder = hot_bin(s, layout.group("shoulder_velocity"));
    EXPECT_EQ(hot_bin(s, layout.group("elbow_velocity")), v == 0.0 ? 3u : 5u - shoulder);
    return shoulder;
  };
  EXPECT_EQ(bin(-5.0), 0u);
  EXPECT_EQ(bin(-0.5), 1u);
  EXPECT_EQ(bin(-0.1), 2u);
  EXPECT_EQ(bin(0.0), 3u);
  EXPECT_EQ(bin(0.5), 4u);
  EXPECT_EQ(bin(1.5), 5u);
}

TEST(SensorLayout, GoalMaskIsTheRadialErrorBinZeroBit) {
  const SensorLayout layout{ArmParams{}};
  const ArmState goal = layout.goal_mask();
  EXPECT_EQ(goal.count(), 1u);
  EXPECT_TRUE(goal[layout.group("target_radial_error").start]);
  const ArmState commands = layout.command_mask();
  EXPECT_EQ(commands.count(), 16u);
  for (std::size_t i = 0; i < 16; ++i) EXPECT_TRUE(commands[i]);
}

TEST(SensorLayout, WorldStateShowsTheArmItSenses) {
  // End to end: put the arm at a known posture and read the bits back.
  ArmWorld world(0);
  const Eigen::Vector2d q{33.0 * kDegree, 101.0 * kDegree};
  world.set_joint_state(q, {0.0, 0.0}, q);
  const ArmState s = world.sense();
  const SensorLayout& layout = world.layout();
  EXPECT_EQ(hot_bin(s, layout.group("shoulder_coarse")), 5u);  // 53 deg above -20
  EXPECT_EQ(hot_bin(s, layout.group("shoulder_fine")), 26u);
  EXPECT_EQ(hot_bin(s, layout.group("elbow_coarse")), 8u);  // 81 deg above 20
  EXPECT_EQ(hot_bin(s, layout.group("elbow_fine")), 40u);
  EXPECT_EQ(hot_bin(s, layout.group("shoulder_velocity")), 3u);
  const Eigen::Vector2d hand = forward_kinematics(world.params(), q).hand;
  const Eigen::Vector2d error = Eigen::Vector2d(0.0, 0.15) - hand;
  double direction = std::atan2(error.y(), error.x());
  if (direction < 0) direction += 2 * kPi;
  EXPECT_EQ(hot_bin(s, layout.group("target_angular_error")), static_cast<std::size_t>(direction / (kPi / 4)));
  EXPECT_EQ(hot_bin(s, layout.group("target_angular_error_fine")), static_cast<std::size_t>(direction / (kPi / 18)));
  for (std::size_t i = 0; i < kCommandBits; ++i) EXPECT_FALSE(s[i]);
}

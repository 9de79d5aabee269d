// The 246-bit state of the reaching World, paper Table I, in the table's order. Command groups
// (bits 0-15) hold the command that produced the movement, any subset of bits; every sensor
// group is one-hot: exactly one bit, the bin its value falls into. docs/world.md lists the bins.
#pragma once

#include "becca/arm/arm_params.hpp"
#include "becca/core/state.hpp"

#include <Eigen/Core>

#include <bitset>
#include <cstddef>
#include <string>
#include <vector>

namespace becca::arm {

constexpr std::size_t kStateBits = 246;   // Table I total
constexpr std::size_t kStateWidth = 256;  // the bitset width that holds it
constexpr std::size_t kCommandBits = 16;  // 4 groups of 4 step sizes
using ArmState = becca::State<kStateWidth>;
// Bit 4*g + i: group g (shoulder flexion, shoulder extension, elbow flexion, elbow extension),
// step size i (ArmParams::step_sizes[i]).
using CommandBits = std::bitset<kCommandBits>;

struct SensorGroup {
  std::string name;
  std::size_t start = 0;  // first bit
  std::size_t stop = 0;   // one past the last bit
  // n+1 increasing edges for n bins (sensor groups); bin i is [edges[i], edges[i+1]), values
  // outside fall into the end bins. Empty for command groups.
  std::vector<double> edges;
  std::string unit;       // of the edges ("m", "rad", "rad/s"); "rad" step sizes for commands
  bool is_command = false;
  std::size_t size() const { return stop - start; }
};

// The raw quantities the state encodes, at the end of a movement.
struct SensorReading {
  CommandBits command;
  Eigen::Vector2d target{0.0, 0.0};        // m, body frame
  double radial_error = 0.0;               // m, |target - hand|
  double angular_error = 0.0;              // rad, direction of target - hand, [0, 2 pi)
  Eigen::Vector2d joint_angles{0.0, 0.0};  // rad (shoulder, elbow)
  Eigen::Vector2d joint_velocities{0.0, 0.0};  // rad/s
};

// Index of the bin `value` falls into (edges as in SensorGroup; NaN goes to bin 0).
std::size_t bin_index(const std::vector<double>& edges, double value);

class SensorLayout {
 public:
  // Group order and sizes are fixed (Table I); edges come from the parameters.
  explicit SensorLayout(const ArmParams& params);

  const std::vector<SensorGroup>& groups() const { return groups_; }
  // Throws std::out_of_range for an unknown name.
  const SensorGroup& group(const std::string& name) const;
  std::size_t n_bits() const { return kStateBits; }

  ArmState encode(const SensorReading& reading) const;
  // The goal: the radial-error bin 0 bit (hand within reach_tolerance of the target).
  ArmState goal_mask() const;
  // True on bits 0-15.
  ArmState command_mask() const;

 private:
  std::vector<SensorGroup> groups_;
  void set_bin(ArmState& state, std::size_t group_index, double value) const;
};

// Names in Table I order.
const std::vector<std::string>& group_names();

}  // namespace becca::arm

#include "becca/arm/sensor_layout.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace becca::arm {

namespace {

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

// Table I: name and number of bits, in order.
struct GroupSpec {
  const char* name;
  std::size_t size;
};
constexpr GroupSpec kGroups[] = {
    {"command_shoulder_flexion", 4},   {"command_shoulder_extension", 4},
    {"command_elbow_flexion", 4},      {"command_elbow_extension", 4},
    {"target_x", 10},                  {"target_y", 10},
    {"target_radial_error", 10},       {"target_angular_error", 8},
    {"target_angular_error_fine", 36}, {"shoulder_coarse", 11},
    {"elbow_coarse", 13},              {"shoulder_fine", 55},
    {"elbow_fine", 65},                {"shoulder_velocity", 6},
    {"elbow_velocity", 6},
};
constexpr std::size_t kNumGroups = sizeof(kGroups) / sizeof(kGroups[0]);

// Group indices used by encode().
enum : std::size_t {
  kTargetX = 4,
  kTargetY,
  kRadialError,
  kAngularError,
  kAngularErrorFine,
  kShoulderCoarse,
  kElbowCoarse,
  kShoulderFine,
  kElbowFine,
  kShoulderVelocity,
  kElbowVelocity,
};

std::vector<double> uniform_edges(double lower, double upper, std::size_t n_bins) {
  std::vector<double> edges(n_bins + 1);
  for (std::size_t i = 0; i <= n_bins; ++i)
    edges[i] = lower + (upper - lower) * static_cast<double>(i) / static_cast<double>(n_bins);
  edges[n_bins] = upper;  // exact, whatever the rounding above
  return edges;
}

template <std::size_t N>
std::vector<double> to_vector(const std::array<double, N>& a) {
  return std::vector<double>(a.begin(), a.end());
}

}  // namespace

std::size_t bin_index(const std::vector<double>& edges, double value) {
  const std::size_t n_bins = edges.size() - 1;
  if (!(value >= edges[1])) return 0;  // below the first interior edge, or NaN
  // First edge greater than value; bins are half-open [edges[i], edges[i+1]).
  const auto it = std::upper_bound(edges.begin() + 1, edges.end() - 1, value);
  const std::size_t bin = static_cast<std::size_t>(it - edges.begin()) - 1;
  return std::min(bin, n_bins - 1);
}

const std::vector<std::string>& group_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& g : kGroups) v.emplace_back(g.name);
    return v;
  }();
  return names;
}

SensorLayout::SensorLayout(const ArmParams& params) {
  std::size_t start = 0;
  for (std::size_t i = 0; i < kNumGroups; ++i) {
    SensorGroup g;
    g.name = kGroups[i].name;
    g.start = start;
    g.stop = start + kGroups[i].size;
    start = g.stop;
    if (i < 4) {
      g.is_command = true;
      g.unit = "rad";
    }
    groups_.push_back(std::move(g));
  }
  groups_[kTargetX].edges = to_vector(params.target_x_edges);
  groups_[kTargetX].unit = "m";
  groups_[kTargetY].edges = to_vector(params.target_y_edges);
  groups_[kTargetY].unit = "m";
  groups_[kRadialError].edges = to_vector(params.radial_error_edges);
  groups_[kRadialError].unit = "m";
  groups_[kAngularError].edges = uniform_edges(0.0, kTwoPi, 8);  // 45 deg bins
  groups_[kAngularError].unit = "rad";
  groups_[kAngularErrorFine].edges = uniform_edges(0.0, kTwoPi, 36);  // 10 deg bins
  groups_[kAngularErrorFine].unit = "rad";
  const JointRange& s = params.shoulder_range;
  const JointRange& e = params.elbow_range;
  groups_[kShoulderCoarse].edges = uniform_edges(s.lower, s.upper, 11);
  groups_[kElbowCoarse].edges = uniform_edges(e.lower, e.upper, 13);
  groups_[kShoulderFine].edges = uniform_edges(s.lower, s.upper, 55);
  groups_[kElbowFine].edges = uniform_edges(e.lower, e.upper, 65);
  for (std::size_t i = kShoulderCoarse; i <= kElbowFine; ++i) groups_[i].unit = "rad";
  groups_[kShoulderVelocity].edges = to_vector(params.velocity_edges);
  groups_[kElbowVelocity].edges = to_vector(params.velocity_edges);
  groups_[kShoulderVelocity].unit = groups_[kElbowVelocity].unit = "rad/s";
  if (start != kStateBits) throw std::logic_error("SensorLayout: Table I does not sum to 246");
}

const SensorGroup& SensorLayout::group(const std::string& name) const {
  for (const auto& g : groups_)
    if (g.name == name) return g;
  throw std::out_of_range("no sensor group named '" + name + "'");
}

void SensorLayout::set_bin(ArmState& state, std::size_t group_index, double value) const {
  const SensorGroup& g = groups_[group_index];
  state.set(g.start + bin_index(g.edges, value));
}

ArmState SensorLayout::encode(const SensorReading& r) const {
  ArmState state;
  for (std::size_t i = 0; i < kCommandBits; ++i)
    if (r.command[i]) state.set(i);
  set_bin(state, kTargetX, r.target.x());
  set_bin(state, kTargetY, r.target.y());
  set_bin(state, kRadialError, r.radial_error);
  set_bin(state, kAngularError, r.angular_error);
  set_bin(state, kAngularErrorFine, r.angular_error);
  set_bin(state, kShoulderCoarse, r.joint_angles.x());
  set_bin(state, kElbowCoarse, r.joint_angles.y());
  set_bin(state, kShoulderFine, r.joint_angles.x());
  set_bin(state, kElbowFine, r.joint_angles.y());
  set_bin(state, kShoulderVelocity, r.joint_velocities.x());
  set_bin(state, kElbowVelocity, r.joint_velocities.y());
  return state;
}

ArmState SensorLayout::goal_mask() const {
  ArmState mask;
  mask.set(groups_[kRadialError].start);
  return mask;
}

ArmState SensorLayout::command_mask() const {
  ArmState mask;
  for (std::size_t i = 0; i < kCommandBits; ++i) mask.set(i);
  return mask;
}

}  // namespace becca::arm

// The saved form of an ArmWorld (arm_world_state.hpp).
#include "becca/arm/arm_world_state.hpp"

#include <stdexcept>
#include <string>

namespace becca::arm {

void check_version(std::int64_t version) {
  if (version != ArmWorldState::kVersion)
    throw std::invalid_argument("ArmWorld state: unknown version " + std::to_string(version));
}

std::string encode_commands(const std::vector<std::uint16_t>& commands) {
  std::string bytes(2 * commands.size(), '\0');
  for (std::size_t i = 0; i < commands.size(); ++i) {
    bytes[2 * i] = static_cast<char>(commands[i] & 0xFFu);
    bytes[2 * i + 1] = static_cast<char>(commands[i] >> 8);
  }
  return bytes;
}

std::vector<std::uint16_t> decode_commands(const std::string& bytes) {
  if (bytes.size() % 2 != 0) throw std::invalid_argument("ArmWorld state commands: odd number of bytes (2 per step)");
  std::vector<std::uint16_t> commands(bytes.size() / 2);
  for (std::size_t i = 0; i < commands.size(); ++i)
    commands[i] = static_cast<std::uint16_t>(static_cast<unsigned char>(bytes[2 * i]) |
                                             (static_cast<unsigned char>(bytes[2 * i + 1]) << 8));
  return commands;
}

const char* event_kind_name(ArmEvent::Kind kind) {
  switch (kind) {
    case ArmEvent::Kind::set_task:
      return "set_task";
    case ArmEvent::Kind::set_joint_state:
      return "set_joint_state";
    case ArmEvent::Kind::simulate_steps:
      return "simulate_steps";
  }
  return "?";
}

ArmEvent::Kind event_kind(const std::string& name) {
  for (ArmEvent::Kind k : {ArmEvent::Kind::set_task, ArmEvent::Kind::set_joint_state, ArmEvent::Kind::simulate_steps})
    if (name == event_kind_name(k)) return k;
  throw std::invalid_argument("ArmWorld state events: unknown kind '" + name + "'");
}

std::array<double, 6> joint_state_values(const ArmEvent& e) {
  return {e.angles.x(), e.angles.y(), e.velocities.x(), e.velocities.y(), e.equilibrium.x(), e.equilibrium.y()};
}

void set_joint_state_values(ArmEvent& e, const std::array<double, 6>& v) {
  e.angles = {v[0], v[1]};
  e.velocities = {v[2], v[3]};
  e.equilibrium = {v[4], v[5]};
}

ArmWorldState save_state(const ArmWorld& world) {
  ArmWorldState state;
  state.params = world.params();
  state.history = world.history();
  return state;
}

ArmWorld load_state(const ArmWorldState& state) {
  check_version(state.version);
  state.params.validate();
  for (const ArmEvent& e : state.history.events)
    if (e.kind == ArmEvent::Kind::simulate_steps && e.steps > ArmWorld::kMaxSimulateSteps)
      throw std::invalid_argument("ArmWorld state simulate_steps: " + std::to_string(e.steps) +
                                  " steps, above the limit of " + std::to_string(ArmWorld::kMaxSimulateSteps));
  try {
    return ArmWorld::replay(state.params, state.history);
  } catch (const SimulationError& e) {
    throw std::invalid_argument(std::string("ArmWorld state does not replay: ") + e.what());
  }
}

}  // namespace becca::arm

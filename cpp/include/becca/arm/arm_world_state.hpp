// The saved form of an ArmWorld (Python's pickle of bc.ArmWorld, docs/world.md "Copies"): the
// world is rebuilt by replaying the calls since its last reset (ArmWorld::replay), so what is
// saved is its parameters and that history. This header defines the layout and checks it; a
// reader (the Python binding) only converts the values.
//
// Layout, version 1, as a 5-tuple in Python:
//   (version = 1, params, seed, commands, events)
//   params:   the ArmParams fields by name (the defaults for a missing one);
//   seed:     the seed of the last reset, an int in [0, 2**64);
//   commands: 2 bytes per step(), little-endian, bit i = command bit i (encode_commands);
//   events:   the rarer calls in call order, each (kind, at, payload): kind one of
//             event_kind_name(), at the number of steps before the call, payload
//             set_task: the targets ((x, y), ...); set_joint_state: 6 numbers (angles,
//             velocities, equilibrium; joint_state_values); simulate_steps: the step count.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "becca/arm/arm_world.hpp"

namespace becca::arm {

struct ArmWorldState {
  static constexpr std::int64_t kVersion = 1;  // the layout above

  std::int64_t version = kVersion;
  ArmParams params;
  ArmHistory history;
};

// Throws std::invalid_argument ("ArmWorld state: unknown version ...") unless `version` is
// ArmWorldState::kVersion (a reader can check it before reading the rest).
void check_version(std::int64_t version);

// The commands of a history as bytes (2 per step, little-endian) and back. decode_commands
// throws std::invalid_argument for an odd number of bytes.
std::string encode_commands(const std::vector<std::uint16_t>& commands);
std::vector<std::uint16_t> decode_commands(const std::string& bytes);

// The name of an event kind in the saved layout ("set_task", "set_joint_state",
// "simulate_steps") and back; event_kind() throws std::invalid_argument for another name.
const char* event_kind_name(ArmEvent::Kind kind);
ArmEvent::Kind event_kind(const std::string& name);

// A set_joint_state event's payload: angles, velocities, equilibrium (x, y each) and back.
std::array<double, 6> joint_state_values(const ArmEvent& event);
void set_joint_state_values(ArmEvent& event, const std::array<double, 6>& values);

// The world's saved state: its params and history (ArmWorld::history(): throws
// SimulationError if the simulation failed since the last reset).
ArmWorldState save_state(const ArmWorld& world);

// The world `state` describes, rebuilt by replay. Throws std::invalid_argument ("ArmWorld
// state ...") for an unknown version (check_version), invalid params (InvalidParameter), a simulate_steps event above
// ArmWorld::kMaxSimulateSteps, a malformed history, or a history that blows up on replay.
ArmWorld load_state(const ArmWorldState& state);

}  // namespace becca::arm

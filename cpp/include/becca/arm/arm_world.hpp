// The World of the paper's reaching simulation (II.D): a planar two-link human arm (upper arm;
// forearm + hand) in the horizontal plane, shoulder fixed to the torso, simulated as two rigid
// bodies joined by hinges (ArmParams::physics: ODE itself, or RigidArm, a closed-form replica
// of ODE's step) and driven by equilibrium-point control. One step() is one movement = one
// BECCA iteration; the returned state is the 246-bit vector of Table I. ODE stays behind a
// pimpl: no ODE header here.
//
// Threads: one ArmWorld must not be used from two threads at once (the Python binding locks
// each world); separate worlds may. ODE worlds serialise their ODE calls on one process-wide
// mutex (ODE shares state between worlds); eigen worlds share nothing.
#pragma once

#include "becca/arm/arm_params.hpp"
#include "becca/arm/reaching_task.hpp"
#include "becca/arm/sensor_layout.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

namespace becca::arm {

// The simulation blew up (NaN, a joint faster than max_joint_speed) or ODE reported an error.
// The world must be reset() before further use. Python sees it as becca_cpp.SimulationError
// (a RuntimeError).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What happened in the last movement (or at reset).
struct StepInfo {
  Eigen::Vector2d hand{0.0, 0.0};              // m, hand centre at the end of the movement
  Eigen::Vector2d elbow{0.0, 0.0};             // m
  Eigen::Vector2d joint_angles{0.0, 0.0};      // rad (shoulder, elbow)
  Eigen::Vector2d joint_velocities{0.0, 0.0};  // rad/s
  Eigen::Vector2d equilibrium{0.0, 0.0};       // rad, where the command moved it
  Eigen::Vector2d target{0.0, 0.0};            // m, the target the returned state shows
  std::size_t target_index = 0;                // index of that target in the task
  bool reached = false;                        // hand ended within the reach tolerance of it
  double distance = 0.0;                       // m, hand to that target
  std::uint64_t iteration = 0;                 // movements since reset
};

// Planar forward kinematics with the world's conventions (arm_params.hpp), Eigen only.
struct ArmKinematics {
  Eigen::Vector2d elbow;
  Eigen::Vector2d hand;
  Eigen::Vector2d upper_arm_com;
  Eigen::Vector2d forearm_com;
};
ArmKinematics forward_kinematics(const ArmParams& params, const Eigen::Vector2d& joint_angles);

// The state-changing calls since the last reset(), enough to rebuild a world exactly
// (ArmWorld::replay): the physics' internal state (ODE's bodies, RigidArm's) cannot be set from
// joint angles alone, but the world is deterministic given its params, the reset seed and the
// calls that followed. 2 bytes per step; the rarer calls are listed in `events`.
struct ArmEvent {
  enum class Kind : std::uint8_t { set_task, set_joint_state, simulate_steps };
  Kind kind = Kind::set_task;
  std::size_t at = 0;  // the number of steps (entries of ArmHistory::commands) before this call
  Targets targets;     // set_task
  Eigen::Vector2d angles{0.0, 0.0}, velocities{0.0, 0.0}, equilibrium{0.0, 0.0};  // set_joint_state
  std::size_t steps = 0;                                                            // simulate_steps
};

struct ArmHistory {
  std::uint64_t seed = 0;               // of the last reset (or the constructor)
  std::vector<std::uint16_t> commands;  // one per step(): bit i = command bit i
  std::vector<ArmEvent> events;         // in call order; `at` non-decreasing, <= commands.size()
};

class ArmWorld {
 public:
  // Validates params (InvalidParameter) and resets with `seed`.
  explicit ArmWorld(std::uint64_t seed = 0, const ArmParams& params = ArmParams{});
  ~ArmWorld();
  ArmWorld(ArmWorld&&) noexcept;
  ArmWorld& operator=(ArmWorld&&) noexcept;
  ArmWorld(const ArmWorld&) = delete;
  ArmWorld& operator=(const ArmWorld&) = delete;

  std::size_t n_bits() const { return kStateBits; }
  const ArmParams& params() const;
  const SensorLayout& layout() const;
  ArmState command_mask() const { return layout().command_mask(); }
  ArmState goal_mask() const { return layout().goal_mask(); }

  // A new initial posture drawn from `seed` (if none is given, the seed of the last reset, or
  // the constructor's before any), the task back at its first target. Returns the state sensed there (command bits clear).
  ArmState reset();
  ArmState reset(std::uint64_t seed);

  // One movement. A state argument may have only command bits (0-15) set, else
  // std::invalid_argument. Throws SimulationError if the simulation blows up.
  ArmState step(const CommandBits& command);
  ArmState step(const ArmState& command);

  const StepInfo& info() const;
  // The state returned by the last reset() or step().
  const ArmState& state() const;
  // Replaces the task (targets in m, body frame) and starts it at its first target; the next
  // step() is judged against it. Throws InvalidParameter for an empty or non-finite list.
  void set_task(const Targets& targets);
  const ReachingTask& task() const;

  // --- Lower-level access, for tests, benchmarks and drawing ---------------------------------
  // The state the world would sense now for `command` (no simulation).
  ArmState sense(const CommandBits& command = {}) const;
  // Puts the arm at `angles` with `velocities` and the equilibrium at `equilibrium` (each
  // angle must lie within its joint range when limits are enabled).
  void set_joint_state(const Eigen::Vector2d& angles, const Eigen::Vector2d& velocities,
                       const Eigen::Vector2d& equilibrium);
  // Advances the physics by n steps of time_step holding the equilibrium fixed. The call
  // cannot be interrupted, so n is bounded (as ArmParams bounds a movement):
  // std::invalid_argument above kMaxSimulateSteps.
  static constexpr std::size_t kMaxSimulateSteps = 10'000'000;
  void simulate_steps(std::size_t n);
  Eigen::Vector2d joint_angles() const;
  Eigen::Vector2d joint_velocities() const;
  Eigen::Vector2d equilibrium() const;
  // Kinetic energy of both bodies from their velocities (ODE's, or RigidArm's), J.
  double kinetic_energy() const;
  // Centres of mass of the two bodies (upper arm, forearm), m, body frame.
  Eigen::Vector2d upper_arm_body_position() const;
  Eigen::Vector2d forearm_body_position() const;
  // Equilibrium increment (rad, shoulder and elbow) a command asks for, before clamping.
  Eigen::Vector2d command_increment(const CommandBits& command) const;

  // --- Copies (pickle, deepcopy) -----------------------------------------------------------
  // The calls since the last reset(). Throws SimulationError if the simulation failed since
  // then (a failed movement stops part-way; such a world is not copied: reset() it first).
  ArmHistory history() const;
  // A world built with (history.seed, params) that has replayed `history`: it continues
  // bit-for-bit like the world the history came from (not with use_quick_step: ODE's quick
  // step does not repeat itself even for the same seed and commands). Throws
  // std::invalid_argument (InvalidParameter) for a malformed history or params and
  // SimulationError if the replay blows up. Cost: one movement per logged step.
  static ArmWorld replay(const ArmParams& params, const ArmHistory& history);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace becca::arm

// Many independent arm Worlds stepped in one call: arm i has its own seed, posture, task and
// target, and a batch step is exactly arm i's ArmWorld::step for every i (the same states and
// infos as n separate worlds; tests/cpp/test_arm_batch.cpp). For vectorised learners (the
// Gymnasium vector environment, python/becca_cpp/arm/gym_vector_env.py), where one call per
// batch instead of one per arm is what keeps Python's overhead out of the loop.
#pragma once

#include "becca/arm/arm_world.hpp"

#include <cstdint>
#include <vector>

namespace becca::arm {

class ArmBatch {
 public:
  // One arm per seed, all with `params` (validated; InvalidParameter). Throws
  // std::invalid_argument for an empty seed list.
  explicit ArmBatch(const std::vector<std::uint64_t>& seeds, const ArmParams& params = ArmParams{});

  std::size_t size() const { return worlds_.size(); }
  const ArmParams& params() const { return worlds_.front().params(); }
  ArmWorld& arm(std::size_t i);  // std::out_of_range past size()
  const ArmWorld& arm(std::size_t i) const;

  // Resets every arm with its last seed, or with new seeds (one per arm, else
  // std::invalid_argument). Writes the states (size() of them) into `states`.
  void reset(std::vector<ArmState>& states);
  void reset(const std::vector<std::uint64_t>& seeds, std::vector<ArmState>& states);

  // One movement of every arm, arm i with commands[i] (size() of them, else
  // std::invalid_argument). Every arm is stepped even if one blows up; afterwards a
  // SimulationError names the arms that did (they must be reset; the others moved normally).
  void step(const std::vector<CommandBits>& commands, std::vector<ArmState>& states);

  // The same task for every arm (each starts at its first target).
  void set_task(const Targets& targets);

 private:
  std::vector<ArmWorld> worlds_;
};

}  // namespace becca::arm

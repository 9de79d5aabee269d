#include "becca/arm/arm_batch.hpp"

#include <stdexcept>
#include <string>

namespace becca::arm {

ArmBatch::ArmBatch(const std::vector<std::uint64_t>& seeds, const ArmParams& params) {
  if (seeds.empty()) throw std::invalid_argument("ArmBatch: needs at least one arm (seed)");
  params.validate();
  worlds_.reserve(seeds.size());
  for (std::uint64_t seed : seeds) worlds_.emplace_back(seed, params);
}

ArmWorld& ArmBatch::arm(std::size_t i) {
  if (i >= worlds_.size())
    throw std::out_of_range("arm " + std::to_string(i) + " out of range for a batch of " + std::to_string(size()));
  return worlds_[i];
}

const ArmWorld& ArmBatch::arm(std::size_t i) const { return const_cast<ArmBatch*>(this)->arm(i); }

void ArmBatch::reset(std::vector<ArmState>& states) {
  states.resize(size());
  for (std::size_t i = 0; i < size(); ++i) states[i] = worlds_[i].reset();
}

void ArmBatch::reset(const std::vector<std::uint64_t>& seeds, std::vector<ArmState>& states) {
  if (seeds.size() != size())
    throw std::invalid_argument("seeds: expected " + std::to_string(size()) + " (one per arm), got " +
                                std::to_string(seeds.size()));
  states.resize(size());
  for (std::size_t i = 0; i < size(); ++i) states[i] = worlds_[i].reset(seeds[i]);
}

void ArmBatch::step(const std::vector<CommandBits>& commands, std::vector<ArmState>& states) {
  if (commands.size() != size())
    throw std::invalid_argument("commands: expected " + std::to_string(size()) + " (one per arm), got " +
                                std::to_string(commands.size()));
  states.resize(size());
  std::string failed;
  std::string first_message;
  for (std::size_t i = 0; i < size(); ++i) {
    try {
      states[i] = worlds_[i].step(commands[i]);
    } catch (const SimulationError& error) {
      failed += (failed.empty() ? "" : ", ") + std::to_string(i);
      if (first_message.empty()) first_message = error.what();
      states[i] = worlds_[i].state();
    }
  }
  if (!failed.empty())
    throw SimulationError("arm(s) " + failed + " of the batch failed and must be reset; the first: " + first_message);
}

void ArmBatch::set_task(const Targets& targets) {
  const ReachingTask check(targets, params().reach_tolerance);  // InvalidParameter before any change
  for (ArmWorld& world : worlds_) world.set_task(targets);
}

}  // namespace becca::arm

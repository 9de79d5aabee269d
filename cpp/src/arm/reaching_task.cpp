#include "becca/arm/reaching_task.hpp"

#include "becca/arm/arm_params.hpp"

#include <cmath>
#include <string>

namespace becca::arm {

const Targets& subtask_a() {
  static const Targets targets{{0.0, 0.15}, {0.0, 0.45}};
  return targets;
}

const Targets& subtask_b() {
  static const Targets targets{{0.10, 0.15}, {0.10, 0.45}};
  return targets;
}

ReachingTask::ReachingTask(Targets targets, double tolerance)
    : targets_(std::move(targets)), tolerance_(tolerance) {
  if (targets_.empty()) throw InvalidParameter("task: needs at least one target");
  for (std::size_t i = 0; i < targets_.size(); ++i)
    if (!targets_[i].allFinite())
      throw InvalidParameter("task: target " + std::to_string(i) + " has a non-finite coordinate");
  if (!(std::isfinite(tolerance) && tolerance > 0.0))
    throw InvalidParameter("reach_tolerance: must be positive and finite (m)");
}

bool ReachingTask::within(const Eigen::Vector2d& hand) const {
  return (target() - hand).norm() < tolerance_;
}

void ReachingTask::advance() { index_ = (index_ + 1) % targets_.size(); }

}  // namespace becca::arm

// The reaching task (paper II.D): a cycle of targets; the current one is replaced by the next
// once the hand centre ends a movement within the reach tolerance of it.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace becca::arm {

using Targets = std::vector<Eigen::Vector2d>;

// Subtask A: on the midline, 15 cm then 45 cm ahead of the sternum (m, body frame).
const Targets& subtask_a();
// Subtask B: A shifted 10 cm to the right.
const Targets& subtask_b();

class ReachingTask {
 public:
  // Throws InvalidParameter if targets is empty or holds a non-finite coordinate, or if
  // tolerance is not positive and finite.
  ReachingTask(Targets targets, double tolerance);

  const Targets& targets() const { return targets_; }
  std::size_t target_index() const { return index_; }
  const Eigen::Vector2d& target() const { return targets_[index_]; }
  double tolerance() const { return tolerance_; }

  // Whether `hand` is within the tolerance of the current target.
  bool within(const Eigen::Vector2d& hand) const;
  // Moves on to the next target (cyclically).
  void advance();
  // Back to the first target.
  void restart() { index_ = 0; }

 private:
  Targets targets_;
  double tolerance_;
  std::size_t index_ = 0;
};

}  // namespace becca::arm

// The Planner's exploration schedule (python/becca_cpp/planner.py, ExplorationSchedule;
// docs/agent.md): the probability of exploring although a good plan is available, as a
// function of the Planner's decision count. The first piece of the Planner ported to C++
// (issue 34); it must give the Python schedule's numbers bit for bit, so the arithmetic is the
// Python expression's, in its order:
//
//   epsilon(step) = end + (start - end) * 0.5 ^ (step / half_life),   start if start == end
//
// (IEEE doubles, std::pow as Python's float ** calls the C library's pow; the build has no
// floating-point contraction, CMAKE_CXX_EXTENSIONS OFF, so no fused multiply-add changes the
// rounding). This is only the extra exploration: the Planner always explores where it knows no
// plan, whatever the schedule says.
#pragma once

#include <cstdint>
#include <string>

namespace becca::agent {

struct ExplorationSchedule {
  // Exploration probability at step 0, in [0, 1]. 0.3: on the corridor test world nearly one
  // decision in three off-plan kept finding other routes (docs/lab/rounds/round00.md, "Tuning").
  double start = 0.3;
  // Long-run exploration probability, in [0, 1] (same measurement; the "learned" preset uses 0).
  double end = 0.05;
  // Steps (decisions) for the distance to `end` to halve, finite and > 0. 2000: two of the
  // paper's 1000-iteration blocks, so exploration has settled by the end of epoch A1.
  double half_life = 2000.0;

  // A schedule that is `epsilon` at every step (Python's ExplorationSchedule.constant).
  static ExplorationSchedule constant(double epsilon) { return ExplorationSchedule{epsilon, epsilon, 1.0}; }

  // std::invalid_argument naming the field ("ExplorationSchedule.start: ...") unless valid.
  void validate() const;

  // The exploration probability at decision number `step` (0-based).
  double operator()(std::uint64_t step) const;

  // Python's repr: "ExplorationSchedule(start=0.3, end=0.05, half_life=2000.0)".
  std::string repr() const;
};

}  // namespace becca::agent

// The learned projection's rule (see learned_projection.hpp).
#include "becca/agent/learned_projection.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace becca::agent {

namespace {

std::string number(double x) {
  std::string s = std::to_string(x);
  return s;
}

void check_share(const char* key, double x) {
  if (!(x >= 0.0 && x <= 1.0))
    throw std::invalid_argument(std::string("learned_context['") + key + "']: expected a number in [0, 1], got " +
                                number(x));
}

}  // namespace

LearnedContextConfig LearnedContextConfig::learned() {
  LearnedContextConfig c;
  c.min_frequency = 0.0;
  // 0.001: the context's expected recurrence rate, one state in a thousand (docs/agent.md).
  c.min_recurrence = 0.001;
  c.min_lift = 0.0;
  c.by_lift = true;
  c.tails_on_success = true;
  c.erase_loops = true;
  // 0.8: leaves out bits set in more than 80% of the states (on the arm, the target's position
  // while it stays put), so contexts carry over when such a bit changes
  // (docs/lab/decisions/max-frequency.md).
  c.max_frequency = 0.8;
  // per_goal: a new goal's contexts are chosen by what precedes that goal
  // (docs/lab/decisions/per-goal-counts.md).
  c.per_goal = true;
  // narrow a plan that succeeded 3 times and then fails where a slow bit of its successful
  // starts is missing (docs/lab/decisions/narrowing.md).
  c.narrow_after = 3;
  c.narrow_slow = true;
  return c;
}

ProjectionRule LearnedContextConfig::projection() const {
  ProjectionRule rule;
  rule.min_frequency = min_frequency;
  rule.min_recurrence = min_recurrence;
  rule.min_lift = min_lift;
  rule.by_lift = by_lift;
  rule.max_frequency = max_frequency;
  return rule;
}

void LearnedContextConfig::validate() const {
  check_share("min_frequency", min_frequency);
  check_share("min_recurrence", min_recurrence);
  if (!(min_lift >= 0.0 && min_lift < INFINITY))
    throw std::invalid_argument("learned_context['min_lift']: expected a number in [0, inf), got " + number(min_lift));
  check_share("max_frequency", max_frequency);
  if (narrow_after < 0 || narrow_after > 2147483647)
    throw std::invalid_argument("learned_context['narrow_after']: expected an int from 0 (off) to 2,147,483,647, got " +
                                std::to_string(narrow_after));
  projection().validate();
}

}  // namespace becca::agent

// The goal-group replay's rule check (see goal_replay.hpp).
#include "becca/agent/goal_replay.hpp"

#include <stdexcept>
#include <string>

namespace becca::agent {

void GoalReplayConfig::validate() const {
  if (history < 1 || history > kMaxHistory)
    throw std::invalid_argument("goal_replay['history']: expected an int from 1 to 1,048,576, got " +
                                std::to_string(history));
  if (node_budget < 1 || node_budget > 2147483647)
    throw std::invalid_argument("goal_replay['node_budget']: expected an int from 1 to 2,147,483,647, got " +
                                std::to_string(node_budget));
}

}  // namespace becca::agent

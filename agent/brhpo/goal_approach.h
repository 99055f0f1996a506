// The subtasks of recorded evaluation episodes grouped by how far from the task goal each began
// (`brhpo subtasks RUN`): what the high level asks for near the goal, and whether the low level
// takes the agent there and keeps it there. Success as the paper counts it is decided at the
// episode's last step, so a high level that sends the agent back out of the goal's ball once it
// is inside (a subgoal that is not the goal) shows here and nowhere else: any-step success can
// be 1 while success_final is 0 (agent/brhpo/README.md, "Reacher3D", eighth sitting).
#pragma once

#include <string>
#include <vector>

#include "common/trajectory.h"

namespace brhpo {

// Means over the subtasks of one group (distances in goal units, L2).
struct GoalApproachRow {
  std::string group;           // e.g. "start in the goal ball"
  int count = 0;               // subtasks in the group
  double start_to_goal = 0;    // |psi(s_start) - goal|
  double subgoal_step = 0;     // |g - psi(s_start)|: how far the subgoal asked the agent to go
  double subgoal_to_goal = 0;  // |g - goal|
  double end_to_goal = 0;      // |psi(s_end) - goal|
  double end_to_subgoal = 0;   // |psi(s_end) - g|
  double reachability = 0;     // mean R as recorded (Eq. 4)
  double ended_in_ball = 0;    // share of subtasks that ended within the success radius
};

// Groups: every subtask; those that began inside the success radius; between one and two
// radii; beyond two; the episodes' last subtasks. A group without subtasks has count 0 and NaN
// means. Trajectories whose goal vectors do not have goal_dim entries are skipped.
std::vector<GoalApproachRow> GoalApproach(const std::vector<Trajectory>& trajectories,
                                          double success_radius);

// The rows as a fixed-width text table (one header line, one line per group).
std::string FormatGoalApproach(const std::vector<GoalApproachRow>& rows);

}  // namespace brhpo

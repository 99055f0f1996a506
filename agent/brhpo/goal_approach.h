// The subtasks of recorded evaluation episodes grouped by how far from the task goal each began
// (`brhpo subtasks RUN`): what the high level asks for near the goal, and whether the low level
// takes the agent there and keeps it there. Success as the paper counts it is decided at the
// episode's last step, so a high level that sends the agent back out of the goal's ball once it
// is inside (a subgoal that is not the goal) shows here and nowhere else: any-step success can
// be 1 while success_final is 0 (agent/brhpo/README.md, "Reacher3D", eighth sitting).
#pragma once

#include <cstdint>
#include <functional>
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
  double toward_subgoal = 0;   // (psi(s_end) - psi(s_start)) . u, u the unit vector towards g
                               // (0 when g is the start): how far the low level followed the
                               // subgoal. Far below subgoal_step, the agent held still or went
                               // elsewhere (AntMazeSmall's ant at the goal, agent/brhpo/README.md)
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

// Where the recorded episodes ended, the second table of `brhpo subtasks`: episodes grouped by
// a name for the place of their last achieved point (the app names maze cells, "cell (4, 2) at
// (8, 24): free"). A task's trap shows as the place where most failing episodes end: AntPush's
// block pushed into the goal corridor leaves the ant in the block's old cell, AntFall's
// straight way ends on the chasm's floor (bench/README.md, "AntFall").
struct EpisodeEndRow {
  std::string place;
  int count = 0;              // episodes that ended there
  int succeeded = 0;          // of them, success as the paper counts it (success_final)
  double final_distance = 0;  // mean distance to the goal at the last step
  double height = 0;          // mean third goal coordinate (z) of the end points; NaN when
                              // the goals have fewer than three
  int64_t first_step = 0;     // the training steps of the first and the last recording that
  int64_t last_step = 0;      //   ended there
};

// The groups, most episodes first (ties in the order of `place`). Trajectories without
// achieved points are skipped.
std::vector<EpisodeEndRow> EpisodeEnds(
    const std::vector<Trajectory>& trajectories,
    const std::function<std::string(const Eigen::VectorXf& end)>& place);

// The rows as a fixed-width text table (one header line, one line per place).
std::string FormatEpisodeEnds(const std::vector<EpisodeEndRow>& rows);

}  // namespace brhpo

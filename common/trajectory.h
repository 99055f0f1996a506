// A recorded episode as plain data: what the trainer records and the renderer draws.
//
// Per step the achieved goal psi(s) (and optionally every visual's pose, so the episode can be
// re-rendered without physics); per subtask its absolute subgoal and reachability R.
// Stored as JSON (format in common/TRAJECTORY.md) under <run>/trajectories/.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace brhpo {

struct SubtaskRecord {
  int start_step = 0;         // index into Trajectory::achieved where the subtask began
  int end_step = 0;           // index where it ended (exclusive of nothing: achieved[end])
  Eigen::VectorXf subgoal;    // absolute subgoal g = psi(s_start) + g_rel, (goal_dim)
  float reachability = 0.0f;  // R_i of docs/algorithm.md (0 when the initial distance is 0)
};

struct Trajectory {
  std::string task;        // world name, e.g. "AntMaze"
  std::string algo;        // e.g. "brhpo"
  int64_t train_step = 0;  // env steps of training when recorded
  int episode = 0;         // index within its evaluation
  int goal_dim = 0;
  Eigen::VectorXf desired_goal;  // (goal_dim)
  bool success = false;          // threshold met at some step
  bool success_final = false;    // threshold met at the last step
  float final_distance = 0.0f;
  float episode_return = 0.0f;            // sum of task rewards
  std::vector<Eigen::VectorXf> achieved;  // (steps + 1) x (goal_dim): psi(s_0) ... psi(s_T)
  std::vector<SubtaskRecord> subtasks;
  // Optional: per recorded step, the pose of each named visual as 7 numbers
  // (px, py, pz, qw, qx, qy, qz); poses[t].size() == 7 * visual_names.size().
  std::vector<std::string> visual_names;
  std::vector<std::vector<float>> poses;
};

// Writes a trajectory as JSON, atomically. Throws brhpo::Error naming the file on failure.
void WriteTrajectory(const Trajectory& trajectory, const std::string& path);
// Reads a trajectory. Throws brhpo::Error naming the file and the field on malformed input.
Trajectory ReadTrajectory(const std::string& path);

// Keeps steps 0..last of a trajectory (`brhpo render --first`, `--until-success`): the achieved
// points and poses after `last` are dropped, the subtasks that started by then are kept with
// their ends clamped to `last`, the others dropped. last <= 0, or a trajectory no longer than
// last + 1 points, is left as it is (so FirstSuccessStep's -1 keeps the whole episode). The
// episode's summary (success, final distance, return) is left as recorded.
void TruncateTrajectory(int last, Trajectory* trajectory);

// The first step whose achieved goal is within `radius` of the desired goal (the tasks'
// success test, distance <= radius), or -1 when none is, or the goals' sizes are not goal_dim.
int FirstSuccessStep(const Trajectory& trajectory, double radius);

}  // namespace brhpo

// Deterministic evaluation of a BrhpoAgent (docs/algorithm.md, "Evaluation protocol"), with the
// episodes recorded as Trajectory data (common/trajectory.h) and an optional per-step callback (the
// renderer draws frames from it while the episode runs).
//
// Protocol: episodes on the task's evaluation goals (GoalMode::kEval), deterministic actions at
// both levels (the policies' means), each episode run for its full length:
//   success        the success threshold was met at some step (the released code's measure; it
//                  stops the episode there, which does not change whether it was met);
//   success_final  met at the last step (the paper's wording);
//   final_distance distance to the goal at the last step; return = sum of task rewards;
//   reachability   mean R over the episodes' subtasks (NaN for the flat agent);
//   r_to_success   mean R over the subtasks begun before the episode's first successful step:
//                  those an evaluation that stops at success (the released code's) would run,
//                  so none of the subtasks spent in the goal's ball after it was reached;
//   physics_failed share of the episodes the physics ended (StepResult::physics_failed): a
//                  body too fast, out of the world or non-finite; such an episode is short.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "agent/brhpo/brhpo.h"
#include "common/rng.h"
#include "common/trajectory.h"
#include "sim/env.h"

namespace brhpo {

// What the callback sees after every Reset and every evaluation step.
struct EvalStepInfo {
  int episode = 0;                           // index within this evaluation
  int step = 0;                              // 1-based step within the episode; 0 after Reset
  const StepResult* result = nullptr;        // the step's result (null after Reset)
  const ResetResult* reset = nullptr;        // the Reset's result (after Reset only)
  const Eigen::VectorXf* subgoal = nullptr;  // absolute subgoal in force (task goal if flat;
                                             // null after Reset)
  bool subtask_ended = false;                // this step ended a subtask
};
// Called after each episode's Reset (step 0: the state a trajectory's first point records) and
// after each Step, with the environment (for Snapshot()) and the step's information. A callback
// that holds the environment may step it on a branch of its own, provided it restores the
// episode (GoalEnv::RestoreEpisode) before it returns: the low-level probe (low_probe.h) does.
using EvalStepCallback = std::function<void(const GoalEnv& env, const EvalStepInfo& info)>;

// One evaluation goal's share of the episodes, where the evaluation draws its goals from a fixed
// list of two or more (GoalEnv::eval_goal_points): the headline success_final averages a goal
// that is always reached with one that never is (AntBigMaze's near and far goal).
struct GoalOutcome {
  Eigen::VectorXf goal;     // the list's point
  int episodes = 0;         // episodes that asked for it (nearest listed point to their goal)
  float success_final = 0;  // fractions of those episodes (NaN when there are none)
  float success = 0;
  float final_distance = 0;  // their mean
};

struct EvalMetrics {
  int episodes = 0;
  float success = 0;         // fraction of episodes
  float success_final = 0;   // fraction of episodes
  float final_distance = 0;  // mean over episodes, goal units
  float episode_return = 0;  // mean over episodes
  float reachability = 0;    // mean R over all subtasks (NaN when there are none)
  // Mean R over the subtasks begun before their episode's first successful step (every
  // subtask of an episode that never succeeds); NaN when there are none.
  float r_to_success = std::numeric_limits<float>::quiet_NaN();
  // Over all subtasks of the evaluation (NaN when there are none): quantiles of R, share of
  // subgoal dimensions at the box face, share of subgoals in free space.
  float r_p50 = 0, r_p90 = 0, r_max = 0;
  float saturation = 0;
  float subgoal_free = 0;
  // Share of episodes in which the robot was down at some step (GoalEnv::counts_falls); NaN
  // where the world does not count falls.
  float fell = std::numeric_limits<float>::quiet_NaN();
  // Share of all the evaluation's steps with the robot up (not fallen); NaN as fell.
  float upright = std::numeric_limits<float>::quiet_NaN();
  // Share of episodes ended by a physics failure (StepResult::physics_failed).
  float physics_failed = 0;
  // Per listed evaluation goal, in the list's order, when there are two or more; else empty.
  std::vector<GoalOutcome> by_goal;
};

struct EvalResult {
  int64_t train_step = 0;
  EvalMetrics metrics;
  std::vector<Trajectory> trajectories;  // the first `record` episodes
};

// Runs `episodes` deterministic episodes of agent on env. Resets draw from rng. The first
// `record` episodes are returned as trajectories labelled with task, algo and train_step.
// The agent's replays and weights are not changed. Throws what env and agent throw.
// explore_rng (a diagnostic, `brhpo eval --stochastic`): when given, both levels sample their
// actions from it as in training (ActMode::kExplore) instead of taking the policies' means.
EvalResult Evaluate(GoalEnv& env, BrhpoAgent& agent, int episodes, int record, Rng& rng,
                    int64_t train_step, const EvalStepCallback& callback = nullptr,
                    Rng* explore_rng = nullptr);

// One line of an evaluation's metrics, as `brhpo train` and `brhpo eval` print it:
// "<label> step N: success_final S  (any step A)  final_distance D  return G  reachability R
// (to success R') (E episodes)", then "  fell F  upright U" where the world counts falls and
// "  physics failed P" where some episode ended in a physics failure, and with two to four
// listed evaluation goals "  by goal: (32, 8) 7/7, (66, 0) 0/3" (final successes of episodes).
std::string FormatEvalLine(const std::string& label, const EvalResult& eval);

}  // namespace brhpo

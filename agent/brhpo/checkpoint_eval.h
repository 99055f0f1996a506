// Evaluating a run's checkpoint after training: what `brhpo eval` prints and `brhpo render`
// draws. The checkpoint's agent (LoadTrainedPolicy, which refuses another run's checkpoint)
// runs the trainer's evaluation protocol (evaluate.h) with the run's evaluation generator
// (EvalRng(config.seed)), so that the episodes are the ones the run's eval.csv row of that step
// measured. Optionally every visual's pose is recorded with each trajectory (the frames of a
// video), and the steps are counted on stderr.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "agent/brhpo/brhpo_config.h"
#include "agent/brhpo/evaluate.h"
#include "sim/env.h"

namespace brhpo {

struct CheckpointEvalOptions {
  int episodes = 1;
  int record = 0;           // the first `record` episodes come back as trajectories
  bool stochastic = false;  // sample both levels' actions (from Rng(seed + 1)), not the means
  // Pose recording: the environment's pose of every visual, which it updates in place after
  // each Reset and Step (sim/tasks' TaskEnv::visual_poses() with EnvOptions::record_poses), and
  // the visuals' names. When set, each recorded trajectory carries them (Trajectory::poses:
  // one entry per point, the state after Reset and then after each Step; visual_names).
  const Eigen::VectorXf* visual_poses = nullptr;
  std::vector<std::string> visual_names;
  // "evaluate: step N/M" on stderr (common/progress.h), M = episodes x the episode length.
  bool show_progress = false;
};

// Runs the episodes on env. An environment that takes its evaluation goals in turn must be at
// the first one (TaskEnv::set_eval_episode(0)), as the trainer puts it before each evaluation.
// Throws brhpo::Error naming the checkpoint: Checkpoint::Load's and LoadTrainedPolicy's errors
// (another run's checkpoint, other sizes), and a pose count that does not match the points of a
// trajectory; and whatever env throws.
EvalResult EvaluateCheckpoint(const std::string& checkpoint_path, const BrhpoConfig& config,
                              GoalEnv& env, const CheckpointEvalOptions& options);

// `brhpo eval --json`: one JSON object with the checkpoint's path, its step, the number of
// episodes, success_final, success, final_distance, return, reachability and whether the
// actions were sampled (stochastic), the per-goal outcomes (by_goal) and the start the episodes
// began at when it was not the world's (`brhpo eval --start`; null otherwise).
std::string EvalJson(const EvalResult& result, const std::string& checkpoint_path, bool stochastic,
                     const std::optional<Eigen::Vector2d>& start = std::nullopt);

}  // namespace brhpo

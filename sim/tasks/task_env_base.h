// TaskEnvBase: what every task shares, written once (internal to sim/tasks).
//
// It owns the GoalEnv bookkeeping so each task implements only its physics: the action check
// (size, finiteness) and clipping, the episode counter and truncation, the goal draw (training
// or evaluation, from the WorldSpec), reward and success, the per-step noise stream, the
// last-good-observation fallback when physics fails, and pose recording. Subclasses fill the
// hooks below. Every vector used by Step is sized at construction: Step allocates nothing.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/rng.h"
#include "sim/tasks/make_env.h"
#include "worlds/loader/world_spec.h"

namespace brhpo::tasks {

class TaskEnvBase : public TaskEnv {
 public:
  // --- GoalEnv ---
  std::string name() const override { return spec_.name; }
  int observation_dim() const override { return observation_dim_; }
  int action_dim() const override { return action_space_.dim(); }
  int goal_dim() const override { return spec_.goal_dim; }
  const BoxSpace& action_space() const override { return action_space_; }
  const BoxSpace& subgoal_space() const override { return subgoal_space_; }
  int max_episode_steps() const override { return spec_.episode_steps; }
  float success_radius() const override { return static_cast<float>(spec_.success_radius); }
  double control_period() const override { return spec_.control_period; }
  void Reset(Rng& rng, GoalMode mode, ResetResult* out) override;
  void Step(const Eigen::Ref<const Eigen::VectorXf>& action, StepResult* out) override;
  BoxSpace goal_bounds() const override;
  bool IsFreeGoal(const Eigen::Ref<const Eigen::VectorXf>& goal) const override;
  std::vector<Eigen::VectorXf> eval_goal_points() const override;  // the world's eval_goals
  // Dense: -||achieved - desired||; sparse: 0 if that distance <= success_radius, else -1.
  float TaskReward(const Eigen::Ref<const Eigen::VectorXf>& achieved,
                   const Eigen::Ref<const Eigen::VectorXf>& desired) const override;
  // The episode's bookkeeping (steps, goal, last good observation, the evaluation-goal index)
  // and the task's state (TaskStateSize), with the per-step noise stream.
  bool can_save_episode() const override { return true; }
  void SaveEpisode(EpisodeState* out) const override;
  void RestoreEpisode(const EpisodeState& state) override;

  // --- TaskEnv ---
  const WorldSpec& spec() const override { return spec_; }
  double noise_sigma() const override { return noise_sigma_; }
  const std::vector<std::string>& visual_names() const override { return visual_names_; }
  const Eigen::VectorXf& visual_poses() const override { return visual_poses_; }
  void set_eval_episode(int index) override { eval_episode_ = index; }

  // The desired goal of the running episode, (goal_dim).
  const Eigen::VectorXf& desired_goal() const { return goal_; }
  // Control steps taken in the running episode.
  int steps() const { return steps_; }

 protected:
  // Validates options (noise sigma); the subclass constructor calls Init() once the physics
  // is built.
  TaskEnvBase(WorldSpec spec, const EnvOptions& options);
  // Sizes every buffer. action_space: the robot's actuator box; observation_dim: the layout's.
  // Also reads the visual names from Snapshot() when recording poses.
  void Init(BoxSpace action_space, int observation_dim);

  // --- Hooks ---
  // Puts the physics at the start of an episode (start noise from rng) for the goal `goal`,
  // with the robot moved by `start` in (x, y) from where the world puts it (a maze's training
  // start, SampleTrainingStart; zero in evaluation and in every arm world).
  virtual void ResetPhysics(Rng& rng, const Eigen::VectorXf& goal,
                            const Eigen::Vector2d& start) = 0;
  // One control step with the clipped action (action_dim). Returns false when the physics
  // failed (non-finite state or a body outside the world).
  virtual bool AdvancePhysics(const Eigen::VectorXf& action) = 0;
  // Adds `noise` (2 numbers for mazes: x, y; 3 for arms: x, y, z) to the robot. Called after
  // each control step when sigma > 0.
  virtual void ApplyNoise(const Eigen::Vector3d& noise) = 0;
  // Writes the observation (observation_dim) and psi(s) (goal_dim) of the current state.
  virtual void Observe(Eigen::VectorXf* observation, Eigen::VectorXf* achieved) = 0;
  // The task's distance for reward and success. Default: ||achieved - goal||. Pusher judges
  // the puck instead of the tip.
  virtual float TaskDistance(const Eigen::VectorXf& achieved, const Eigen::VectorXf& goal) const;
  // Writes 7 numbers per visual (px, py, pz, qw, qx, qy, qz) into poses, in Snapshot() order.
  virtual void WriteVisualPoses(Eigen::VectorXf* poses) const = 0;
  // Whether the robot is down in the current state (only asked when counts_falls()).
  virtual bool Fallen() const { return false; }
  // Everything of the task's that changes within an episode, as numbers (the physics'
  // PhysicsWorld::GetState and what the task keeps between steps): TaskStateSize() of them.
  virtual int TaskStateSize() const = 0;
  virtual void WriteTaskState(Eigen::Ref<Eigen::VectorXd> out) const = 0;
  virtual void ReadTaskState(const Eigen::Ref<const Eigen::VectorXd>& in) = 0;

  const WorldSpec spec_;

 private:
  void FillResult(StepResult* out, bool physics_failed);
  // SaveEpisode's numbers before the task's: running, steps, the evaluation-goal index, goal,
  // action, observation, psi(s).
  int EpisodeHeaderSize() const;

  double noise_sigma_ = 0.0;  // m
  bool record_poses_ = false;
  int observation_dim_ = 0;
  BoxSpace action_space_;
  BoxSpace subgoal_space_;
  std::vector<std::string> visual_names_;

  // Episode state.
  bool running_ = false;  // between Reset and the end of the episode
  int steps_ = 0;
  int eval_episode_ = 0;
  Eigen::Vector2d eval_start_ = Eigen::Vector2d::Zero();  // EnvOptions::eval_start, or S
  Rng noise_rng_;                    // the per-step noise stream, split off the Reset rng
  Eigen::VectorXf goal_;             // (goal_dim)
  Eigen::VectorXf action_;           // (action_dim), clipped
  Eigen::VectorXf observation_;      // (observation_dim), last good
  Eigen::VectorXf achieved_;         // (goal_dim), last good
  Eigen::VectorXf new_observation_;  // (observation_dim), scratch
  Eigen::VectorXf new_achieved_;     // (goal_dim), scratch
  Eigen::VectorXf visual_poses_;     // (7 * visuals) when recording, else empty
};

}  // namespace brhpo::tasks

// The goal-conditioned environment contract (design.md, "The environment contract").
//
// No Bullet types here: the agent and the renderer see environments only through this header
// (target brhpo_sim: sim/'s own headers, never Bullet). Sizes are fixed for an environment's
// lifetime, and Step/Reset write into caller-owned results so that a training loop allocates
// nothing per step once the result vectors have their size.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "sim/scene.h"

namespace brhpo {

// An axis-aligned box [low, high] in R^n.
struct BoxSpace {
  Eigen::VectorXf low;   // (n)
  Eigen::VectorXf high;  // (n)
  int dim() const { return static_cast<int>(low.size()); }
};

// Which goals Reset draws: the task's training distribution or its evaluation goals.
enum class GoalMode { kTrain, kEval };

struct ResetResult {
  Eigen::VectorXf observation;    // (observation_dim)
  Eigen::VectorXf achieved_goal;  // psi(s), (goal_dim)
  Eigen::VectorXf desired_goal;   // the task goal g-hat, (goal_dim)
};

struct StepResult {
  Eigen::VectorXf observation;    // (observation_dim), always finite
  Eigen::VectorXf achieved_goal;  // psi(s'), (goal_dim), always finite
  float reward = 0.0f;            // task reward (dense -distance or sparse 0/-1)
  float distance = 0.0f;          // distance from achieved to desired goal, task units
  bool success = false;           // distance <= success radius at this step
  bool terminated = false;        // a real termination (stops bootstrapping)
  bool truncated = false;         // time limit reached (bootstraps)
  bool physics_failed = false;    // state went non-finite or left the world; episode over
  bool fallen = false;  // the robot is down this step (GoalEnv::counts_falls); no termination
};

// A copy of a running episode (GoalEnv::SaveEpisode): everything that sets its future, for
// diagnostics that branch off a state and come back to it (`brhpo probe` drives the low level
// towards fixed subgoals from the states of an evaluation, then resumes the evaluation). The
// numbers' layout is the environment's own; the noise stream is the per-step one.
struct EpisodeState {
  Eigen::VectorXd numbers;
  Rng noise;
};

class GoalEnv {
 public:
  virtual ~GoalEnv() = default;

  virtual std::string name() const = 0;
  virtual int observation_dim() const = 0;
  virtual int action_dim() const = 0;
  virtual int goal_dim() const = 0;
  // Actions outside this box are clipped by Step.
  virtual const BoxSpace& action_space() const = 0;
  // The high level's relative-subgoal box, as declared by the world.
  virtual const BoxSpace& subgoal_space() const = 0;
  // Episode length in control steps (Step sets truncated on the last one).
  virtual int max_episode_steps() const = 0;
  // Success radius in goal units.
  virtual float success_radius() const = 0;
  // Control period, seconds.
  virtual double control_period() const = 0;

  // Starts an episode. All randomness (start noise, goal, noise stream) comes from rng, so
  // the same rng state gives the same episode bit for bit on the same build.
  virtual void Reset(Rng& rng, GoalMode mode, ResetResult* out) = 0;

  // Advances one control step. Throws brhpo::Error if the action has the wrong size or a
  // non-finite entry; clips it to action_space() otherwise. Never returns non-finite numbers:
  // bad physics sets physics_failed and terminated instead.
  virtual void Step(const Eigen::Ref<const Eigen::VectorXf>& action, StepResult* out) = 0;

  // Where an achieved goal psi(s) can lie: mazes the bounding box of the cells that are not
  // walls (x, y; z from the ground to the top of the walls for 3-D goals), arms unbounded
  // (+-infinity). The agent clips absolute subgoals to it when `clip_subgoals` is on.
  virtual BoxSpace goal_bounds() const {
    BoxSpace b;
    b.low = Eigen::VectorXf::Constant(goal_dim(), -std::numeric_limits<float>::infinity());
    b.high = Eigen::VectorXf::Constant(goal_dim(), std::numeric_limits<float>::infinity());
    return b;
  }
  // A ball that holds every psi(s) the robot can reach, for goals the box above does not
  // bound (arms: centred on the first moving joint's pivot, radius the summed lengths of the
  // chain from it to the tip); radius +infinity when the task declares none (mazes). The agent
  // projects absolute subgoals onto it when `clip_subgoals` is on.
  struct GoalBall {
    Eigen::VectorXf center;  // (goal_dim)
    float radius = std::numeric_limits<float>::infinity();
  };
  virtual GoalBall goal_reach() const {
    GoalBall b;
    b.center = Eigen::VectorXf::Zero(goal_dim());
    return b;
  }
  // Whether a goal point (goal_dim) lies in free space: mazes not in a wall or chasm cell and
  // inside the grid; arms inside goal_reach(); everywhere for other tasks. For diagnostics (not a
  // hot path).
  virtual bool IsFreeGoal(const Eigen::Ref<const Eigen::VectorXf>& goal) const {
    (void)goal;
    return true;
  }
  // The evaluation goals when GoalMode::kEval draws from a fixed list (a world's eval_goals:
  // AntBigMaze's near and far goal, Reacher3D's ten targets), in the list's order; empty when the
  // environment does not declare one. Evaluate breaks success down by them.
  virtual std::vector<Eigen::VectorXf> eval_goal_points() const { return {}; }

  // For each entry of psi(s), the observation entry that holds the same number, or -1 where
  // the observation does not hold it. Mazes: the robot's x and y (and z for 3-D goals) are
  // observation entries 0, 1 (and 2); arms: -1 (psi(s) is the tip, a function of the joint
  // angles). Empty: not declared. What `low_egocentric` hides from the low level.
  virtual std::vector<int> achieved_in_observation() const { return {}; }

  // The task reward the environment would give for an achieved goal against the desired goal.
  virtual float TaskReward(const Eigen::Ref<const Eigen::VectorXf>& achieved,
                           const Eigen::Ref<const Eigen::VectorXf>& desired) const = 0;

  // A snapshot of every visual for rendering (shapes and world poses, plain data).
  // Whether StepResult::fallen means anything here (a maze world with `fall_height`, e.g.
  // HumanoidMaze); false: it is always false.
  virtual bool counts_falls() const { return false; }
  virtual Scene Snapshot() const = 0;

  // Saving the running episode and coming back to it: after RestoreEpisode(s) the same actions
  // give the same steps, bit for bit, as after the SaveEpisode that wrote s. A state is valid
  // for the environment that saved it; RestoreEpisode throws brhpo::Error for one of another
  // size. By default an environment cannot (can_save_episode() false; both throw).
  virtual bool can_save_episode() const { return false; }
  virtual void SaveEpisode(EpisodeState* out) const {
    (void)out;
    throw Error(name() + ": this environment cannot save its episode state");
  }
  virtual void RestoreEpisode(const EpisodeState& state) {
    (void)state;
    throw Error(name() + ": this environment cannot restore an episode state");
  }
};

}  // namespace brhpo

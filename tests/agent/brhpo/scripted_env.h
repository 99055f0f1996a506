// A goal environment for the agent's tests whose psi(s) follows a scripted path whatever the
// action, so that every number an evaluation or a probe measures is known in advance.
// psi(s_t) = path(t), t = 0..steps (the observation is psi(s) too); the task goal is (1, 0),
// success within 0.3, dense reward -||psi(s) - goal||, action and subgoal box [-1, 1]^2.
// Optionally a rule for which goals lie in free space, and whether the episode can be saved
// (its whole state is t). With `fail_at` > 0 every other episode (the first, third, ...) ends
// at step fail_at as the tasks end bad physics: physics_failed and terminated, the last
// observation repeated. With `eval_goals` set, evaluation episodes ask for them in turn instead
// of (1, 0), and eval_goal_points() lists them.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "agent/brhpo/brhpo_config.h"
#include "common/error.h"
#include "sim/env.h"

namespace brhpo::testing {

class ScriptedPathEnv final : public GoalEnv {
 public:
  using Path = std::function<Eigen::Vector2f(int t)>;
  using FreeRule = std::function<bool(const Eigen::Ref<const Eigen::VectorXf>&)>;

  ScriptedPathEnv(int steps, Path path, bool savable = true, FreeRule free = nullptr)
      : steps_(steps), path_(std::move(path)), savable_(savable), free_(std::move(free)) {
    box_.low = Eigen::VectorXf::Constant(2, -1.0f);
    box_.high = Eigen::VectorXf::Constant(2, 1.0f);
  }
  std::string name() const override { return "Scripted"; }
  int observation_dim() const override { return 2; }
  int action_dim() const override { return 2; }
  int goal_dim() const override { return 2; }
  const BoxSpace& action_space() const override { return box_; }
  const BoxSpace& subgoal_space() const override { return box_; }
  int max_episode_steps() const override { return steps_; }
  float success_radius() const override { return 0.3f; }
  double control_period() const override { return 0.1; }
  int fail_at = 0;
  std::vector<Eigen::VectorXf> eval_goals;

  std::vector<Eigen::VectorXf> eval_goal_points() const override { return eval_goals; }
  void Reset(Rng&, GoalMode mode, ResetResult* out) override {
    t_ = 0;
    ++episode_;
    goal_ = Eigen::Vector2f(1.0f, 0.0f);
    if (mode == GoalMode::kEval && !eval_goals.empty()) {
      goal_ = eval_goals[static_cast<size_t>(eval_n_++) % eval_goals.size()];
    }
    out->observation = path_(t_);
    out->achieved_goal = path_(t_);
    out->desired_goal = goal_;
  }
  void Step(const Eigen::Ref<const Eigen::VectorXf>& action, StepResult* out) override {
    if (action.size() != 2 || !action.allFinite()) throw Error("Scripted: bad action");
    ++t_;
    const bool failed = fail_at > 0 && episode_ % 2 == 1 && t_ >= fail_at;
    const Eigen::Vector2f p = path_(failed ? t_ - 1 : t_);
    out->observation = p;
    out->achieved_goal = p;
    out->distance = (p - goal_).norm();
    out->reward = -out->distance;
    out->success = !failed && out->distance <= 0.3f;
    out->terminated = failed;
    out->truncated = !failed && t_ >= steps_;
    out->physics_failed = failed;
  }
  float TaskReward(const Eigen::Ref<const Eigen::VectorXf>& a,
                   const Eigen::Ref<const Eigen::VectorXf>& d) const override {
    return -(a - d).norm();
  }
  Scene Snapshot() const override { return Scene{}; }
  bool IsFreeGoal(const Eigen::Ref<const Eigen::VectorXf>& g) const override {
    return !free_ || free_(g);
  }
  bool can_save_episode() const override { return savable_; }
  void SaveEpisode(EpisodeState* out) const override {
    out->numbers = Eigen::VectorXd::Constant(1, t_);
  }
  void RestoreEpisode(const EpisodeState& s) override { t_ = static_cast<int>(s.numbers[0]); }

 private:
  Eigen::Vector2f goal_ = Eigen::Vector2f(1.0f, 0.0f);
  int eval_n_ = 0;
  int steps_;
  Path path_;
  bool savable_;
  FreeRule free_;
  int t_ = 0;
  int episode_ = 0;
  BoxSpace box_;
};

// A small agent for these environments: subtasks of 4 steps, replays of 100, 8-wide networks.
inline BrhpoConfig ScriptedAgentConfig(Algo algo) {
  BrhpoConfig c;
  c.algo = algo;
  c.k = 4;
  c.batch_size = 4;
  c.low_replay = 100;
  c.high_replay = 100;
  c.hidden_width = 8;
  c.threads = 1;
  return c;
}

}  // namespace brhpo::testing

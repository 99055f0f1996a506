// A tiny analytic goal environment for the agent's tests: a point in the box [-3, 3]^2 whose
// action (in [-1, 1]^2) sets its velocity; x' = clip(x + 0.3 a). Observation (x, y, vx, vy),
// psi(s) = (x, y), task reward -||psi(s) - goal||, success within 0.3, subgoal box [-1, 1]^2.
// Training goals are uniform in [-2, 2]^2, the evaluation goal is (1.5, 1.5); the start is the
// origin plus U(-0.1, 0.1) noise. `terminate_at` > 0 makes step number terminate_at a real
// termination (to test bootstrapping). set_fall_below(y) makes it count falls: a step with
// the point below y is fallen.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "common/error.h"
#include "sim/env.h"

namespace brhpo::testing {

class PointEnv final : public GoalEnv {
 public:
  explicit PointEnv(int max_steps = 50, int terminate_at = 0)
      : max_steps_(max_steps), terminate_at_(terminate_at) {
    action_.low = Eigen::VectorXf::Constant(2, -1.0f);
    action_.high = Eigen::VectorXf::Constant(2, 1.0f);
    subgoal_ = action_;
    pos_.setZero(2);
    vel_.setZero(2);
    goal_.setZero(2);
  }

  std::string name() const override { return "PointTest"; }
  int observation_dim() const override { return 4; }
  int action_dim() const override { return 2; }
  int goal_dim() const override { return 2; }
  const BoxSpace& action_space() const override { return action_; }
  const BoxSpace& subgoal_space() const override { return subgoal_; }
  int max_episode_steps() const override { return max_steps_; }
  float success_radius() const override { return 0.3f; }
  double control_period() const override { return 0.1; }
  bool counts_falls() const override { return std::isfinite(fall_below_); }
  void set_fall_below(float y) { fall_below_ = y; }
  void set_subgoal_space(BoxSpace box) { subgoal_ = std::move(box); }

  void Reset(Rng& rng, GoalMode mode, ResetResult* out) override {
    for (int i = 0; i < 2; ++i) pos_[i] = static_cast<float>(rng.Uniform(-0.1, 0.1));
    vel_.setZero();
    if (mode == GoalMode::kTrain) {
      for (int i = 0; i < 2; ++i) goal_[i] = static_cast<float>(rng.Uniform(-2.0, 2.0));
    } else {
      goal_ << 1.5f, 1.5f;
    }
    t_ = 0;
    out->observation.resize(4);
    out->observation << pos_, vel_;
    out->achieved_goal = pos_;
    out->desired_goal = goal_;
  }

  void Step(const Eigen::Ref<const Eigen::VectorXf>& action, StepResult* out) override {
    if (action.size() != 2 || !action.allFinite()) throw Error("PointEnv: bad action");
    const Eigen::Vector2f a = action.cwiseMax(-1.0f).cwiseMin(1.0f);
    const Eigen::Vector2f before = pos_;
    pos_ = (pos_ + 0.3f * a).cwiseMax(-3.0f).cwiseMin(3.0f);
    vel_ = pos_ - before;
    ++t_;
    out->observation.resize(4);
    out->observation << pos_, vel_;
    out->achieved_goal = pos_;
    out->distance = (pos_ - goal_).norm();
    out->reward = -out->distance;
    out->success = out->distance <= 0.3f;
    out->terminated = terminate_at_ > 0 && t_ == terminate_at_;
    out->truncated = !out->terminated && t_ >= max_steps_;
    out->physics_failed = false;
    out->fallen = counts_falls() && pos_.y() < fall_below_;
  }

  float TaskReward(const Eigen::Ref<const Eigen::VectorXf>& achieved,
                   const Eigen::Ref<const Eigen::VectorXf>& desired) const override {
    return -(achieved - desired).norm();
  }

  Scene Snapshot() const override { return Scene{}; }

  // The position, velocity, goal and step count (for the low-level probe's branches).
  bool can_save_episode() const override { return true; }
  void SaveEpisode(EpisodeState* out) const override {
    out->numbers.resize(7);
    out->numbers << pos_.cast<double>(), vel_.cast<double>(), goal_.cast<double>(), t_;
  }
  void RestoreEpisode(const EpisodeState& state) override {
    if (state.numbers.size() != 7) throw Error("PointEnv: an episode state of another size");
    pos_ = state.numbers.segment<2>(0).cast<float>();
    vel_ = state.numbers.segment<2>(2).cast<float>();
    goal_ = state.numbers.segment<2>(4).cast<float>();
    t_ = static_cast<int>(state.numbers[6]);
  }

 private:
  int max_steps_, terminate_at_;
  BoxSpace action_, subgoal_;
  Eigen::VectorXf pos_, vel_, goal_;  // (2) each
  int t_ = 0;
  float fall_below_ = std::nanf("");
};

}  // namespace brhpo::testing

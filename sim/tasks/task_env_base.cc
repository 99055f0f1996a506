#include "sim/tasks/task_env_base.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>

#include "common/error.h"
#include "worlds/loader/world_geometry.h"

namespace brhpo::tasks {

namespace {

bool AllFinite(const Eigen::VectorXf& v) { return v.allFinite(); }

}  // namespace

TaskEnvBase::TaskEnvBase(WorldSpec spec, const EnvOptions& options)
    : spec_(std::move(spec)), noise_sigma_(spec_.noise_sigma), record_poses_(options.record_poses) {
  if (options.noise_sigma.has_value()) {
    const double sigma = *options.noise_sigma;
    if (!std::isfinite(sigma) || sigma < 0.0) {
      throw Error(Location{"", 0, 0, "noise_sigma"},
                  "must be a finite number >= 0, got " + std::to_string(sigma));
    }
    noise_sigma_ = sigma;
  }
  if (options.eval_start.has_value()) {
    const Eigen::Vector2d& p = *options.eval_start;
    char at[64];
    std::snprintf(at, sizeof at, "(%g, %g)", p.x(), p.y());
    const Location where{"", 0, 0, "eval start"};
    if (spec_.kind != WorldKind::kMaze) {
      throw Error(where, "only for maze worlds (" + spec_.name + " is an arm world)");
    }
    if (!p.allFinite()) throw Error(where, std::string("must be finite, got ") + at);
    const std::optional<CellIndex> cell = CellAt(spec_, p.x(), p.y());
    if (!cell || !IsFloorCell(spec_.grid.At(cell->row, cell->col))) {
      throw Error(where, std::string(at) + " is not on the floor of " + spec_.name + " (" +
                             DescribePlace(spec_, p.x(), p.y()) +
                             "); give a point in a free, start or goal cell");
    }
    eval_start_ = p;
  }
}

void TaskEnvBase::Init(BoxSpace action_space, int observation_dim) {
  action_space_ = std::move(action_space);
  observation_dim_ = observation_dim;
  subgoal_space_.low = spec_.subgoal_low.cast<float>();
  subgoal_space_.high = spec_.subgoal_high.cast<float>();
  const int gd = spec_.goal_dim;
  goal_ = Eigen::VectorXf::Zero(gd);
  action_ = Eigen::VectorXf::Zero(action_space_.dim());
  observation_ = Eigen::VectorXf::Zero(observation_dim);
  new_observation_ = Eigen::VectorXf::Zero(observation_dim);
  achieved_ = Eigen::VectorXf::Zero(gd);
  new_achieved_ = Eigen::VectorXf::Zero(gd);
  const Scene scene = Snapshot();
  visual_names_.clear();
  for (const SceneVisual& v : scene.visuals) visual_names_.push_back(v.name);
  if (record_poses_) visual_poses_ = Eigen::VectorXf::Zero(7 * scene.visuals.size());
}

BoxSpace TaskEnvBase::goal_bounds() const {
  BoxSpace b = GoalEnv::goal_bounds();
  if (spec_.kind != WorldKind::kMaze) return b;
  const MazeGrid& grid = spec_.grid;
  const double h = spec_.cell_size / 2.0;
  bool any = false;
  Eigen::Vector2d lo(0, 0), hi(0, 0);
  for (int i = 0; i < grid.rows * grid.cols; ++i) {
    if (grid.kinds[static_cast<size_t>(i)] == CellKind::kWall) continue;
    const Eigen::Vector2d c = CellCenter(spec_, {i / grid.cols, i % grid.cols});
    if (!any) lo = hi = c;
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
    any = true;
  }
  if (!any) return b;
  for (int a = 0; a < 2 && a < spec_.goal_dim; ++a) {
    b.low[a] = static_cast<float>(lo[a] - h);
    b.high[a] = static_cast<float>(hi[a] + h);
  }
  if (spec_.goal_dim == 3) {
    b.low[2] = 0.0f;
    b.high[2] = static_cast<float>(spec_.elevation + spec_.wall_height);
  }
  return b;
}

bool TaskEnvBase::IsFreeGoal(const Eigen::Ref<const Eigen::VectorXf>& goal) const {
  if (spec_.kind != WorldKind::kMaze || goal.size() < 2) return true;
  return IsFree(spec_, goal[0], goal[1]);
}

float TaskEnvBase::TaskDistance(const Eigen::VectorXf& achieved,
                                const Eigen::VectorXf& goal) const {
  return (achieved - goal).norm();
}

float TaskEnvBase::TaskReward(const Eigen::Ref<const Eigen::VectorXf>& achieved,
                              const Eigen::Ref<const Eigen::VectorXf>& desired) const {
  if (achieved.size() != spec_.goal_dim || desired.size() != spec_.goal_dim) {
    throw Error(name() + ": TaskReward needs goals of size " + std::to_string(spec_.goal_dim) +
                ", got " + std::to_string(achieved.size()) + " and " +
                std::to_string(desired.size()));
  }
  const float d = (achieved - desired).norm();
  if (spec_.reward == RewardKind::kDense) return -d;
  return d <= success_radius() ? 0.0f : -1.0f;
}

std::vector<Eigen::VectorXf> TaskEnvBase::eval_goal_points() const {
  std::vector<Eigen::VectorXf> points;
  points.reserve(spec_.eval_goals.points.size());
  for (const Eigen::VectorXd& p : spec_.eval_goals.points) points.push_back(p.cast<float>());
  return points;
}

void TaskEnvBase::Reset(Rng& rng, GoalMode mode, ResetResult* out) {
  // The goal first, then the training start (no draw unless the world's train_starts asks for
  // one), then the physics' start noise, then the per-step noise stream.
  Eigen::VectorXd goal;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  if (mode == GoalMode::kTrain) {
    goal = SampleTrainingGoal(spec_, rng);
    start = SampleTrainingStart(spec_, rng);
  } else {
    goal = spec_.eval_goals.pick == EvalPick::kCycle ? EvalGoal(spec_, eval_episode_++)
                                                     : EvalGoal(spec_, rng);
    start = eval_start_;
  }
  goal_ = goal.cast<float>();
  ResetPhysics(rng, goal_, start);
  noise_rng_ = Rng(rng.Split());
  steps_ = 0;
  running_ = true;

  Observe(&observation_, &achieved_);
  if (!AllFinite(observation_) || !AllFinite(achieved_)) {
    throw Error(name() + ": the physics produced a non-finite state at reset");
  }
  out->observation = observation_;
  out->achieved_goal = achieved_;
  out->desired_goal = goal_;
  if (record_poses_) WriteVisualPoses(&visual_poses_);
}

void TaskEnvBase::Step(const Eigen::Ref<const Eigen::VectorXf>& action, StepResult* out) {
  // Refuse what is not an action; clip what is.
  if (action.size() != action_space_.dim()) {
    throw Error(name() + ": action has " + std::to_string(action.size()) + " entries, expected " +
                std::to_string(action_space_.dim()));
  }
  for (int i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i])) {
      throw Error(name() + ": action[" + std::to_string(i) + "] is not finite (" +
                  std::to_string(action[i]) + "); refusing to step the physics");
    }
  }
  if (!running_) {
    throw Error(name() +
                ": Step called without a running episode (call Reset first; an episode ends "
                "when terminated or truncated is set)");
  }
  action_ = action.cwiseMax(action_space_.low).cwiseMin(action_space_.high);

  // Physics, then the noise of the stochastic variant.
  bool ok = AdvancePhysics(action_);
  if (ok && noise_sigma_ > 0.0) {
    Eigen::Vector3d n;
    for (int i = 0; i < 3; ++i) n[i] = noise_rng_.Normal(0.0, noise_sigma_);
    if (spec_.kind == WorldKind::kMaze) n[2] = 0.0;
    ApplyNoise(n);
  }
  ++steps_;
  if (ok) {
    Observe(&new_observation_, &new_achieved_);
    ok = AllFinite(new_observation_) && AllFinite(new_achieved_);
  }
  if (ok) {
    observation_ = new_observation_;
    achieved_ = new_achieved_;
  }
  FillResult(out, !ok);
  if (record_poses_ && ok) WriteVisualPoses(&visual_poses_);
}

// SaveEpisode's layout: running, steps, the evaluation-goal index, goal, action,
// observation, psi(s), then the task's numbers.
int TaskEnvBase::EpisodeHeaderSize() const {
  return 3 + 2 * goal_dim() + action_dim() + observation_dim_;
}

void TaskEnvBase::SaveEpisode(EpisodeState* out) const {
  const int g = goal_dim(), a = action_dim(), o = observation_dim_;
  Eigen::VectorXd& n = out->numbers;
  n.resize(EpisodeHeaderSize() + TaskStateSize());
  n[0] = running_ ? 1.0 : 0.0;
  n[1] = steps_;
  n[2] = eval_episode_;
  int at = 3;
  n.segment(at, g) = goal_.cast<double>();
  at += g;
  n.segment(at, a) = action_.cast<double>();
  at += a;
  n.segment(at, o) = observation_.cast<double>();
  at += o;
  n.segment(at, g) = achieved_.cast<double>();
  WriteTaskState(n.tail(TaskStateSize()));
  out->noise = noise_rng_;
}

void TaskEnvBase::RestoreEpisode(const EpisodeState& state) {
  const int g = goal_dim(), a = action_dim(), o = observation_dim_;
  const Eigen::VectorXd& n = state.numbers;
  const int expected = EpisodeHeaderSize() + TaskStateSize();
  if (n.size() != expected) {
    throw Error(name() + ": an episode state of " + std::to_string(n.size()) +
                " numbers, expected " + std::to_string(expected) +
                " (it was saved by another environment)");
  }
  if (!n.allFinite()) throw Error(name() + ": an episode state with non-finite numbers");
  ReadTaskState(n.tail(TaskStateSize()));  // first: it validates the physics' part
  int at = 3;
  running_ = n[0] != 0.0;
  steps_ = static_cast<int>(n[1]);
  eval_episode_ = static_cast<int>(n[2]);
  goal_ = n.segment(at, g).cast<float>();
  at += g;
  action_ = n.segment(at, a).cast<float>();
  at += a;
  observation_ = n.segment(at, o).cast<float>();
  at += o;
  achieved_ = n.segment(at, g).cast<float>();
  noise_rng_ = state.noise;
  if (record_poses_) WriteVisualPoses(&visual_poses_);
}

void TaskEnvBase::FillResult(StepResult* out, bool physics_failed) {
  // On failure the last good observation is returned, so nothing non-finite leaves the env.
  out->observation = observation_;
  out->achieved_goal = achieved_;
  out->distance = TaskDistance(achieved_, goal_);
  out->success = out->distance <= success_radius();
  if (spec_.reward == RewardKind::kDense) {
    out->reward = -out->distance;
  } else {
    out->reward = out->success ? 0.0f : -1.0f;
  }
  out->physics_failed = physics_failed;
  out->fallen = counts_falls() && Fallen();
  out->terminated = physics_failed;
  out->truncated = !physics_failed && steps_ >= spec_.episode_steps;
  if (out->terminated || out->truncated) running_ = false;
}

}  // namespace brhpo::tasks

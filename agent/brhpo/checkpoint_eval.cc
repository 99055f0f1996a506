#include "agent/brhpo/checkpoint_eval.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "agent/brhpo/trainer.h"
#include "agent/sac/checkpoint.h"
#include "common/error.h"
#include "common/progress.h"

namespace brhpo {

EvalResult EvaluateCheckpoint(const std::string& path, const BrhpoConfig& config, GoalEnv& env,
                              const CheckpointEvalOptions& options) {
  const TrainedPolicy policy = LoadTrainedPolicy(Checkpoint::Load(path), config, EnvSpec::Of(env));
  Rng rng = EvalRng(config.seed);
  Rng explore(config.seed + 1);  // stochastic only
  std::optional<ProgressCounter> progress;
  if (options.show_progress) progress.emplace("evaluate", "step");
  const int total = options.episodes * env.max_episode_steps();
  int steps = 0;
  std::vector<std::vector<std::vector<float>>> poses;  // per recorded episode, per point
  EvalStepCallback callback;
  if (options.visual_poses != nullptr || progress) {
    callback = [&](const GoalEnv&, const EvalStepInfo& info) {
      if (options.visual_poses != nullptr && info.episode < options.record) {
        if (info.step == 0) poses.emplace_back();
        const Eigen::VectorXf& p = *options.visual_poses;
        poses.back().emplace_back(p.data(), p.data() + p.size());
      }
      if (progress && info.step > 0) (*progress)(std::min(++steps, total), total);
    };
  }
  EvalResult result = Evaluate(env, *policy.agent, options.episodes, options.record, rng,
                               policy.env_steps, callback, options.stochastic ? &explore : nullptr);
  if (progress) progress->Finish();
  if (options.visual_poses == nullptr) return result;
  for (size_t e = 0; e < result.trajectories.size(); ++e) {
    Trajectory& t = result.trajectories[e];
    std::vector<std::vector<float>>& p = poses.at(e);
    if (p.size() != t.achieved.size()) {
      throw Error(Location{path, 0, 0, ""}, "evaluation recorded " + std::to_string(p.size()) +
                                                " poses for " + std::to_string(t.achieved.size()) +
                                                " trajectory points");
    }
    t.visual_names = options.visual_names;
    t.poses = std::move(p);
  }
  return result;
}

std::string EvalJson(const EvalResult& result, const std::string& path, bool stochastic,
                     const std::optional<Eigen::Vector2d>& start) {
  nlohmann::json j;
  j["checkpoint"] = path;
  j["step"] = result.train_step;
  j["episodes"] = result.metrics.episodes;
  j["success_final"] = result.metrics.success_final;
  j["success"] = result.metrics.success;
  j["final_distance"] = result.metrics.final_distance;
  j["return"] = result.metrics.episode_return;
  j["reachability"] = result.metrics.reachability;
  j["r_to_success"] = result.metrics.r_to_success;
  j["physics_failed"] = result.metrics.physics_failed;
  j["fell"] = result.metrics.fell;  // NaN (null) where the world does not count falls
  j["upright"] = result.metrics.upright;
  j["stochastic"] = stochastic;
  j["start"] = nullptr;
  if (start) j["start"] = std::vector<double>{start->x(), start->y()};
  // Per listed evaluation goal (two or more: AntBigMaze's two), else null.
  nlohmann::json by_goal = nullptr;
  for (const GoalOutcome& o : result.metrics.by_goal) {
    nlohmann::json g;
    g["goal"] = std::vector<float>(o.goal.data(), o.goal.data() + o.goal.size());
    g["episodes"] = o.episodes;
    g["success_final"] = o.success_final;  // NaN (null) for a goal no episode asked for
    g["success"] = o.success;
    g["final_distance"] = o.final_distance;
    by_goal.push_back(g);
  }
  j["by_goal"] = by_goal;
  return j.dump();
}

}  // namespace brhpo

#include "agent/brhpo/evaluate.h"

#include <cmath>
#include <cstdio>

#include "agent/brhpo/subtask_stats.h"

namespace brhpo {

EvalResult Evaluate(GoalEnv& env, BrhpoAgent& agent, int episodes, int record, Rng& rng,
                    int64_t train_step, const EvalStepCallback& callback, Rng* explore_rng) {
  EvalResult out;
  out.train_step = train_step;
  ResetResult reset;
  StepResult step;
  double success = 0, success_final = 0, final_distance = 0, total_return = 0, falls = 0;
  int64_t down_steps = 0, all_steps = 0;
  double physics_failures = 0;
  double r_to_success_sum = 0;  // over the subtasks begun before their episode's first success
  int r_to_success_n = 0;
  // Every subtask of every episode (at most ceil(T / k) + 1 an episode).
  SubtaskStats stats(episodes * (env.max_episode_steps() / agent.config().k + 2));
  Rng unused_noise(0);  // deterministic acting draws nothing; Act still takes an Rng
  Rng& act_rng = explore_rng != nullptr ? *explore_rng : unused_noise;
  const ActMode mode = explore_rng != nullptr ? ActMode::kExplore : ActMode::kDeterministic;

  const std::vector<Eigen::VectorXf> points = env.eval_goal_points();
  std::vector<GoalOutcome>& by_goal = out.metrics.by_goal;
  if (points.size() >= 2) {
    for (const Eigen::VectorXf& p : points) by_goal.push_back(GoalOutcome{p, 0, 0, 0, 0});
  }

  for (int e = 0; e < episodes; ++e) {
    env.Reset(rng, GoalMode::kEval, &reset);
    GoalOutcome* outcome = nullptr;  // the listed goal this episode asks for
    for (GoalOutcome& o : by_goal) {
      if (o.goal.size() != reset.desired_goal.size()) continue;
      if (outcome == nullptr || (o.goal - reset.desired_goal).squaredNorm() <
                                    (outcome->goal - reset.desired_goal).squaredNorm()) {
        outcome = &o;
      }
    }
    agent.BeginEpisode(reset);
    if (callback) {
      EvalStepInfo info;
      info.episode = e;
      info.reset = &reset;
      callback(env, info);
    }
    const bool recording = e < record;
    Trajectory traj;
    if (recording) {
      traj.task = env.name();
      traj.algo = AlgoName(agent.config().algo);
      traj.train_step = train_step;
      traj.episode = e;
      traj.goal_dim = env.goal_dim();
      traj.desired_goal = reset.desired_goal;
      traj.achieved.push_back(reset.achieved_goal);
    }
    bool any_success = false;
    int down = 0;  // steps with the robot down
    float ret = 0.0f;
    int t = 0;
    int subtask_start = 0;
    bool subtask_before_success = true;  // the subtask in progress began before any success
    bool over = false;
    while (!over) {
      const Eigen::VectorXf& action =
          agent.Act(reset.observation, reset.achieved_goal, mode, act_rng);
      env.Step(action, &step);
      ++t;
      const Eigen::VectorXf subgoal = agent.subgoal();  // before Observe closes the subtask
      const bool ended = agent.Observe(step, /*learn=*/false);
      ret += step.reward;
      any_success = any_success || step.success;
      down += step.fallen ? 1 : 0;
      over = step.terminated || step.truncated || step.physics_failed;
      if (recording) traj.achieved.push_back(step.achieved_goal);
      if (ended) {
        stats.Add(agent.last_subtask(), env.IsFreeGoal(agent.last_subtask().subgoal));
        if (subtask_before_success) {
          r_to_success_sum += agent.last_subtask().reachability;
          ++r_to_success_n;
        }
        subtask_before_success = !any_success;
        if (recording) {
          SubtaskRecord rec;
          rec.start_step = subtask_start;
          rec.end_step = t;
          rec.subgoal = agent.last_subtask().subgoal;
          rec.reachability = agent.last_subtask().reachability;
          traj.subtasks.push_back(rec);
        }
        subtask_start = t;
      }
      if (callback) {
        EvalStepInfo info;
        info.episode = e;
        info.step = t;
        info.result = &step;
        info.subgoal = &subgoal;
        info.subtask_ended = ended;
        callback(env, info);
      }
      reset.observation = step.observation;
      reset.achieved_goal = step.achieved_goal;
    }
    success += any_success ? 1 : 0;
    falls += down > 0 ? 1 : 0;
    down_steps += down;
    all_steps += t;
    physics_failures += step.physics_failed ? 1 : 0;
    success_final += step.success ? 1 : 0;
    final_distance += step.distance;
    total_return += ret;
    if (outcome != nullptr) {  // sums here, divided below
      ++outcome->episodes;
      outcome->success_final += step.success ? 1.0f : 0.0f;
      outcome->success += any_success ? 1.0f : 0.0f;
      outcome->final_distance += step.distance;
    }
    if (recording) {
      traj.success = any_success;
      traj.success_final = step.success;
      traj.final_distance = step.distance;
      traj.episode_return = ret;
      out.trajectories.push_back(std::move(traj));
    }
  }
  const double n = episodes > 0 ? episodes : 1;
  out.metrics.episodes = episodes;
  out.metrics.success = static_cast<float>(success / n);
  out.metrics.success_final = static_cast<float>(success_final / n);
  out.metrics.final_distance = static_cast<float>(final_distance / n);
  out.metrics.episode_return = static_cast<float>(total_return / n);
  out.metrics.reachability = stats.MeanR();
  out.metrics.r_to_success =
      r_to_success_n > 0 ? static_cast<float>(r_to_success_sum / r_to_success_n) : std::nanf("");
  out.metrics.r_p50 = stats.RQuantile(0.5);
  out.metrics.r_p90 = stats.RQuantile(0.9);
  out.metrics.r_max = stats.RQuantile(1.0);
  out.metrics.saturation = stats.Saturation();
  out.metrics.subgoal_free = stats.FreeShare();
  out.metrics.fell = env.counts_falls() ? static_cast<float>(falls / n) : std::nanf("");
  out.metrics.upright = env.counts_falls() && all_steps > 0
                            ? static_cast<float>(1.0 - static_cast<double>(down_steps) / all_steps)
                            : std::nanf("");
  out.metrics.physics_failed = static_cast<float>(physics_failures / n);
  for (GoalOutcome& o : by_goal) {
    const float m = o.episodes > 0 ? static_cast<float>(o.episodes) : std::nanf("");
    o.success_final /= m;
    o.success /= m;
    o.final_distance /= m;
  }
  return out;
}

std::string FormatEvalLine(const std::string& label, const EvalResult& e) {
  const EvalMetrics& m = e.metrics;
  char line[512];
  std::snprintf(line, sizeof(line),
                "%s step %lld: success_final %.2f  (any step %.2f)  final_distance %.3f  return "
                "%.2f  reachability %.3f",
                label.c_str(), static_cast<long long>(e.train_step), m.success_final, m.success,
                m.final_distance, m.episode_return, m.reachability);
  std::string text = line;
  if (std::isfinite(m.r_to_success)) {
    std::snprintf(line, sizeof(line), "  (to success %.3f)", m.r_to_success);
    text += line;
  }
  std::snprintf(line, sizeof(line), "  (%d episodes)", m.episodes);
  text += line;
  if (std::isfinite(m.fell)) {
    std::snprintf(line, sizeof(line), "  fell %.2f  upright %.2f", m.fell, m.upright);
    text += line;
  }
  if (m.physics_failed > 0) {
    std::snprintf(line, sizeof(line), "  physics failed %.2f", m.physics_failed);
    text += line;
  }
  if (m.by_goal.size() >= 2 && m.by_goal.size() <= 4) {
    text += "  by goal:";
    for (size_t i = 0; i < m.by_goal.size(); ++i) {
      const GoalOutcome& o = m.by_goal[i];
      text += i == 0 ? " (" : ", (";
      for (int d = 0; d < o.goal.size(); ++d) {
        std::snprintf(line, sizeof(line), d == 0 ? "%g" : ", %g", o.goal[d]);
        text += line;
      }
      const int reached =
          o.episodes > 0 ? static_cast<int>(std::lround(o.success_final * o.episodes)) : 0;
      std::snprintf(line, sizeof(line), ") %d/%d", reached, o.episodes);
      text += line;
    }
  }
  return text;
}

}  // namespace brhpo

#include "agent/brhpo/low_probe.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "agent/brhpo/evaluate.h"
#include "common/error.h"

namespace brhpo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Sums of one row while the probe runs.
struct RowSums {
  int count = 0, skipped = 0;
  double asked = 0, toward = 0, share = 0, end_to_subgoal = 0;
  std::vector<double> r;

  void Add(const Eigen::VectorXf& start, const Eigen::VectorXf& end, const Eigen::VectorXf& g) {
    const double dist = (g - start).norm();
    if (!(dist > 0.0)) return;  // a subgoal at the start asks for nothing
    const Eigen::VectorXf u = (g - start) / static_cast<float>(dist);
    const double toward_g = (end - start).dot(u);
    const double left = (end - g).norm();
    ++count;
    asked += dist;
    toward += toward_g;
    share += toward_g / dist;
    end_to_subgoal += left;
    r.push_back(left / dist);
  }

  LowProbeRow Row(const std::string& region, bool own, double fixed) const {
    LowProbeRow row;
    row.region = region;
    row.own = own;
    row.count = count;
    row.skipped = skipped;
    const double n = count;
    row.asked = own ? (count > 0 ? asked / n : kNaN) : fixed;
    row.toward = count > 0 ? toward / n : kNaN;
    row.share = count > 0 ? share / n : kNaN;
    row.end_to_subgoal = count > 0 ? end_to_subgoal / n : kNaN;
    double sum = 0;
    for (double x : r) sum += x;
    row.reachability = count > 0 ? sum / n : kNaN;
    if (r.empty()) {
      row.reachability_p50 = kNaN;
    } else {
      std::vector<double> sorted = r;
      std::sort(sorted.begin(), sorted.end());
      const size_t m = sorted.size();
      row.reachability_p50 = m % 2 == 1 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
    }
    return row;
  }
};

}  // namespace

std::vector<double> DefaultProbeDistances(const BoxSpace& subgoal_space) {
  const float half = 0.5f * (subgoal_space.high - subgoal_space.low).maxCoeff();
  return {0.1 * half, 0.25 * half, 0.5 * half, 1.0 * half};
}

std::vector<Eigen::VectorXf> ProbeDirections(int goal_dim, int directions) {
  if (directions < 1) {
    throw Error("probe: directions must be at least 1, got " + std::to_string(directions));
  }
  std::vector<Eigen::VectorXf> out;
  if (goal_dim == 1) {
    out.push_back(Eigen::VectorXf::Constant(1, 1.0f));
    out.push_back(Eigen::VectorXf::Constant(1, -1.0f));
  } else if (goal_dim == 2) {
    for (int j = 0; j < directions; ++j) {
      const double a = 2.0 * M_PI * j / directions;
      out.push_back(
          Eigen::Vector2f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a))));
    }
  } else if (goal_dim == 3) {
    // A Fibonacci lattice: even heights, longitudes a golden angle apart.
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int j = 0; j < directions; ++j) {
      const double z = 1.0 - 2.0 * (j + 0.5) / directions;
      const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
      const double a = golden * j;
      out.push_back(Eigen::Vector3f(static_cast<float>(r * std::cos(a)),
                                    static_cast<float>(r * std::sin(a)), static_cast<float>(z)));
    }
  } else {
    throw Error("probe: goals of " + std::to_string(goal_dim) +
                " dimensions are not supported (1 to 3)");
  }
  return out;
}

LowProbeResult ProbeLowLevel(GoalEnv& env, BrhpoAgent& agent, const LowProbeOptions& options,
                             Rng& rng) {
  if (!agent.hierarchical()) throw Error("probe: the flat agent (sac) has no low level to probe");
  if (!env.can_save_episode()) {
    throw Error("probe: " + env.name() + " cannot save its episode state, which the probe needs");
  }
  if (options.episodes < 1) {
    throw Error("probe: episodes must be at least 1, got " + std::to_string(options.episodes));
  }
  if (options.distances.empty()) throw Error("probe: no distances to probe");
  for (double d : options.distances) {
    if (!(d > 0.0) || !std::isfinite(d)) {
      throw Error("probe: a distance must be a positive number, got " + std::to_string(d));
    }
  }
  const std::vector<Eigen::VectorXf> dirs = ProbeDirections(env.goal_dim(), options.directions);
  const int k = agent.config().k;
  const int nd = static_cast<int>(options.distances.size());
  // sums[region][0] = own subgoals, sums[region][1 + i] = distance i; regions: the episode's
  // first subtask (from rest at the start), the others on the way, those at the goal.
  std::vector<std::vector<RowSums>> sums(3, std::vector<RowSums>(1 + nd));

  LowProbeResult out;
  out.episodes = options.episodes;
  StepResult branch;
  EpisodeState saved;
  Eigen::VectorXf obs, achieved, g;
  int subtask_region = 0;  // of the open subtask
  // The evaluation calls this after every Reset and Step. Where a subtask ends it books the
  // high level's own subgoal; where one is about to start (no subtask open, the episode going
  // on) it branches off for every probe subgoal and restores the episode before it returns.
  const EvalStepCallback probe = [&](const GoalEnv&, const EvalStepInfo& info) {
    const StepResult* r = info.result;
    if (info.subtask_ended) {
      const SubtaskSummary& s = agent.last_subtask();
      sums[subtask_region][0].Add(s.start, s.end, s.subgoal);
      ++out.subtasks;
    }
    if (agent.subtask_open() ||
        (r != nullptr && (r->terminated || r->truncated || r->physics_failed))) {
      return;
    }
    const Eigen::VectorXf& start_obs = r != nullptr ? r->observation : info.reset->observation;
    const Eigen::VectorXf& start = r != nullptr ? r->achieved_goal : info.reset->achieved_goal;
    const bool at_goal = r != nullptr
                             ? r->success
                             : (start - info.reset->desired_goal).norm() <= env.success_radius();
    const int region = at_goal ? 2 : (info.step == 0 ? 0 : 1);
    subtask_region = region;
    const int steps = std::min(k, env.max_episode_steps() - info.step);
    env.SaveEpisode(&saved);
    for (int i = 0; i < nd; ++i) {
      RowSums& row = sums[region][1 + i];
      for (const Eigen::VectorXf& u : dirs) {
        g = start + static_cast<float>(options.distances[i]) * u;
        if (!env.IsFreeGoal(g)) {
          ++row.skipped;
          continue;
        }
        env.RestoreEpisode(saved);
        obs = start_obs;
        achieved = start;
        for (int j = 0; j < steps; ++j) {
          env.Step(agent.ActLow(obs, achieved, g), &branch);
          ++out.probe_steps;
          obs = branch.observation;
          achieved = branch.achieved_goal;
          if (branch.terminated || branch.truncated || branch.physics_failed) break;
        }
        row.Add(start, achieved, g);
      }
    }
    env.RestoreEpisode(saved);
  };
  const EvalResult eval = Evaluate(env, agent, options.episodes, 0, rng, 0, probe);
  out.success_final = eval.metrics.success_final;
  out.final_distance = eval.metrics.final_distance;
  out.reachability = eval.metrics.reachability;
  const char* names[3] = {"at the start", "on the way", "at the goal"};
  for (int region = 0; region < 3; ++region) {
    out.rows.push_back(sums[region][0].Row(names[region], true, 0.0));
    for (int i = 0; i < nd; ++i) {
      out.rows.push_back(sums[region][1 + i].Row(names[region], false, options.distances[i]));
    }
  }
  return out;
}

std::string FormatLowProbe(const LowProbeResult& r) {
  std::string text;
  char line[256];
  std::snprintf(line, sizeof(line), "%-12s %-18s %8s %8s %8s %8s %6s %8s %7s %7s\n", "start",
                "subgoal", "subtasks", "skipped", "asked", "toward", "share", "left", "R mean",
                "R p50");
  text += line;
  for (const LowProbeRow& row : r.rows) {
    char asked[32];
    if (row.own) {
      std::snprintf(asked, sizeof(asked), "its own");
    } else {
      std::snprintf(asked, sizeof(asked), "fixed at %.3g", row.asked);
    }
    char skipped[16];
    if (row.own) {
      std::snprintf(skipped, sizeof(skipped), "-");
    } else {
      std::snprintf(skipped, sizeof(skipped), "%d", row.skipped);
    }
    std::snprintf(line, sizeof(line), "%-12s %-18s %8d %8s %8.3f %8.3f %6.2f %8.3f %7.3f %7.3f\n",
                  row.region.c_str(), asked, row.count, skipped, row.asked, row.toward, row.share,
                  row.end_to_subgoal, row.reachability, row.reachability_p50);
    text += line;
  }
  std::snprintf(line, sizeof(line),
                "evaluation under it (unchanged by the probe): success_final %.2f  final_distance "
                "%.3f  reachability %.3f  (%d episodes, %d subtasks; %lld probe steps)\n",
                r.success_final, r.final_distance, r.reachability, r.episodes, r.subtasks,
                static_cast<long long>(r.probe_steps));
  text += line;
  return text;
}

}  // namespace brhpo

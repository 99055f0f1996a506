#include "agent/brhpo/goal_approach.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>

namespace brhpo {

namespace {

struct Sample {
  double start, step, subgoal, end, miss, toward, r;
  bool last;
};

}  // namespace

std::vector<GoalApproachRow> GoalApproach(const std::vector<Trajectory>& trajectories,
                                          double success_radius) {
  std::vector<Sample> samples;
  for (const Trajectory& t : trajectories) {
    const int d = t.goal_dim;
    if (t.desired_goal.size() != d || t.achieved.empty()) continue;
    const int last_point = static_cast<int>(t.achieved.size()) - 1;
    for (const SubtaskRecord& s : t.subtasks) {
      if (s.start_step < 0 || s.end_step > last_point || s.start_step > s.end_step) continue;
      const Eigen::VectorXf& p0 = t.achieved[s.start_step];
      const Eigen::VectorXf& p1 = t.achieved[s.end_step];
      if (p0.size() != d || p1.size() != d || s.subgoal.size() != d) continue;
      const double step = (s.subgoal - p0).norm();
      const double toward = step > 0 ? (p1 - p0).dot(s.subgoal - p0) / step : 0.0;
      samples.push_back(Sample{(p0 - t.desired_goal).norm(), step,
                               (s.subgoal - t.desired_goal).norm(), (p1 - t.desired_goal).norm(),
                               (p1 - s.subgoal).norm(), toward, s.reachability,
                               s.end_step == last_point});
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto row = [&](const std::string& name, const std::function<bool(const Sample&)>& in) {
    GoalApproachRow r;
    r.group = name;
    double sums[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (const Sample& s : samples) {
      if (!in(s)) continue;
      ++r.count;
      sums[0] += s.start;
      sums[1] += s.step;
      sums[2] += s.subgoal;
      sums[3] += s.end;
      sums[4] += s.miss;
      sums[5] += s.r;
      sums[6] += s.end <= success_radius ? 1.0 : 0.0;
      sums[7] += s.toward;
    }
    const double n = r.count > 0 ? r.count : nan;
    r.start_to_goal = sums[0] / n;
    r.subgoal_step = sums[1] / n;
    r.subgoal_to_goal = sums[2] / n;
    r.end_to_goal = sums[3] / n;
    r.end_to_subgoal = sums[4] / n;
    r.reachability = sums[5] / n;
    r.ended_in_ball = sums[6] / n;
    r.toward_subgoal = sums[7] / n;
    return r;
  };
  const double rad = success_radius;
  return {row("all", [](const Sample&) { return true; }),
          row("start in the goal ball", [rad](const Sample& s) { return s.start <= rad; }),
          row("start 1-2 radii out",
              [rad](const Sample& s) { return s.start > rad && s.start <= 2 * rad; }),
          row("start beyond 2 radii", [rad](const Sample& s) { return s.start > 2 * rad; }),
          row("last subtask", [](const Sample& s) { return s.last; })};
}

std::string FormatGoalApproach(const std::vector<GoalApproachRow>& rows) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-24s %6s %10s %10s %10s %10s %10s %10s %6s %8s\n", "subtasks",
                "n", "start-goal", "|subgoal|", "toward", "sub-goal", "end-goal", "end-sub", "R",
                "in ball");
  out += line;
  for (const GoalApproachRow& r : rows) {
    std::snprintf(
        line, sizeof line, "%-24s %6d %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f %6.2f %8.2f\n",
        r.group.c_str(), r.count, r.start_to_goal, r.subgoal_step, r.toward_subgoal,
        r.subgoal_to_goal, r.end_to_goal, r.end_to_subgoal, r.reachability, r.ended_in_ball);
    out += line;
  }
  return out;
}

std::vector<EpisodeEndRow> EpisodeEnds(
    const std::vector<Trajectory>& trajectories,
    const std::function<std::string(const Eigen::VectorXf& end)>& place) {
  struct Sums {
    EpisodeEndRow row;
    double distance = 0, height = 0;
    int heights = 0;
  };
  std::map<std::string, Sums> by_place;
  for (const Trajectory& t : trajectories) {
    if (t.achieved.empty()) continue;
    const Eigen::VectorXf& end = t.achieved.back();
    const std::string name = place(end);
    auto [it, fresh] = by_place.try_emplace(name);
    Sums& s = it->second;
    if (fresh) {
      s.row.place = name;
      s.row.first_step = s.row.last_step = t.train_step;
    }
    ++s.row.count;
    if (t.success_final) ++s.row.succeeded;
    s.distance += t.final_distance;
    if (end.size() >= 3) {
      s.height += end[2];
      ++s.heights;
    }
    s.row.first_step = std::min(s.row.first_step, t.train_step);
    s.row.last_step = std::max(s.row.last_step, t.train_step);
  }
  std::vector<EpisodeEndRow> rows;
  for (auto& [name, s] : by_place) {
    s.row.final_distance = s.distance / s.row.count;
    s.row.height = s.heights > 0 ? s.height / s.heights : std::numeric_limits<double>::quiet_NaN();
    rows.push_back(s.row);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const EpisodeEndRow& a, const EpisodeEndRow& b) {
    return a.count > b.count;
  });
  return rows;
}

std::string FormatEpisodeEnds(const std::vector<EpisodeEndRow>& rows) {
  std::string out;
  char line[320];
  std::snprintf(line, sizeof line, "%-36s %6s %13s %10s %6s  %s\n", "episodes ended in", "n",
                "success_final", "end-goal", "z", "recorded at steps");
  out += line;
  for (const EpisodeEndRow& r : rows) {
    char z[32] = "-";
    if (!std::isnan(r.height)) std::snprintf(z, sizeof z, "%.2f", r.height);
    std::snprintf(line, sizeof line, "%-36s %6d %13d %10.3f %6s  %lld-%lld\n", r.place.c_str(),
                  r.count, r.succeeded, r.final_distance, z, static_cast<long long>(r.first_step),
                  static_cast<long long>(r.last_step));
    out += line;
  }
  return out;
}

}  // namespace brhpo

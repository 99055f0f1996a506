#include "render/overlay.h"

#include <algorithm>
#include <cstdio>

#include "common/error.h"

namespace brhpo::render {
namespace {

int LastStep(const Trajectory& trajectory) {
  return static_cast<int>(trajectory.achieved.size()) - 1;
}

int ClampUpto(const Trajectory& trajectory, int upto) {
  const int last = LastStep(trajectory);
  return (upto < 0 || upto > last) ? last : upto;
}

}  // namespace

Eigen::Vector3f TimeColor(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  return Eigen::Vector3f(1.0f - t, 0.0f, t);
}

Eigen::Vector3f GoalToWorld(const Eigen::VectorXf& goal, float plane_z) {
  if (goal.size() == 2) return Eigen::Vector3f(goal(0), goal(1), plane_z);
  if (goal.size() == 3) return Eigen::Vector3f(goal(0), goal(1), goal(2));
  throw Error("render: cannot place a goal of size " + std::to_string(goal.size()) +
              " in the world (expected 2 or 3)");
}

Overlay TrajectoryOverlay(const Trajectory& trajectory, int upto, float plane_z) {
  if (trajectory.achieved.empty()) {
    throw Error("render: trajectory of '" + trajectory.task + "' episode " +
                std::to_string(trajectory.episode) + " has no steps");
  }
  const int last = LastStep(trajectory);
  upto = ClampUpto(trajectory, upto);
  const float denom = last > 0 ? static_cast<float>(last) : 1.0f;

  Overlay overlay;
  overlay.path.reserve(static_cast<size_t>(upto) + 1);
  overlay.path_colors.reserve(static_cast<size_t>(upto) + 1);
  for (int t = 0; t <= upto; ++t) {
    overlay.path.push_back(GoalToWorld(trajectory.achieved[static_cast<size_t>(t)], plane_z));
    overlay.path_colors.push_back(TimeColor(static_cast<float>(t) / denom));
  }
  for (size_t i = 0; i < trajectory.subtasks.size(); ++i) {
    const SubtaskRecord& s = trajectory.subtasks[i];
    if (s.start_step > upto) continue;
    if (s.subgoal.size() != trajectory.goal_dim) {
      throw Error("render: subtask " + std::to_string(i) + " has a subgoal of size " +
                  std::to_string(s.subgoal.size()) + ", expected goal_dim " +
                  std::to_string(trajectory.goal_dim));
    }
    Overlay::Marker marker;
    marker.position = GoalToWorld(s.subgoal, plane_z);
    marker.color = TimeColor(0.5f * static_cast<float>(s.start_step + s.end_step) / denom);
    overlay.subgoals.push_back(marker);
  }
  overlay.caption.push_back(TrajectoryCaption(trajectory, upto));
  return overlay;
}

std::string TrajectoryCaption(const Trajectory& trajectory, int upto) {
  upto = ClampUpto(trajectory, upto);
  double sum = 0.0;
  int count = 0;
  for (const SubtaskRecord& s : trajectory.subtasks) {
    if (s.end_step <= upto) {
      sum += s.reachability;
      ++count;
    }
  }
  char mean_r[32] = "-";
  if (count > 0) std::snprintf(mean_r, sizeof(mean_r), "%.2f", sum / count);
  char text[256];
  std::snprintf(text, sizeof(text), "%s  step %d/%d  success %s  mean R %s",
                trajectory.task.c_str(), upto, std::max(LastStep(trajectory), 0),
                trajectory.success ? "yes" : "no", mean_r);
  return text;
}

}  // namespace brhpo::render

// A scripted point-robot controller for the tests: breadth-first waypoints over the maze's
// cells (worlds' BfsPath) and a PD law on the ball's (x, y) (observation [x, y, vx, vy]).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sim/env.h"
#include "worlds/loader/world_geometry.h"

namespace brhpo::tasks_test {

// u = clip(kp (target - p) - kd v) in units of the action bound (full force kp^-1 m away).
inline Eigen::VectorXf PointAction(const GoalEnv& env, const Eigen::VectorXf& observation,
                                   const Eigen::Vector2f& target, float kp = 2.0f,
                                   float kd = 1.0f) {
  const BoxSpace& box = env.action_space();
  const Eigen::Vector2f p = observation.head<2>();
  const Eigen::Vector2f v = observation.segment<2>(2);
  const Eigen::Vector2f u = (kp * (target - p) - kd * v).cwiseMax(-1.0f).cwiseMin(1.0f);
  Eigen::VectorXf a(2);
  a[0] = u[0] * box.high[0];
  a[1] = u[1] * box.high[1];
  return a;
}

// Follows a polyline of waypoints, moving on when the ball is within `reach` of the current
// one; the last waypoint is held.
class WaypointFollower {
 public:
  WaypointFollower(std::vector<Eigen::Vector2d> waypoints, double reach)
      : waypoints_(std::move(waypoints)), reach_(reach) {}
  Eigen::Vector2f Target(const Eigen::VectorXf& observation) {
    const Eigen::Vector2d p = observation.head<2>().cast<double>();
    while (next_ + 1 < waypoints_.size() && (waypoints_[next_] - p).norm() < reach_) ++next_;
    return waypoints_[next_].cast<float>();
  }

 private:
  std::vector<Eigen::Vector2d> waypoints_;
  double reach_;
  size_t next_ = 0;
};

}  // namespace brhpo::tasks_test

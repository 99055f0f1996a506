// The worlds are solvable: a scripted controller (breadth-first waypoints + a PD law) takes
// the point robot to the evaluation goal in PointMaze and in a copy of AntMaze's layout at
// full scale (S = 8).
#include <gtest/gtest.h>

#include "sim/tasks/make_env.h"
#include "tests/sim/tasks/point_controller.h"
#include "tests/sim/tasks/task_test_util.h"
#include "worlds/loader/world_geometry.h"
#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

// Runs one evaluation episode under the scripted controller; returns the first success step
// (or -1) and the final distance.
std::pair<int, float> DriveToGoal(TaskEnv& env, uint64_t seed) {
  Rng rng(seed);
  ResetResult r;
  env.Reset(rng, GoalMode::kEval, &r);
  std::vector<Eigen::Vector2d> path = BfsPath(env.spec(), r.desired_goal.cast<double>());
  EXPECT_GE(path.size(), 2u);
  path.push_back(r.desired_goal.cast<double>());
  tasks_test::WaypointFollower follower(path, 0.25 * env.spec().cell_size);
  Eigen::VectorXf obs = r.observation;
  StepResult s;
  for (int t = 1; t <= env.max_episode_steps(); ++t) {
    env.Step(tasks_test::PointAction(env, obs, follower.Target(obs)), &s);
    obs = s.observation;
    EXPECT_FALSE(s.physics_failed);
    if (s.success) return {t, s.distance};
  }
  return {-1, s.distance};
}

TEST(ScriptedTest, PointReachesTheGoalInPointMaze) {
  auto env = MakeEnv("PointMaze");
  for (uint64_t seed : {1u, 2u, 3u}) {
    const auto [step, distance] = DriveToGoal(*env, seed);
    EXPECT_GT(step, 0) << "seed " << seed << ": final distance " << distance;
  }
}

TEST(ScriptedTest, PointReachesTheGoalInAntMazeLayoutAtFullScale) {
  // AntMaze as shipped, only the robot replaced by the point.
  std::string text = tasks_test::ReadShippedWorld("AntMaze");
  text = tasks_test::ReplaceKey(text, "robot", "robots/models/point/point.urdf");
  auto env = MakeEnv(LoadWorldFromString(text, "AntMaze_point.yaml"));
  ASSERT_DOUBLE_EQ(env->spec().cell_size, 8.0);
  const auto [step, distance] = DriveToGoal(*env, 7);
  EXPECT_GT(step, 0) << "final distance " << distance;
  // It had to go around the inner wall: 48 m of cell path, not 16 m straight.
  EXPECT_NEAR(PathLength(BfsPath(env->spec(), Eigen::Vector2d(0, 16))), 48.0, 1e-9);
}

}  // namespace
}  // namespace brhpo

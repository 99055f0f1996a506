// Movable blocks behave as the tasks need: AntPush's block slides when pushed, stops at
// walls and comes to rest when left; AntFall's block drops into the chasm when pushed over it and
// then bears the ant. The pushing is done by the point robot under a scripted controller in copies
// of the shipped worlds (only the robot replaced), the bearing by the shipped AntFall with its ant.
// Each runs at the worlds' 0.01 s physics substep and at 0.02 s (MuJoCo's ant timestep; issue 12
// asks whether the slower worlds can take it): the same tolerances hold at both, but for the drop
// (below).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/tasks/maze_env.h"
#include "tests/sim/tasks/point_controller.h"
#include "tests/sim/tasks/task_test_util.h"
#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

// The shipped world's text at the given physics substep (s).
std::string AtSubstep(const std::string& world, double substep) {
  std::string text = tasks_test::ReadShippedWorld(world);
  EXPECT_EQ(text.find("\nphysics_substep:"), std::string::npos) << world << " sets its own";
  return text + "physics_substep: " + std::to_string(substep) + "\n";
}

std::unique_ptr<TaskEnv> PointCopyOf(const std::string& world, double substep) {
  std::string text = AtSubstep(world, substep);
  text = tasks_test::ReplaceKey(text, "robot", "robots/models/point/point.urdf");
  text = tasks_test::ReplaceKey(text, "episode_steps", "600");
  return MakeEnv(LoadWorldFromString(text, world + "_point.yaml"));
}

class BlocksTest : public ::testing::TestWithParam<double> {};

// Drives the point along `waypoints` for `steps` control steps, calling watch() after each.
template <typename Watch>
void Drive(TaskEnv& env, const std::vector<Eigen::Vector2d>& waypoints, int steps, Watch watch) {
  Rng rng(1);
  ResetResult r;
  env.Reset(rng, GoalMode::kEval, &r);
  tasks_test::WaypointFollower follower(waypoints, 0.5);
  Eigen::VectorXf obs = r.observation;
  StepResult s;
  for (int t = 0; t < steps; ++t) {
    env.Step(tasks_test::PointAction(env, obs, follower.Target(obs)), &s);
    ASSERT_FALSE(s.physics_failed);
    obs = s.observation;
    watch();
  }
}

TEST_P(BlocksTest, AntPushBlockSlidesWhenPushedAndStopsAtTheWall) {
  auto made = PointCopyOf("AntPush", GetParam());
  auto* env = dynamic_cast<tasks::MazeEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  ASSERT_EQ(env->blocks().size(), 1u);
  const int block = env->blocks()[0];
  const Eigen::Vector3d start = env->physics().BlockPosition(block);
  EXPECT_NEAR(start.x(), 0.0, 1e-9);
  EXPECT_NEAR(start.y(), 8.0, 1e-9);
  // Around the block on the left, then push it +x into the right-hand cell, against the wall
  // at x = 12 (the block's half size is 4, so it must stop with its centre at x = 8).
  double max_x = -1e9;
  Drive(*env, {{0, 0}, {-8, 0}, {-8, 8}, {11, 8}}, 450,
        [&] { max_x = std::max(max_x, env->physics().BlockPosition(block).x()); });
  const Eigen::Vector3d end = env->physics().BlockPosition(block);
  EXPECT_NEAR(end.x(), 8.0, 0.25) << "the block did not slide to the wall";
  EXPECT_LE(max_x, 8.1) << "the block went into the wall";
  EXPECT_NEAR(end.y(), 8.0, 0.5);
  EXPECT_NEAR(end.z(), start.z(), 0.05);
  EXPECT_LT(env->physics().BlockVelocity(block).norm(), 0.05) << "it must be at rest";
}

// A block the robot stops pushing comes to rest near where it was left, and one shoved into a
// wall stays there. The joints carry the block's weight, so the floor's friction never acts on
// it; the world's joint damping (AntPush: 0.5 N s/m on 0.5 kg) is what stops it. Undamped
// (measured 2026-12-23), the block shoved at 2.2 m/s rebounds off the wall at 0.3 m/s and
// glides back across both cells to the left-hand wall, into the goal corridor's way again.
TEST_P(BlocksTest, AntPushBlockComesToRestWhenLeft) {
  for (const double release_x : {-1.5, 3.5}) {  // block centre about 2.5 (mid-cell), and 8
    SCOPED_TRACE("the point lets go at x = " + std::to_string(release_x));
    auto made = PointCopyOf("AntPush", GetParam());
    auto* env = dynamic_cast<tasks::MazeEnv*>(made.get());
    ASSERT_NE(env, nullptr);
    const int block = env->blocks()[0];
    Rng rng(1);
    ResetResult r;
    env->Reset(rng, GoalMode::kEval, &r);
    // Around the block on the left, shove it +x, then go back the way it came.
    tasks_test::WaypointFollower push({{0, 0}, {-8, 0}, {-8, 8}, {release_x + 1, 8}}, 0.5);
    tasks_test::WaypointFollower back({{-8, 8}, {-8, 0}}, 0.5);
    Eigen::VectorXf obs = r.observation;
    StepResult s;
    int released_at = -1;
    double left_x = 0.0, speed_at_release = 0.0;
    std::vector<double> xs;
    for (int t = 0; t < 500; ++t) {
      const bool pushing = released_at < 0;
      const Eigen::Vector2f target = pushing ? push.Target(obs) : back.Target(obs);
      env->Step(tasks_test::PointAction(*env, obs, target), &s);
      ASSERT_FALSE(s.physics_failed);
      obs = s.observation;
      const PhysicsWorld& p = env->physics();
      xs.push_back(p.BlockPosition(block).x());
      if (pushing && obs[1] > 7.0 && obs[0] > release_x) {
        released_at = t;
        left_x = p.BlockPosition(block).x();
        speed_at_release = p.BlockVelocity(block).norm();
      }
    }
    ASSERT_GE(released_at, 0) << "the point never reached the block";
    ASSERT_LT(released_at, 300);
    EXPECT_GT(speed_at_release, 1.0) << "a shove, not a nudge";
    const double end_x = xs.back();
    // Coasting: about v m / b = 1 s at the speed it was left with (plus the point's own
    // follow-through as it turns back); a rebound off the wall is lost within 0.5 m.
    EXPECT_LT(std::abs(end_x - left_x), 2.5) << "left at " << left_x << ", ended at " << end_x;
    EXPECT_LE(end_x, 8.1) << "the block went into the wall";
    if (release_x > 0) {
      EXPECT_GT(end_x, 7.5) << "shoved to the wall, it must stay near it";
    }
    EXPECT_LT(env->physics().BlockVelocity(block).norm(), 0.01) << "it must be at rest";
    const double x_100_later = xs[static_cast<size_t>(released_at + 100)];
    EXPECT_NEAR(end_x, x_100_later, 0.05) << "it kept drifting after it had stopped";
  }
}

// At the worlds' substep only: at 0.02 s the point snags on the seam between two of the
// platform's floor tiles (x = 4, on its way to the cell behind the block) and never reaches
// the block (measured 2026-12-22; bench/README.md, "Physics substep"), so the worlds keep
// 0.01 s.
TEST(BlocksAtWorldSubstep, AntFallBlockDropsIntoTheChasmWhenPushed) {
  auto made = PointCopyOf("AntFall", 0.01);
  auto* env = dynamic_cast<tasks::MazeEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  const int block = env->blocks()[0];
  const Eigen::Vector3d start = env->physics().BlockPosition(block);
  EXPECT_NEAR(start.x(), 8.0, 1e-9);
  EXPECT_NEAR(start.y(), 8.0, 1e-9);
  EXPECT_NEAR(start.z(), 6.0, 1e-9);  // on the platform (top at z = 4), 4 m tall
  // From the start to the cell behind the block, then push it +y over the chasm.
  Drive(*env, {{0, 0}, {8, 0}, {8, 15}}, 450, [] {});
  const Eigen::Vector3d end = env->physics().BlockPosition(block);
  Eigen::VectorXd pusher(env->physics().num_joints(env->robot()));
  env->physics().GetJointPositions(env->robot(), pusher);  // the point's x and y slides
  EXPECT_NEAR(end.y(), 16.0, 0.1) << "the block must slide the full 8 m of its y travel (the "
                                  << "point ended at " << pusher.transpose() << ")";
  EXPECT_NEAR(end.z(), 2.0, 0.1) << "the block must have dropped 4 m, its top flush at z = 4";
  EXPECT_NEAR(end.x(), 8.0, 1e-6) << "the block has no x joint";
}

TEST_P(BlocksTest, AntFallBlockInTheChasmBearsTheAnt) {
  auto made = MakeEnv(LoadWorldFromString(AtSubstep("AntFall", GetParam()), "AntFall.yaml"));
  auto* env = dynamic_cast<tasks::MazeEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  PhysicsWorld& p = env->physics();
  const int block = env->blocks()[0];
  Rng rng(1);
  ResetResult r;
  env->Reset(rng, GoalMode::kEval, &r);
  // Slide the block over the chasm (its y joint to +8) and let it fall.
  p.SetBlockJointPositions(block, Eigen::Vector2d(8.0, 0.0));
  for (int t = 0; t < 20; ++t) ASSERT_EQ(p.StepControl(), StepStatus::kOk);
  EXPECT_NEAR(p.BlockPosition(block).z(), 2.0, 0.05);

  // Put the ant on top of the block, and (control) above the open pit beside it.
  auto torso_after = [&](double x, double y) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, y, 4.75);
    p.SetBasePose(env->robot(), pose);
    p.SetBaseVelocity(env->robot(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    p.SetCommands(env->robot(), Eigen::VectorXd::Zero(8));
    for (int t = 0; t < 30; ++t) EXPECT_EQ(p.StepControl(), StepStatus::kOk);
    return p.BasePosition(env->robot()).z();
  };
  EXPECT_GT(torso_after(8.0, 16.0), 4.2) << "the block must bear the ant";
  EXPECT_NEAR(p.BlockPosition(block).z(), 2.0, 0.05);
  EXPECT_LT(torso_after(0.0, 16.0), 2.0) << "the open pit must not";
}

INSTANTIATE_TEST_SUITE_P(Substeps, BlocksTest, ::testing::Values(0.01, 0.02),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return info.param < 0.015 ? std::string("substep10ms")
                                                     : std::string("substep20ms");
                         });

}  // namespace
}  // namespace brhpo

// Bad physics ends the episode with a flag and never returns non-finite numbers: a light ball
// on x/y slide joints driven by an absurd force (1e6 N on 2 g, the most a URDF may declare)
// leaves the world in a few control steps.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "sim/tasks/make_env.h"
#include "tests/support/temp_path.h"
#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

constexpr const char* kRocketUrdf = R"(<?xml version="1.0"?>
<robot name="rocket">
  <link name="world"/>
  <link name="slider_x">
    <inertial><mass value="0.001"/><inertia ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="1e-7"/></inertial>
  </link>
  <link name="ball">
    <inertial><mass value="0.001"/><inertia ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="1e-7"/></inertial>
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
    <visual><geometry><sphere radius="0.1"/></geometry></visual>
  </link>
  <joint name="x" type="prismatic">
    <parent link="world"/><child link="slider_x"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/>
    <limit lower="-1e12" upper="1e12" effort="1e6" velocity="0"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="slider_x"/><child link="ball"/><axis xyz="0 1 0"/>
    <limit lower="-1e12" upper="1e12" effort="1e6" velocity="0"/>
  </joint>
</robot>
)";

TEST(PhysicsFailureTest, RunawayBodyEndsTheEpisodeWithFiniteNumbers) {
  const std::filesystem::path dir =
      std::filesystem::path(brhpo::testing::UniqueTempPath("tasks_physics_failure"));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "rocket.urdf") << kRocketUrdf;
  const std::string world = R"(robot: rocket.urdf
cell_size: 4
layout: |
  S.......
train_goals: {sample: list, points: [[4, 0]]}
eval_goals: [[4, 0]]
episode_steps: 50
)";
  auto env = MakeEnv(LoadWorldFromString(world, (dir / "runaway.yaml").string(), dir.string()));
  Rng rng(1);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  Eigen::VectorXf push(2);
  push << 1e6f, 1e6f;
  bool failed = false;
  for (int t = 0; t < 50 && !failed; ++t) {
    env->Step(push, &s);
    ASSERT_TRUE(s.observation.allFinite()) << "step " << t;
    ASSERT_TRUE(s.achieved_goal.allFinite()) << "step " << t;
    ASSERT_TRUE(std::isfinite(s.reward));
    failed = s.physics_failed;
    if (failed) {
      EXPECT_TRUE(s.terminated);
      EXPECT_FALSE(s.truncated);
    }
  }
  ASSERT_TRUE(failed) << "the runaway ball was not detected";
  // The episode is over: stepping again is refused until Reset.
  EXPECT_THROW(env->Step(push, &s), Error);
  env->Reset(rng, GoalMode::kTrain, &r);
  EXPECT_TRUE(r.observation.allFinite());
  EXPECT_LE(r.achieved_goal.cwiseAbs().maxCoeff(), 0.2f);
}

}  // namespace
}  // namespace brhpo

namespace brhpo {
namespace {

// Gravity of 1e4 m/s^2 (a thousand times the Earth's) on the point robot: the episode runs (or
// ends flagged), and every number it returns is finite.
TEST(PhysicsFailureTest, AbsurdGravityRunsWithFiniteNumbers) {
  const std::string world = R"(robot: robots/models/point/point.urdf
cell_size: 4
gravity: [0, 0, -10000]
layout: |
  #####
  #S.G#
  #####
episode_steps: 200
)";
  auto env = MakeEnv(LoadWorldFromString(world, "heavy.yaml"));
  Rng rng(2);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  Eigen::VectorXf a(2);
  for (int t = 0; t < 200; ++t) {
    a << static_cast<float>(rng.Uniform(-5, 5)), static_cast<float>(rng.Uniform(-5, 5));
    env->Step(a, &s);
    ASSERT_TRUE(s.observation.allFinite()) << "step " << t;
    ASSERT_TRUE(s.achieved_goal.allFinite()) << "step " << t;
    ASSERT_TRUE(std::isfinite(s.reward)) << "step " << t;
    if (s.terminated || s.truncated) break;
  }
}

}  // namespace
}  // namespace brhpo

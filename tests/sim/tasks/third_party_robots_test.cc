// Third-party URDFs in worlds (Bullet's public data folder, ../shared/testdata/bullet_data, read in
// place and skipped with the reason when absent): the KUKA iiwa (a mass-0 root: a fixed base) in a
// reaching world, and the minitaur quadruped in a maze world. Judged by statistics and
// tolerances, never by the last bits of a chaotic simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "sim/tasks/arm_env.h"
#include "sim/tasks/make_env.h"
#include "sim/tasks/maze_env.h"
#include "tests/sim/tasks/task_test_util.h"
#include "worlds/loader/world_loader.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;
using tasks_test::RandomAction;

std::string BulletData() {
  return std::string(BRHPO_SOURCE_DIR) + "/../shared/testdata/bullet_data";
}

#define REQUIRE_BULLET_DATA()                                                        \
  if (!fs::is_directory(BulletData())) {                                             \
    GTEST_SKIP() << "no " << BulletData()                                            \
                 << " (Bullet's public URDFs are read in place, never copied here)"; \
  }

// The reaching world of robots/README.md and worlds/README.md ("Third-party robots").
std::string KukaWorld() {
  return "kind: arm\n"
         "robot:\n"
         "  urdf: " +
         BulletData() +
         "/kuka_iiwa/model.urdf\n"
         "  tip: lbr_iiwa_link_7\n"
         "goal_dim: 3\n"
         "contacts: false\n"
         "train_goals: {sample: normal, mean: [0.4, 0, 0.8], sigma: 0.15}\n"
         "eval_goals: {draw: 4, seed: 3}\n"
         "reward: sparse\n"
         "success_radius: 0.1\n"
         "episode_steps: 100\n"
         "control_period: 0.02\n"
         "physics_substep: 0.005\n";
}

TEST(ThirdPartyRobotsTest, KukaReachingWorldStepsTenThousandRandomActionsFinite) {
  REQUIRE_BULLET_DATA();
  auto env = MakeEnv(LoadWorldFromString(KukaWorld(), "kuka.yaml", ""));
  // q (7), target (3), qd (7); 7 torques of +-300 N m from the joints' <limit effort>.
  ASSERT_EQ(env->observation_dim(), 17);
  ASSERT_EQ(env->action_dim(), 7);
  EXPECT_FLOAT_EQ(env->action_space().high[0], 300.0f);
  Rng rng(11), actions(12);
  ResetResult r;
  StepResult s;
  env->Reset(rng, GoalMode::kTrain, &r);
  int failures = 0, episodes = 1;
  float max_abs = 0.0f;
  for (int t = 0; t < 10000; ++t) {
    env->Step(RandomAction(*env, actions), &s);
    ASSERT_TRUE(s.observation.allFinite()) << "step " << t;
    ASSERT_TRUE(s.achieved_goal.allFinite()) << "step " << t;
    max_abs = std::max(max_abs, s.observation.cwiseAbs().maxCoeff());
    failures += s.physics_failed ? 1 : 0;
    if (s.terminated || s.truncated) {
      env->Reset(rng, GoalMode::kTrain, &r);
      ++episodes;
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(episodes, 101);
  // The tip stays within the arm's reach (about 1.3 m from the base).
  EXPECT_LT(s.achieved_goal.norm(), 1.5f);
  EXPECT_GT(max_abs, 0.5f);  // it moved
}

TEST(ThirdPartyRobotsTest, KukaTipIsTheNamedLinkAndEffortCanBeOverridden) {
  REQUIRE_BULLET_DATA();
  std::string text = KukaWorld();
  text.replace(text.find("  tip:"), 0, "  effort: {lbr_iiwa_joint_7: 0, lbr_iiwa_joint_1: 50}\n");
  auto made = MakeEnv(LoadWorldFromString(text, "kuka.yaml", ""));
  auto* env = dynamic_cast<tasks::ArmEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(env->action_dim(), 6);  // joint 7 no longer actuated
  EXPECT_FLOAT_EQ(env->action_space().high[0], 50.0f);
  Rng rng(1);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  const int tip = env->physics().Model(env->robot()).FindFrame("lbr_iiwa_link_7");
  const Eigen::Vector3d p = env->physics().LinkTransform(env->robot(), tip).translation();
  EXPECT_NEAR(r.achieved_goal[0], p.x(), 1e-6);
  EXPECT_NEAR(r.achieved_goal[2], p.z(), 1e-6);
  // Straight up at q = 0: the file's joint origins sum to
  // 0.1575+0.2025+0.2045+0.2155+0.1845+0.2155+0.081.
  EXPECT_NEAR(p.z(), 1.261, 1e-3);

  // Errors name the world file's line and field.
  std::string bad = KukaWorld();
  bad.replace(bad.find("lbr_iiwa_link_7"), 15, "no_such_link");
  try {
    MakeEnv(LoadWorldFromString(bad, "kuka.yaml", ""));
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kuka.yaml:4:8: error: robot.tip: robot 'lbr_iiwa' has "
                                         "no link or frame 'no_such_link' (links: lbr_iiwa_link_0"),
              std::string::npos)
        << e.what();
  }
  std::string bad_joint = KukaWorld();
  bad_joint.replace(bad_joint.find("  tip:"), 0, "  effort: {elbow: 3}\n");
  try {
    MakeEnv(LoadWorldFromString(bad_joint, "kuka.yaml", ""));
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kuka.yaml:4:19: error: robot.effort.elbow: robot "
                                         "'lbr_iiwa' has no joint 'elbow' (moving joints: "),
              std::string::npos)
        << e.what();
  }
}

// A scalar `effort: N` sets every actuator's limit: the action box of all 7 joints is
// [-100, 100] instead of the file's +-300 N m, and commands are clipped there.
TEST(ThirdPartyRobotsTest, KukaScalarEffortSetsEveryActuatorsLimit) {
  REQUIRE_BULLET_DATA();
  std::string text = KukaWorld();
  text.replace(text.find("  tip:"), 0, "  effort: 100\n");
  auto made = MakeEnv(LoadWorldFromString(text, "kuka.yaml", ""));
  auto* env = dynamic_cast<tasks::ArmEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  ASSERT_EQ(env->action_dim(), 7);
  for (int i = 0; i < 7; ++i) {
    EXPECT_FLOAT_EQ(env->action_space().high[i], 100.0f) << "joint " << i + 1;
    EXPECT_FLOAT_EQ(env->action_space().low[i], -100.0f) << "joint " << i + 1;
  }
  Rng rng(2);
  ResetResult r;
  StepResult s;
  env->Reset(rng, GoalMode::kTrain, &r);
  env->Step(Eigen::VectorXf::Constant(7, 250.0f), &s);
  const Eigen::VectorXd& applied = env->physics().Commands(env->robot());
  ASSERT_EQ(applied.size(), 7);
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(applied[i], 100.0) << "joint " << i + 1;
}

TEST(ThirdPartyRobotsTest, FloatingKukaIsRefusedByAnArmWorld) {
  REQUIRE_BULLET_DATA();
  std::string text = KukaWorld();
  text.replace(text.find("model.urdf"), 10, "model_free_base.urdf");
  try {
    MakeEnv(LoadWorldFromString(text, "kuka.yaml", ""));
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has a floating base; an arm world needs a fixed base"),
              std::string::npos)
        << e.what();
  }
}

// The minitaur in a small maze: a floating base, started 0.35 m up (its URDF has no start pose),
// holding a standing pose with a PD law on the joint angles, as PyBullet's minitaur does with
// position control. At q = 0 its legs point up; the motors turn them down (q = pi), the knees
// (revolute without <limit lower upper>: range [0, 0]) stay at 0. The torso must stay up, level
// and in place for 10 s.
TEST(ThirdPartyRobotsTest, MinitaurStandsInAMazeForTenSeconds) {
  REQUIRE_BULLET_DATA();
  const std::string text = "robot: {urdf: " + BulletData() +
                           "/quadruped/minitaur.urdf, position: [0, 0, 0.35]}\n"
                           "cell_size: 2\n"
                           "layout: |\n"
                           "  #####\n"
                           "  #S.G#\n"
                           "  #####\n"
                           "episode_steps: 1000\n"
                           "control_period: 0.01\n"
                           "physics_substep: 0.002\n";
  auto made = MakeEnv(LoadWorldFromString(text, "minitaur.yaml", ""));
  auto* env = dynamic_cast<tasks::MazeEnv*>(made.get());
  ASSERT_NE(env, nullptr);
  const int n = env->action_dim();
  ASSERT_EQ(n, 16);                               // 8 motors, 8 knees
  ASSERT_EQ(env->observation_dim(), 13 + 2 * n);  // the floating-base layout of the ant
  // Joint order = action order here (every moving joint has an effort limit, file order).
  const RobotModel& model = env->physics().Model(env->robot());
  const std::vector<int>& joints = env->physics().JointIndices(env->robot());
  Eigen::VectorXf target(n);
  for (int i = 0; i < n; ++i) {
    const std::string& name =
        model.joints[static_cast<size_t>(joints[static_cast<size_t>(i)])].name;
    EXPECT_EQ(model.actuators[static_cast<size_t>(i)].joint, joints[static_cast<size_t>(i)]);
    target[i] = name.rfind("motor_", 0) == 0 ? 3.14159265f : 0.0f;
  }
  Rng rng(5);
  ResetResult r;
  env->Reset(rng, GoalMode::kTrain, &r);
  StepResult s;
  Eigen::VectorXf o = r.observation;
  std::vector<float> heights, uprights;
  for (int t = 0; t < 1000; ++t) {  // 10 s
    Eigen::VectorXf a(n);
    for (int i = 0; i < n; ++i) a[i] = -50.0f * (o[7 + i] - target[i]) - 15.0f * o[13 + n + i];
    env->Step(a, &s);
    ASSERT_FALSE(s.physics_failed) << "step " << t;
    ASSERT_TRUE(s.observation.allFinite());
    o = s.observation;
    heights.push_back(o[2]);
    // z of the torso's up axis in the world, from the quaternion (w, x, y, z).
    const float qx = o[4], qy = o[5];
    uprights.push_back(1.0f - 2.0f * (qx * qx + qy * qy));
  }
  std::vector<float> last(heights.end() - 500, heights.end());  // the last 5 s
  std::sort(last.begin(), last.end());
  const float p5 = last[25], p95 = last[475];
  // Standing on its straight legs (motor axis to foot 0.315 m), not lying on its chassis (0.05).
  EXPECT_GT(p5, 0.25f) << "p95 " << p95;
  EXPECT_LT(p95 - p5, 0.02f);  // and still
  const float min_upright = *std::min_element(uprights.begin() + 100, uprights.end());
  EXPECT_GT(min_upright, 0.95f);                    // level after the first second
  EXPECT_LT(std::hypot(o[0], o[1]), 0.3f) << o[0];  // in place
}

// A maze needs a robot that can move about it: the fixed-base KUKA (a mass-0 root) is refused,
// naming the file and what a maze takes.
TEST(ThirdPartyRobotsTest, FixedBaseRobotIsRefusedByAMazeWorld) {
  REQUIRE_BULLET_DATA();
  const std::string urdf = BulletData() + "/kuka_iiwa/model.urdf";
  const std::string text =
      "robot: " + urdf + "\ncell_size: 2\nlayout: |\n  #####\n  #S.G#\n  #####\n";
  try {
    MakeEnv(LoadWorldFromString(text, "k.yaml", ""));
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    // The world loader names the file by its lexically normal path.
    EXPECT_EQ(std::string(e.what()),
              "k.yaml:1:8: error: robot: robot 'lbr_iiwa' (" +
                  fs::path(urdf).lexically_normal().string() +
                  ") cannot run a maze: it needs a floating base (an ant, a humanoid) or "
                  "prismatic joints along world x and y (a point robot)");
  }
}

// A floating robot whose joints all lose their motors (`effort: {JOINT: 0, ...}` for each of
// the free-base KUKA's 7) has nothing to act with: refused.
TEST(ThirdPartyRobotsTest, MazeRobotWithoutActuatorsIsRefused) {
  REQUIRE_BULLET_DATA();
  std::string efforts;
  for (int j = 1; j <= 7; ++j) {
    efforts += (j > 1 ? ", " : "") + std::string("lbr_iiwa_joint_") + std::to_string(j) + ": 0";
  }
  const std::string text = "robot: {urdf: " + BulletData() +
                           "/kuka_iiwa/model_free_base.urdf, position: [0, 0, 0.5], effort: {" +
                           efforts + "}}\ncontacts: false\ncell_size: 2\nlayout: |\n" +
                           "  #####\n  #S.G#\n  #####\n";
  try {
    MakeEnv(LoadWorldFromString(text, "k.yaml", ""));
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "k.yaml:1:15: error: robot: robot 'lbr_iiwa' has no actuators (no <limit effort> > 0)");
  }
}

// Without a start height the minitaur would start inside the floor: refused with what to do.
TEST(ThirdPartyRobotsTest, LeggedRobotStartingInTheFloorIsRefused) {
  REQUIRE_BULLET_DATA();
  const std::string text = "robot: " + BulletData() +
                           "/quadruped/minitaur.urdf\n"
                           "cell_size: 2\nlayout: |\n  #####\n  #S.G#\n  #####\n";
  try {
    MakeEnv(LoadWorldFromString(text, "m.yaml", ""));
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("m.yaml:1:8: error: robot: robot 'quadruped' starts with link '", 0), 0u)
        << what;
    EXPECT_NE(what.find(" m below the floor; raise it by at least that much with the world's "
                        "robot.position (worlds/README.md, \"Third-party robots\")"),
              std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace brhpo

// The shipped robots and worlds behave as before fixed joints were merged in robots/ (body_tree.h)
// rather than in sim/: the same bodies, the same joints in observation order, the same actuators
// in action order, the same observation and action sizes. Checkpoints and learning results depend
// on these layouts; a change here must be deliberate.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "robots/loader/body_tree.h"
#include "robots/loader/shipped_robots.h"
#include "robots/loader/urdf_loader.h"
#include "sim/physics/physics_world.h"
#include "sim/tasks/make_env.h"

namespace brhpo {
namespace {

struct Layout {
  std::string world;
  int observation_dim;
  int action_dim;
};

TEST(ShippedLayoutTest, ObservationAndActionSizesOfEveryShippedWorld) {
  const std::vector<Layout> expected = {
      {"AntBigMaze", 29, 8},   {"AntFall", 29, 8}, {"AntMaze", 29, 8},
      {"AntMazeSmall", 29, 8}, {"AntPush", 29, 8}, {"HumanoidMaze", 47, 17},
      {"PointMaze", 4, 2},     {"Pusher", 20, 7},  {"Reacher3D", 17, 7},
  };
  for (const Layout& x : expected) {
    SCOPED_TRACE(x.world);
    auto env = MakeEnv(x.world);
    EXPECT_EQ(env->observation_dim(), x.observation_dim);
    EXPECT_EQ(env->action_dim(), x.action_dim);
  }
}

// Joint (observation) order and body count of each shipped robot as sim builds it.
TEST(ShippedLayoutTest, BodiesJointsAndActuatorsOfEveryShippedRobot) {
  struct Robot {
    std::string name;
    int bodies;
    std::vector<std::string> joints;     // observation order
    std::vector<std::string> actuators;  // action order
  };
  const std::vector<Robot> expected = {
      {"ant",
       9,
       {"hip_1", "ankle_1", "hip_2", "ankle_2", "hip_3", "ankle_3", "hip_4", "ankle_4"},
       {"hip_4", "ankle_4", "hip_1", "ankle_1", "hip_2", "ankle_2", "hip_3", "ankle_3"}},
      {"arm",
       8,
       {"r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint",
        "r_elbow_flex_joint", "r_forearm_roll_joint", "r_wrist_flex_joint", "r_wrist_roll_joint"},
       {}},
      {"humanoid",
       18,
       {"abdomen_z", "abdomen_y", "abdomen_x", "right_hip_x", "right_hip_z", "right_hip_y",
        "right_knee", "left_hip_x", "left_hip_z", "left_hip_y", "left_knee", "right_shoulder1",
        "right_shoulder2", "right_elbow", "left_shoulder1", "left_shoulder2", "left_elbow"},
       {"abdomen_y", "abdomen_z", "abdomen_x", "right_hip_x", "right_hip_z", "right_hip_y",
        "right_knee", "left_hip_x", "left_hip_z", "left_hip_y", "left_knee", "right_shoulder1",
        "right_shoulder2", "right_elbow", "left_shoulder1", "left_shoulder2", "left_elbow"}},
      {"point", 3, {"slide_x", "slide_y"}, {"slide_x", "slide_y"}},
      {"pusher_arm",
       8,
       {"r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint",
        "r_elbow_flex_joint", "r_forearm_roll_joint", "r_wrist_flex_joint", "r_wrist_roll_joint"},
       {}},
  };
  ASSERT_EQ(ShippedRobotNames().size(), expected.size());
  for (const Robot& x : expected) {
    SCOPED_TRACE(x.name);
    LoadOptions quiet;
    quiet.log_warnings = false;
    const RobotModel m = LoadRobot(ResolveRobotPath(x.name), quiet);
    EXPECT_TRUE(m.repairs.empty());  // nothing of ours needs a repair or a leniency
    EXPECT_EQ(static_cast<int>(MergeFixedJoints(m).bodies.size()), x.bodies);
    PhysicsWorld world;
    const int r = world.AddRobot(m);
    std::vector<std::string> joints;
    for (int j : world.JointIndices(r)) joints.push_back(m.joints[static_cast<size_t>(j)].name);
    EXPECT_EQ(joints, x.joints);
    std::vector<std::string> actuators;
    for (const Actuator& a : m.actuators)
      actuators.push_back(m.joints[static_cast<size_t>(a.joint)].name);
    EXPECT_EQ(actuators, x.actuators.empty() ? x.joints : x.actuators);
  }
}

}  // namespace
}  // namespace brhpo

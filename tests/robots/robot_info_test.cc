// `brhpo robot info`: the command's wiring (app/cmd_robot.cc) run in-process, its text and JSON
// reports, and the loader on third-party URDFs (the ROS URDF tutorial in shared/testdata).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "common/error.h"
#include "robots/loader/robot_report.h"
#include "robots/loader/shipped_robots.h"
#include "robots/loader/simulation_check.h"
#include "robots/loader/urdf_loader.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;

// Runs `brhpo robot ARGS...` through the real registration; returns stdout. Errors propagate.
std::string RunRobotCommand(std::vector<std::string> args) {
  CLI::App app{"brhpo"};
  app.require_subcommand(1);
  app::RegisterRobotCommands(app);
  args.insert(args.begin(), "robot");
  std::reverse(args.begin(), args.end());  // CLI11 takes a reversed vector
  std::ostringstream captured;
  std::streambuf* saved = std::cout.rdbuf(captured.rdbuf());
  try {
    app.parse(args);
  } catch (...) {
    std::cout.rdbuf(saved);
    throw;
  }
  std::cout.rdbuf(saved);
  return captured.str();
}

TEST(RobotInfoCommandTest, TextReportOfTheAnt) {
  const std::string out = RunRobotCommand({"info", "ant"});
  EXPECT_NE(out.find("robot 'ant' ("), std::string::npos) << out;
  EXPECT_NE(out.find("base: floating, root link 'torso', initial position (0 0 0.75)\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("total mass: 0.91088 kg\n"), std::string::npos) << out;
  EXPECT_NE(out.find("joints (12, 8 movable):\n"), std::string::npos) << out;
  EXPECT_NE(out.find("  ankle_2: revolute, aux_2 -> front_right_foot, axis (0.707107 0.707107 0), "
                     "limits [-1.22173, -0.523599] rad, effort 30, damping 1, armature 1\n"),
            std::string::npos)
      << out;
  EXPECT_NE(
      out.find("actuators (8, in action order):\n  0: hip_4 on joint 'hip_4', |u| <= 30 N m\n"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("simulatable: yes\n"), std::string::npos) << out;
  EXPECT_NE(out.find("warnings (0)\n"), std::string::npos) << out;
}

TEST(RobotInfoCommandTest, JsonReportOfTheArm) {
  const nlohmann::json j = nlohmann::json::parse(RunRobotCommand({"info", "arm", "--json"}));
  EXPECT_EQ(j["name"], "arm");
  EXPECT_EQ(j["floating_base"], false);
  EXPECT_NEAR(j["total_mass"].get<double>(), 46.19, 0.01);
  ASSERT_EQ(j["actuators"].size(), 7u);
  EXPECT_EQ(j["actuators"][0]["joint"], "r_shoulder_pan_joint");
  EXPECT_EQ(j["actuators"][0]["effort"], 20.0);
  EXPECT_EQ(j["simulatable"], true);
  bool found = false;
  for (const auto& joint : j["joints"]) {
    if (joint["name"] != "r_elbow_flex_joint") continue;
    found = true;
    EXPECT_EQ(joint["type"], "revolute");
    EXPECT_EQ(joint["lower"], -2.3213);
    EXPECT_EQ(joint["upper"], 0.0);
    EXPECT_EQ(joint["armature"], 0.04);
    EXPECT_EQ(joint["axis"], (nlohmann::json{0.0, 1.0, 0.0}));
  }
  EXPECT_TRUE(found);
}

TEST(RobotInfoCommandTest, ErrorsAreOneMessage) {
  try {
    RunRobotCommand({"info", "no_such_robot"});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "no_such_robot: error: no such file, and no shipped robot of that name (shipped: "
                 "ant, arm, humanoid, point, pusher_arm)");
  }
  EXPECT_THROW(RunRobotCommand({"info", "ant", "--base", "sideways"}), CLI::ValidationError);
}

TEST(RobotInfoCommandTest, ListsTheRepairsTheMergedBodiesAndWhyTheBaseIsFixed) {
  const fs::path dir =
      fs::temp_directory_path() / ("brhpo_robot_info_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "zero.urdf").string();
  std::ofstream(file) << R"(<robot>
  <link name="base"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="ball">
    <inertial><mass value="0.1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <link name="tip"/>
  <joint name="j" type="continuous"><parent link="base"/><child link="ball"/><limit effort="1" velocity="0"/></joint>
  <joint name="weld" type="fixed"><origin xyz="0 0 0.03"/><parent link="ball"/><child link="tip"/></joint>
</robot>
)";
  const std::string out = RunRobotCommand({"info", file});
  EXPECT_NE(out.find("robot 'zero' ("), std::string::npos) << out;
  EXPECT_NE(out.find("\n  (fixed: the root link 'base' has mass 0 (PyBullet's static-base "
                     "convention))\n"),
            std::string::npos)
      << out;
  EXPECT_NE(
      out.find("  ball: mass 0.1 kg, com (0 0 0), inertia repaired; collision sphere r 0.03\n"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("bodies after merging fixed joints (2):\n  0: base (base), mass 0 kg\n  1: "
                     "ball (joint 'j'), mass 0.1 kg, com (0 0 0), principal inertia (3.6e-05 "
                     "3.6e-05 3.6e-05), merged: tip\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("repairs (2):\n  " + file +
                     ":1: warning: <robot>: no 'name'; the robot is "
                     "named after the file: 'zero'\n  " +
                     file +
                     ":4: warning: link 'ball' <inertial> <inertia>: all-zero inertia on a link of "
                     "mass 0.1 kg; repaired with the inertia of its collision shapes (1 sphere) at "
                     "the link's mass, spread by volume: ixx 3.6e-05, iyy 3.6e-05, izz 3.6e-05, "
                     "ixy 0, ixz 0, iyz 0\n"),
            std::string::npos)
      << out;
  const nlohmann::json j = nlohmann::json::parse(RunRobotCommand({"info", file, "--json"}));
  EXPECT_EQ(j["repairs"].size(), 2u);
  EXPECT_EQ(j["bodies"].size(), 2u);
  EXPECT_EQ(j["links"][1]["inertia_repaired"], true);
  EXPECT_EQ(j["floating_base"], false);
  // --strict: the first leniency is the error.
  try {
    RunRobotCommand({"info", file, "--strict"});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              file + ":1: error: <robot>: missing attribute 'name' (strict mode)");
  }
  fs::remove_all(dir);
}

// ---- the ROS URDF tutorial (third-party files with DAE meshes behind package://) -----------

const fs::path kTutorial = fs::path(BRHPO_SOURCE_DIR) / "../shared/testdata/urdf_tutorial";

TEST(UrdfTutorialTest, EveryTutorialFileLoadsOrFailsWithAReason) {
  if (!fs::is_directory(kTutorial / "urdf")) {
    GTEST_SKIP() << "no " << kTutorial << " (the ROS URDF tutorial test data)";
  }
  LoadOptions options;
  options.log_warnings = false;
  options.use_ros_package_path = false;
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(kTutorial / "urdf")) {
    if (entry.path().extension() != ".urdf") continue;  // 08 is xacro, not URDF
    SCOPED_TRACE(entry.path().string());
    const RobotModel m = LoadRobot(entry.path().string(), options);
    EXPECT_FALSE(m.links.empty());
    ++loaded;
  }
  EXPECT_EQ(loaded, 7);
}

TEST(UrdfTutorialTest, R2d2WithDaeMeshesAndPhysics) {
  if (!fs::is_directory(kTutorial / "urdf")) {
    GTEST_SKIP() << "no " << kTutorial << " (the ROS URDF tutorial test data)";
  }
  LoadOptions options;
  options.log_warnings = false;
  options.use_ros_package_path = false;
  // package://urdf_tutorial/meshes/... is found by walking up from the URDF to the folder
  // whose package.xml says <name>urdf_tutorial</name>.
  const RobotModel r2d2 = LoadRobot((kTutorial / "urdf/07-physics.urdf").string(), options);
  EXPECT_EQ(r2d2.name, "physics");
  EXPECT_TRUE(r2d2.floating_base);
  EXPECT_EQ(r2d2.links[r2d2.root_link].name, "base_link");
  int dae = 0;
  for (const Link& l : r2d2.links) {
    for (const Visual& v : l.visuals) {
      if (v.geometry.type != GeometryType::kMesh) continue;
      ++dae;
      ASSERT_TRUE(v.geometry.mesh);
      EXPECT_GT(v.geometry.mesh->indices.size(), 0u);
      EXPECT_EQ(fs::path(v.geometry.mesh->source).extension(), ".dae");
    }
  }
  EXPECT_EQ(dae, 4);  // left and right gripper: a finger and a finger tip each
  const Joint& gripper = r2d2.joints[r2d2.FindJoint("gripper_extension")];
  EXPECT_EQ(gripper.type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(gripper.lower, -0.38);
  EXPECT_DOUBLE_EQ(gripper.upper, 0.0);
  EXPECT_DOUBLE_EQ(gripper.effort, 1000.0);
  EXPECT_TRUE(CheckSimulation(r2d2).ok);

  // The RViz-only versions have no <inertial>: they load but cannot be simulated.
  const RobotModel visual = LoadRobot((kTutorial / "urdf/05-visual.urdf").string(), options);
  const SimulationCheck check = CheckSimulation(visual);
  EXPECT_FALSE(check.ok);
  ASSERT_FALSE(check.reasons.empty());
  EXPECT_EQ(check.reasons[0].rfind("the floating root link 'base_link'", 0), 0u)
      << check.reasons[0];

  // Without the walk up, the package is not found: the message says where it looked.
  const fs::path copy = fs::temp_directory_path() / "brhpo_r2d2_copy.urdf";
  fs::copy_file(kTutorial / "urdf/07-physics.urdf", copy, fs::copy_options::overwrite_existing);
  try {
    LoadRobot(copy.string(), options);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("package 'urdf_tutorial' of "
                                         "'package://urdf_tutorial/meshes/l_finger.dae' not found"),
              std::string::npos)
        << e.what();
  }
  // ... and --package-path (the folder holding the package) fixes it.
  options.package_path = {kTutorial.parent_path().string()};
  EXPECT_EQ(LoadRobot(copy.string(), options).links.size(), r2d2.links.size());
  fs::remove(copy);
}

}  // namespace
}  // namespace brhpo

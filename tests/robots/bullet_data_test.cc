// Bullet's own public URDFs (../shared/testdata/bullet_data, read in place, never copied into the
// project; skipped with the reason when the folder is absent): every file loads, or is refused
// for the reason stated here; the merged masses are the file's masses; what was repaired.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "common/error.h"
#include "robots/loader/body_tree.h"
#include "robots/loader/robot_report.h"
#include "robots/loader/simulation_check.h"
#include "robots/loader/urdf_loader.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;

// ../shared/testdata/bullet_data next to the source tree, normalized as the loader's messages are.
std::string BulletData() {
  return fs::weakly_canonical(fs::path(BRHPO_SOURCE_DIR) / "../shared/testdata/bullet_data")
      .string();
}

#define REQUIRE_BULLET_DATA()                                                        \
  if (!fs::is_directory(BulletData())) {                                             \
    GTEST_SKIP() << "no " << BulletData()                                            \
                 << " (Bullet's public URDFs are read in place, never copied here)"; \
  }

LoadOptions Quiet() {
  LoadOptions o;
  o.log_warnings = false;
  return o;
}

// Every *.urdf under the folder, relative, sorted.
std::vector<std::string> AllUrdfs() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(BulletData())) {
    if (e.is_regular_file() && e.path().extension() == ".urdf") {
      out.push_back(fs::relative(e.path(), BulletData()).string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The sum of every <mass value> in the file, read with tinyxml2 independently of the loader.
double FileMass(const std::string& path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path;
  double total = 0.0;
  for (const tinyxml2::XMLElement* l = doc.RootElement()->FirstChildElement("link"); l != nullptr;
       l = l->NextSiblingElement("link")) {
    const tinyxml2::XMLElement* in = l->FirstChildElement("inertial");
    if (in != nullptr && in->FirstChildElement("mass") != nullptr) {
      total += in->FirstChildElement("mass")->DoubleAttribute("value");
    }
  }
  return total;
}

// What each file gives: it loads (base, bodies after merging, actuators, simulatable, repairs),
// or the start of its error message.
struct Expected {
  std::string file;
  std::string refused;  // non-empty: the error message after "BD/<file>:"
  bool floating = false;
  int bodies = 0;
  int actuators = 0;
  bool simulatable = true;
  int repairs = 0;
};

const std::vector<Expected>& Table() {
  static const std::vector<Expected> table = {
      {"TwoJointRobot_w_fixedJoints.urdf", "", true, 3, 2, true, 0},
      // Root slideBar has mass 0: PyBullet's static base.
      {"cartpole.urdf", "", false, 3, 1, true, 0},
      {"door.urdf", "", false, 2, 0, true, 0},
      // <robot name="">: named after the file. Its mass-0 links on fixed joints are frames, but
      // nine mass-0 links sit between two hinges (a ball joint split into hinges), i.e. they move
      // without mass: loaded, not simulatable, and the reasons say which.
      {"humanoid.urdf", "", true, 22, 0, false, 1},
      {"kuka_iiwa/model.urdf", "", false, 8, 7, true, 0},
      {"kuka_iiwa/model_free_base.urdf", "", true, 8, 7, true, 0},
      {"kuka_iiwa/model_vr_limits.urdf", "", false, 8, 7, true, 0},
      {"quadruped/minitaur.urdf", "", true, 17, 16, true, 0},
      {"quadruped/quadruped.urdf", "", true, 17, 16, true, 0},
      // A <material> inside <geometry> is ignored with a warning.
      {"racecar/racecar.urdf", "", true, 7, 6, true, 0},
      {"racecar/racecar_differential.urdf",
       "16: error: link 'chassis' <visual> <mesh>: attribute 'scale' = '1 1 1 1' needs 3 finite "
       "numbers"},
      // Its visual mesh is not in Bullet's folder (see NoMeshesZeroInertiaSphere for the rest).
      {"sphere_small_zeroinertia.urdf", "16: error: link 'base_link' <visual> <mesh>: mesh file '" +
                                            BulletData() +
                                            "/textured_sphere_smooth.obj' does not exist"},
  };
  return table;
}

TEST(BulletDataTest, EveryFileLoadsOrIsRefusedForItsStatedReason) {
  REQUIRE_BULLET_DATA();
  std::vector<std::string> listed;
  for (const Expected& x : Table()) listed.push_back(x.file);
  EXPECT_EQ(AllUrdfs(), listed) << "a file was added to or removed from bullet_data";
  for (const Expected& x : Table()) {
    SCOPED_TRACE(x.file);
    const std::string path = BulletData() + "/" + x.file;
    if (!x.refused.empty()) {
      try {
        LoadRobot(path, Quiet());
        ADD_FAILURE() << "loaded";
      } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), path + ":" + x.refused);
      }
      continue;
    }
    const RobotModel m = LoadRobot(path, Quiet());
    EXPECT_EQ(m.floating_base, x.floating) << m.base_reason;
    const BodyTree tree = MergeFixedJoints(m);
    EXPECT_EQ(static_cast<int>(tree.bodies.size()), x.bodies);
    EXPECT_EQ(static_cast<int>(m.actuators.size()), x.actuators);
    EXPECT_EQ(CheckSimulation(m).ok, x.simulatable);
    EXPECT_EQ(static_cast<int>(m.repairs.size()), x.repairs);
    // Total masses match the files: the merged bodies carry exactly the file's masses.
    double merged = 0.0;
    for (const RigidBody& b : tree.bodies) merged += b.mass;
    const double file = FileMass(path);
    EXPECT_NEAR(merged, file, 1e-12 * std::max(1.0, file));
    EXPECT_NEAR(m.TotalMass(), file, 1e-12 * std::max(1.0, file));
  }
}

TEST(BulletDataTest, KukaHasAMassZeroRootAndSoAFixedBase) {
  REQUIRE_BULLET_DATA();
  const RobotModel m = LoadRobot(BulletData() + "/kuka_iiwa/model.urdf", Quiet());
  EXPECT_FALSE(m.floating_base);
  EXPECT_EQ(m.base_reason,
            "fixed: the root link 'lbr_iiwa_link_0' has mass 0 (PyBullet's "
            "static-base convention)");
  EXPECT_TRUE(m.warnings.empty());
  EXPECT_DOUBLE_EQ(m.TotalMass(), 17.5);  // 4 + 4 + 3 + 2.7 + 1.7 + 1.8 + 0.3 (+ 0 root)
  for (const Actuator& a : m.actuators) EXPECT_DOUBLE_EQ(a.effort, 300.0);  // <limit effort>
  EXPECT_GE(m.FindFrame("lbr_iiwa_link_7"), 0);
  // The file is strict-clean: nothing repaired, nothing lenient.
  LoadOptions strict = Quiet();
  strict.strict = true;
  EXPECT_NO_THROW(LoadRobot(BulletData() + "/kuka_iiwa/model.urdf", strict));
}

TEST(BulletDataTest, HumanoidMergesItsFixedFramesAndSaysWhichLinksMoveWithoutMass) {
  REQUIRE_BULLET_DATA();
  const std::string path = BulletData() + "/humanoid.urdf";
  const RobotModel m = LoadRobot(path, Quiet());
  EXPECT_EQ(m.name, "humanoid");
  EXPECT_EQ(
      m.repairs,
      (std::vector<std::string>{path + ":2: warning: <robot>: an empty 'name'; the robot is named "
                                       "after the file: 'humanoid'"}));
  const SimulationCheck check = CheckSimulation(m);
  ASSERT_EQ(check.reasons.size(), 9u);
  EXPECT_EQ(check.reasons[0],
            "link 'link1_2' moves behind joint 'abdomen_z' but it and the links welded to it "
            "('link1_2') have no mass (every <mass> is 0)");
  // The mass-0 links on fixed joints are merged: lwaist's body is link1_3 + lwaist.
  const BodyTree tree = MergeFixedJoints(m);
  const RigidBody& b = tree.bodies[tree.link_body[m.FindLink("lwaist")]];
  EXPECT_EQ(b.root_link, m.FindLink("link1_3"));
  EXPECT_GT(b.mass, 0.0);
  LoadOptions strict = Quiet();
  strict.strict = true;
  try {
    LoadRobot(path, strict);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":2: error: <robot>: empty attribute 'name' (strict mode)");
  }
}

TEST(BulletDataTest, NoMeshesZeroInertiaSphereIsRepairedFromItsCollisionSphere) {
  REQUIRE_BULLET_DATA();
  LoadOptions o = Quiet();
  o.load_meshes = false;  // its visual mesh is missing from the folder
  const std::string path = BulletData() + "/sphere_small_zeroinertia.urdf";
  const RobotModel m = LoadRobot(path, o);
  ASSERT_EQ(m.repairs.size(), 1u);
  EXPECT_EQ(m.repairs[0],
            path +
                ":11: warning: link 'base_link' <inertial> <inertia>: all-zero inertia on a "
                "link of mass 0.1 kg; repaired with the inertia of its collision shapes (1 "
                "sphere) at the link's mass, spread by volume: ixx 3.6e-05, iyy 3.6e-05, izz "
                "3.6e-05, ixy 0, ixz 0, iyz 0");
  EXPECT_TRUE(CheckSimulation(m).ok);
  // Strict mode stops at its first leniency, the PyBullet-only <contact> element.
  o.strict = true;
  try {
    LoadRobot(path, o);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":4: error: link 'base_link' <contact>: unsupported element (strict mode)");
  }
}

TEST(BulletDataTest, RacecarKeepsItsVisualsAndWarnsAboutTheMisplacedMaterial) {
  REQUIRE_BULLET_DATA();
  const std::string path = BulletData() + "/racecar/racecar.urdf";
  const RobotModel m = LoadRobot(path, Quiet());
  EXPECT_NE(std::find(m.warnings.begin(), m.warnings.end(),
                      path + ":284: warning: <geometry> <material> is not supported and was "
                             "ignored"),
            m.warnings.end());
  const Link& laser = m.links[m.FindLink("laser")];
  ASSERT_EQ(laser.visuals.size(), 1u);
  EXPECT_EQ(laser.visuals[0].geometry.type, GeometryType::kMesh);
  // Its wheels are continuous joints with effort: actuated; the merged chassis carries the
  // fixed-joint links (the laser, the camera, ...).
  const BodyTree tree = MergeFixedJoints(m);
  EXPECT_EQ(tree.link_body[m.FindLink("laser")], 0);
}

}  // namespace
}  // namespace brhpo

// Fixed-joint merging (body_tree.h), inertia repair (inertia_repair.h) and the loader's
// leniencies, on tiny inline models whose numbers are worked out by hand here.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.h"
#include "robots/loader/body_tree.h"
#include "robots/loader/inertia_repair.h"
#include "robots/loader/simulation_check.h"
#include "robots/loader/urdf_loader.h"

namespace brhpo {
namespace {

std::string LoadError(const std::string& xml, const LoadOptions& options = {}) {
  try {
    LoadRobotFromString(xml, "t.urdf", options);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

LoadOptions Quiet() {
  LoadOptions o;
  o.log_warnings = false;
  return o;
}

LoadOptions Strict() {
  LoadOptions o = Quiet();
  o.strict = true;
  return o;
}

// Two point-like masses welded by a fixed joint with an offset and a rotation, and a hinge to
// a third link: body 0 = {a, b}, body 1 = {c, f} (f a mass-0 frame on c).
constexpr char kWelded[] = R"(<robot name="w">
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
  <link name="b"><inertial><origin xyz="0 0 0.5"/><mass value="3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <link name="c"><inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="f"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="weld" type="fixed"><origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/><parent link="a"/><child link="b"/></joint>
  <joint name="hinge" type="continuous"><origin xyz="0 0 -1"/><parent link="a"/><child link="c"/><axis xyz="0 1 0"/><limit effort="5" velocity="0"/></joint>
  <joint name="frame" type="fixed"><origin xyz="0.2 0 0"/><parent link="c"/><child link="f"/></joint>
</robot>)";

TEST(MergeFixedJointsTest, MassCentreAndInertiaCombineByTheParallelAxisTheorem) {
  const RobotModel m = LoadRobotFromString(kWelded, "t.urdf", Quiet());
  const BodyTree tree = MergeFixedJoints(m);
  ASSERT_EQ(tree.bodies.size(), 2u);
  const RigidBody& base = tree.bodies[0];
  EXPECT_EQ(base.links, (std::vector<int>{0, 1}));
  EXPECT_EQ(tree.bodies[1].links, (std::vector<int>{2, 3}));
  EXPECT_EQ(tree.bodies[1].joint, m.FindJoint("hinge"));
  EXPECT_DOUBLE_EQ(base.mass, 4.0);
  EXPECT_DOUBLE_EQ(tree.bodies[1].mass, 2.0);  // the mass-0 frame adds nothing
  // b's COM sits at (1, 0, 0.5) in a's frame: COM = (3 * (1, 0, 0.5)) / 4.
  const Eigen::Vector3d com = base.root_from_com.translation();
  EXPECT_NEAR(com.x(), 0.75, 1e-12);
  EXPECT_NEAR(com.y(), 0.0, 1e-12);
  EXPECT_NEAR(com.z(), 0.375, 1e-12);
  // b's inertia turned by 90 degrees about z swaps ixx and iyy; then both points move to the COM.
  // a at d = (-0.75, 0, -0.375), b at d = (0.25, 0, 0.125).
  Eigen::Matrix3d expected = Eigen::Vector3d(0.1 + 0.02, 0.2 + 0.01, 0.3 + 0.03).asDiagonal();
  for (const auto& [mass, d] : {std::pair{1.0, Eigen::Vector3d(-0.75, 0, -0.375)},
                                std::pair{3.0, Eigen::Vector3d(0.25, 0, 0.125)}}) {
    expected += mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  EXPECT_LT((base.inertia - expected).cwiseAbs().maxCoeff(), 1e-12) << base.inertia;
  // Frames of merged links stay addressable: f is 0.2 ahead of c in c's body.
  EXPECT_EQ(m.FindFrame("f"), 3);
  EXPECT_NEAR(tree.root_from_link[3].translation().x(), 0.2, 1e-15);
  EXPECT_NEAR(tree.root_from_link[1].linear()(1, 0), 1.0, 1e-12);  // b turned about z
  // Validation runs on the merged bodies: simulatable.
  EXPECT_TRUE(CheckSimulation(m).ok);
  // The file's masses, summed, are the merged masses, summed.
  EXPECT_DOUBLE_EQ(m.TotalMass(), base.mass + tree.bodies[1].mass);
}

TEST(MergeFixedJointsTest, MassZeroRootIsFixedBaseAndMassZeroMovingLinkIsNotSimulatable) {
  const std::string xml = R"(<robot name="p">
  <link name="base"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="j" type="continuous"><parent link="base"/><child link="arm"/><limit effort="1" velocity="0"/></joint>
</robot>)";
  const RobotModel m = LoadRobotFromString(xml, "t.urdf", Quiet());
  EXPECT_FALSE(m.floating_base);
  EXPECT_EQ(m.base_reason,
            "fixed: the root link 'base' has mass 0 (PyBullet's static-base "
            "convention)");
  EXPECT_TRUE(CheckSimulation(m).ok);
  EXPECT_TRUE(m.repairs.empty());
  // --base floating makes that root a moving body without mass.
  LoadOptions floating = Quiet();
  floating.base = LoadOptions::Base::kFloating;
  const SimulationCheck check = CheckSimulation(LoadRobotFromString(xml, "t.urdf", floating));
  ASSERT_FALSE(check.ok);
  EXPECT_EQ(check.reasons[0],
            "the floating root link 'base' and the links welded to it ('base') have no mass "
            "(every <mass> is 0)");
  // A mass-0 link behind a moving joint is refused for simulation with its reason.
  const std::string moving = R"(<robot name="p">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="arm"><inertial><mass value="0"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="j" type="continuous"><parent link="base"/><child link="arm"/><limit effort="1" velocity="0"/></joint>
</robot>)";
  const SimulationCheck c2 = CheckSimulation(LoadRobotFromString(moving, "t.urdf", Quiet()));
  ASSERT_FALSE(c2.ok);
  EXPECT_EQ(c2.reasons[0],
            "link 'arm' moves behind joint 'j' but it and the links welded to it "
            "('arm') have no mass (every <mass> is 0)");
}

std::string OneLink(const std::string& inertial, const std::string& collisions) {
  return "<robot name=\"r\">\n  <link name=\"a\">" + inertial + collisions + "</link>\n</robot>\n";
}
constexpr char kZero[] =
    R"(<inertial><mass value="0.1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>)";

TEST(InertiaRepairTest, ZeroInertiaTakesTheCollisionSphereAndSaysSo) {
  const RobotModel m = LoadRobotFromString(
      OneLink(kZero, R"(<collision><geometry><sphere radius="0.03"/></geometry></collision>)"),
      "t.urdf", Quiet());
  const Inertial& in = *m.links[0].inertial;
  EXPECT_TRUE(in.inertia_repaired);
  const double expected = 0.4 * 0.1 * 0.03 * 0.03;  // 2/5 m r^2 = 3.6e-5
  EXPECT_LT((in.inertia - expected * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  ASSERT_EQ(m.repairs.size(), 1u);
  EXPECT_EQ(m.repairs[0],
            "t.urdf:2: warning: link 'a' <inertial> <inertia>: all-zero inertia on a link of mass "
            "0.1 kg; repaired with the inertia of its collision shapes (1 sphere) at the link's "
            "mass, spread by volume: ixx 3.6e-05, iyy 3.6e-05, izz 3.6e-05, ixy 0, ixz 0, iyz 0");
  EXPECT_EQ(m.warnings, m.repairs);
  EXPECT_TRUE(CheckSimulation(m).ok);
}

TEST(InertiaRepairTest, BoxesAreSpreadByVolumeAndMovedToTheCentreOfMass) {
  // Two unit cubes at x = -1 and x = +1 around the COM, mass 2: each 1 kg.
  const RobotModel m = LoadRobotFromString(
      OneLink(
          R"(<inertial><mass value="2"/></inertial>)",
          R"(<collision><origin xyz="-1 0 0"/><geometry><box size="1 1 1"/></geometry></collision>
<collision><origin xyz="1 0 0"/><geometry><box size="1 1 1"/></geometry></collision>)"),
      "t.urdf", Quiet());
  const Eigen::Matrix3d& i = m.links[0].inertial->inertia;
  // Each cube: 1/6 about its centre; moved 1 m along x: +1 on iyy and izz.
  EXPECT_NEAR(i(0, 0), 2.0 / 6.0, 1e-12);
  EXPECT_NEAR(i(1, 1), 2.0 / 6.0 + 2.0, 1e-12);
  EXPECT_NEAR(i(2, 2), 2.0 / 6.0 + 2.0, 1e-12);
  ASSERT_EQ(m.repairs.size(), 1u);
  EXPECT_NE(m.repairs[0].find("no <inertia> on a link of mass 2 kg; repaired with the inertia of "
                              "its collision shapes (2 box)"),
            std::string::npos)
      << m.repairs[0];
}

TEST(InertiaRepairTest, NearSingularWithoutCollisionsGetsTheSmallDiagonal) {
  const RobotModel m = LoadRobotFromString(
      OneLink(
          R"(<inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1e-12"/></inertial>)",
          ""),
      "t.urdf", Quiet());
  EXPECT_LT(
      (m.links[0].inertial->inertia - 5e-4 * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
      1e-15);
  ASSERT_EQ(m.repairs.size(), 1u);
  EXPECT_EQ(m.repairs[0],
            "t.urdf:2: warning: link 'a' <inertial> <inertia>: near-singular inertia (eigenvalues "
            "1e-12, 1, 1) on a link of mass 5 kg; repaired with the inertia of a diagonal m * "
            "(0.01 m)^2 (no collision shape to compute it from): ixx 0.0005, iyy 0.0005, izz "
            "0.0005, ixy 0, ixz 0, iyz 0");
  EXPECT_EQ(
      LoadError(
          OneLink(
              R"(<inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1e-12"/></inertial>)",
              ""),
          Strict()),
      "t.urdf:2: error: link 'a' <inertial> <inertia>: inertia is near-singular (eigenvalues "
      "1e-12, 1, 1) (strict mode: not repaired)");
  // A thin rod (ratio 6e-6) and a well-formed tensor are kept as written.
  EXPECT_EQ(ClassifyInertia(Eigen::Vector3d(0.083, 0.083, 5e-7).asDiagonal()),
            InertiaProblem::kNone);
  EXPECT_EQ(ClassifyInertia(Eigen::Matrix3d::Zero()), InertiaProblem::kZero);
  EXPECT_EQ(ClassifyInertia(Eigen::Vector3d(-1, 1, 3).asDiagonal()), InertiaProblem::kNotPositive);
}

TEST(InertiaRepairTest, CapsuleAndCylinderFormulas) {
  Collision cyl;
  cyl.geometry.type = GeometryType::kCylinder;
  cyl.geometry.radius = 0.1;
  cyl.geometry.length = 1.0;
  const Eigen::Matrix3d ic = EstimateInertia(2.0, Eigen::Isometry3d::Identity(), {cyl}).inertia;
  EXPECT_NEAR(ic(0, 0), 2.0 * (3 * 0.01 + 1.0) / 12, 1e-12);
  EXPECT_NEAR(ic(2, 2), 2.0 * 0.01 / 2, 1e-12);
  // A capsule of zero length is a sphere.
  Collision cap;
  cap.geometry.type = GeometryType::kCapsule;
  cap.geometry.radius = 0.2;
  cap.geometry.length = 0.0;
  const Eigen::Matrix3d is = EstimateInertia(1.0, Eigen::Isometry3d::Identity(), {cap}).inertia;
  EXPECT_NEAR(is(0, 0), 0.4 * 0.04, 1e-12);
  EXPECT_NEAR(is(2, 2), 0.4 * 0.04, 1e-12);
}

TEST(LeniencyTest, RobotWithoutNameTakesTheFileStem) {
  const RobotModel m =
      LoadRobotFromString("<robot>\n  <link name=\"a\"/>\n</robot>\n", "/x/my_robot.urdf", Quiet());
  EXPECT_EQ(m.name, "my_robot");
  ASSERT_EQ(m.repairs.size(), 1u);
  EXPECT_EQ(m.repairs[0],
            "/x/my_robot.urdf:1: warning: <robot>: no 'name'; the robot is named "
            "after the file: 'my_robot'");
  EXPECT_EQ(LoadError("<robot name=\"\">\n  <link name=\"a\"/>\n</robot>\n", Strict()),
            "t.urdf:1: error: <robot>: empty attribute 'name' (strict mode)");
}

TEST(LeniencyTest, SeveralShapesInOneVisualAreAllKept) {
  const RobotModel m = LoadRobotFromString(
      R"(<robot name="r">
  <link name="a"><visual><origin xyz="0 0 1"/><geometry><sphere radius="1"/><box size="1 2 3"/></geometry><material name="red"><color rgba="1 0 0 1"/></material></visual></link>
</robot>)",
      "t.urdf", Quiet());
  ASSERT_EQ(m.links[0].visuals.size(), 2u);
  EXPECT_EQ(m.links[0].visuals[0].geometry.type, GeometryType::kSphere);
  EXPECT_EQ(m.links[0].visuals[1].geometry.type, GeometryType::kBox);
  EXPECT_DOUBLE_EQ(m.links[0].visuals[1].origin.translation().z(), 1.0);
  EXPECT_DOUBLE_EQ(m.links[0].visuals[1].rgba[1], 0.0);
  ASSERT_EQ(m.repairs.size(), 1u);
  EXPECT_EQ(m.repairs[0],
            "t.urdf:2: warning: link 'a' <visual> <geometry>: 2 shapes in one "
            "<geometry> (URDF allows one); each is kept as its own element with "
            "the same origin");
  // A <material> misplaced inside <geometry> (racecar.urdf) is ignored with a warning.
  const RobotModel r = LoadRobotFromString(
      R"(<robot name="r">
  <link name="a"><visual><geometry><sphere radius="1"/><material name="m"/></geometry></visual></link>
</robot>)",
      "t.urdf", Quiet());
  EXPECT_EQ(r.links[0].visuals.size(), 1u);
  EXPECT_EQ(r.warnings, (std::vector<std::string>{"t.urdf:2: warning: <geometry> <material> is not "
                                                  "supported and was ignored"}));
}

TEST(LeniencyTest, IdenticalDuplicateMaterialIsAccepted) {
  const RobotModel m = LoadRobotFromString(
      R"(<robot name="r">
  <material name="m"><color rgba="1 0 0 1"/></material>
  <material name="m"><color rgba="1 0 0 1"/></material>
  <link name="a"/>
</robot>)",
      "t.urdf", Quiet());
  EXPECT_EQ(m.repairs, (std::vector<std::string>{"t.urdf:3: warning: material 'm': material 'm' "
                                                 "defined twice, identically; the copy is "
                                                 "ignored"}));
}

TEST(LeniencyTest, XacroLeftInTheFileIsAnErrorWithAHint) {
  EXPECT_EQ(LoadError(R"X(<robot name="r">
  <link name="a"><inertial><mass value="$(optenv MASS 1)"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>)X"),
            "t.urdf:2: error: link 'a' <inertial> <mass>: attribute 'value' = '$(optenv MASS 1)' "
            "is not a finite number; this is xacro syntax, not URDF: the file needs xacro first "
            "(xacro robot.urdf.xacro > robot.urdf)");
  EXPECT_EQ(LoadError(R"X(<robot name="r">
  <link name="a"><visual><geometry><mesh filename="package://$(arg pkg)/m.stl"/></geometry></visual></link>
</robot>)X"),
            "t.urdf:2: error: link 'a' <visual> <mesh>: filename 'package://$(arg pkg)/m.stl'; "
            "this is xacro syntax, not URDF: the file needs xacro first (xacro robot.urdf.xacro "
            "> robot.urdf)");
  EXPECT_EQ(LoadError(R"X(<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="r" value="1"/>
  <link name="a"/>
</robot>)X"),
            "t.urdf:2: error: <xacro:property>: <xacro:property> is xacro, not URDF: the file "
            "needs xacro first (xacro robot.urdf.xacro > robot.urdf)");
}

}  // namespace
}  // namespace brhpo

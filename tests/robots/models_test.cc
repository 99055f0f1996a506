// The shipped robot models against the numbers of released-code.md (sections 1, 3, 4).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "robots/loader/robot_model.h"
#include "robots/loader/simulation_check.h"
#include "robots/loader/urdf_loader.h"

namespace brhpo {
namespace {

const std::string kModels = BRHPO_SOURCE_DIR "/robots/models/";
constexpr double kDeg = std::numbers::pi / 180.0;

RobotModel LoadModel(const std::string& rel) {
  RobotModel model = LoadRobot(kModels + rel);
  EXPECT_TRUE(model.warnings.empty()) << model.warnings.front();
  const SimulationCheck check = CheckSimulation(model);
  EXPECT_TRUE(check.ok) << (check.reasons.empty() ? "" : check.reasons.front());
  return model;
}

std::vector<std::string> MovableJointNames(const RobotModel& model) {
  std::vector<std::string> names;
  for (int j : model.MovableJoints()) names.push_back(model.joints[j].name);
  return names;
}

std::vector<std::string> ActuatorJointNames(const RobotModel& model) {
  std::vector<std::string> names;
  for (const Actuator& a : model.actuators) names.push_back(model.joints[a.joint].name);
  return names;
}

TEST(AntModelTest, MassesAndInertiasAreTheMuJoCoOnes) {
  const RobotModel ant = LoadModel("ant/ant.urdf");
  EXPECT_EQ(ant.name, "ant");
  EXPECT_TRUE(ant.floating_base);
  EXPECT_EQ(ant.links[ant.root_link].name, "torso");
  EXPECT_NEAR(ant.TotalMass(), 0.91088, 5e-6);
  ASSERT_EQ(ant.links.size(), 13u);

  const Link& torso = ant.links[ant.FindLink("torso")];
  ASSERT_TRUE(torso.inertial);
  EXPECT_NEAR(torso.inertial->mass, 0.327249, 1e-6);
  EXPECT_NEAR(torso.inertial->inertia(0, 0), 0.008181, 1e-6);
  ASSERT_EQ(torso.collisions.size(), 1u);
  EXPECT_EQ(torso.collisions[0].geometry.type, GeometryType::kSphere);
  EXPECT_DOUBLE_EQ(torso.collisions[0].geometry.radius, 0.25);
  // The torso's visual is a real mesh file read by assimp: an icosphere scaled to r = 0.25.
  ASSERT_EQ(torso.visuals.size(), 1u);
  const Geometry& mesh = torso.visuals[0].geometry;
  ASSERT_EQ(mesh.type, GeometryType::kMesh);
  ASSERT_TRUE(mesh.mesh);
  EXPECT_EQ(mesh.mesh->vertices.size(), 162u);
  EXPECT_EQ(mesh.mesh->indices.size(), 3u * 320u);
  for (const Eigen::Vector3d& v : mesh.mesh->vertices) EXPECT_NEAR(v.norm(), 0.25, 1e-6);

  for (int leg = 1; leg <= 4; ++leg) {
    const std::string n = std::to_string(leg);
    const Link& aux = ant.links[ant.FindLink("aux_" + n)];
    const Link& foot = ant.links[ant.joints[ant.FindJoint("ankle_" + n)].child_link];
    ASSERT_TRUE(aux.inertial && foot.inertial);
    EXPECT_NEAR(aux.inertial->mass, 0.0391578, 1e-7);
    EXPECT_NEAR(foot.inertial->mass, 0.0675922, 1e-7);
    // Principal inertias (the inertial frame is the capsule's own frame).
    EXPECT_NEAR(aux.inertial->inertia(0, 0), 0.000568, 5e-7);
    EXPECT_NEAR(aux.inertial->inertia(2, 2), 0.0001184, 5e-8);
    EXPECT_NEAR(foot.inertial->inertia(0, 0), 0.002675, 5e-7);
    EXPECT_NEAR(foot.inertial->inertia(2, 2), 0.0002094, 5e-8);
    ASSERT_EQ(foot.collisions.size(), 1u);
    EXPECT_EQ(foot.collisions[0].geometry.type, GeometryType::kCapsule);
    EXPECT_DOUBLE_EQ(foot.collisions[0].geometry.radius, 0.08);
    EXPECT_NEAR(foot.collisions[0].geometry.length, 0.4 * std::sqrt(2.0), 1e-9);
    // The capsule's axis (z of its frame) runs along the leg, away from the torso.
    const Eigen::Vector3d axis = foot.collisions[0].origin.linear().col(2);
    const Eigen::Vector3d centre = foot.collisions[0].origin.translation();
    EXPECT_NEAR(std::abs(axis.dot(centre.normalized())), 1.0, 1e-9);
    EXPECT_NEAR(centre.norm(), 0.2 * std::sqrt(2.0), 1e-9);
  }
  EXPECT_NEAR(ant.initial_base_pose.translation().z(), 0.75, 0);
}

TEST(AntModelTest, JointsInObservationOrderActuatorsInActionOrder) {
  const RobotModel ant = LoadModel("ant/ant.urdf");
  EXPECT_EQ(MovableJointNames(ant),
            (std::vector<std::string>{"hip_1", "ankle_1", "hip_2", "ankle_2", "hip_3", "ankle_3",
                                      "hip_4", "ankle_4"}));
  EXPECT_EQ(ActuatorJointNames(ant),
            (std::vector<std::string>{"hip_4", "ankle_4", "hip_1", "ankle_1", "hip_2", "ankle_2",
                                      "hip_3", "ankle_3"}));
  struct Expected {
    const char* name;
    Eigen::Vector3d axis;
    double lower_deg, upper_deg;
  };
  const double s = std::sqrt(0.5);
  const Expected expected[] = {
      {"hip_1", {0, 0, 1}, -30, 30}, {"ankle_1", {-s, s, 0}, 30, 70},
      {"hip_2", {0, 0, 1}, -30, 30}, {"ankle_2", {s, s, 0}, -70, -30},
      {"hip_3", {0, 0, 1}, -30, 30}, {"ankle_3", {-s, s, 0}, -70, -30},
      {"hip_4", {0, 0, 1}, -30, 30}, {"ankle_4", {s, s, 0}, 30, 70},
  };
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.name);
    const Joint& j = ant.joints[ant.FindJoint(e.name)];
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_TRUE(j.axis.isApprox(e.axis, 1e-12));
    EXPECT_TRUE(j.limited);
    EXPECT_NEAR(j.lower, e.lower_deg * kDeg, 1e-12);
    EXPECT_NEAR(j.upper, e.upper_deg * kDeg, 1e-12);
    EXPECT_EQ(j.effort, 30.0);
    EXPECT_EQ(j.damping, 1.0);
    EXPECT_EQ(j.armature, 1.0);
    EXPECT_EQ(j.friction, 0.0);
    EXPECT_EQ(j.initial_position, 0.0);
  }
  for (const Actuator& a : ant.actuators) EXPECT_EQ(a.effort, 30.0);
  // Joint anchors: the hip at 0.2 * (sx, sy) from the torso, the ankle a further 0.2 * (sx, sy).
  const Joint& hip2 = ant.joints[ant.FindJoint("hip_2")];
  const Joint& ankle2 = ant.joints[ant.FindJoint("ankle_2")];
  EXPECT_TRUE(hip2.origin.translation().isApprox(Eigen::Vector3d(-0.2, 0.2, 0)));
  EXPECT_TRUE(ankle2.origin.translation().isApprox(Eigen::Vector3d(-0.2, 0.2, 0)));
  EXPECT_TRUE(hip2.origin.linear().isIdentity());
}

}  // namespace
}  // namespace brhpo

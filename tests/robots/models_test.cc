// The shipped robot models against the numbers of docs/tasks.md, "The original environments".
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/rng.h"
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

// World pose of `link` for joint positions q (indexed by joint), composed from the model's
// joint origins and axes: T = prod over the path of origin * motion(axis, q).
Eigen::Isometry3d LinkPose(const RobotModel& model, int link, const std::vector<double>& q) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  while (model.links[link].parent_joint >= 0) {
    const int j = model.links[link].parent_joint;
    const Joint& joint = model.joints[j];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.type == JointType::kRevolute || joint.type == JointType::kContinuous) {
      motion.linear() = Eigen::AngleAxisd(q[j], joint.axis).toRotationMatrix();
    } else if (joint.type == JointType::kPrismatic) {
      motion.translation() = q[j] * joint.axis;
    }
    pose = joint.origin * motion * pose;
    link = joint.parent_link;
  }
  return pose;
}

// docs/tasks.md, "The original Reacher3D": Reacher3D's analytic end-effector position from the
// first six joint angles (the wrist roll does not move it). Each forearm/gripper segment turns the
// pointing direction by its flex angle about an axis set by the preceding roll.
Eigen::Vector3d ReacherAnalyticEE(const double t[7]) {
  Eigen::Vector3d dir(std::cos(t[1]) * std::cos(t[0]), std::cos(t[1]) * std::sin(t[0]),
                      -std::sin(t[1]));
  Eigen::Vector3d side(-std::sin(t[0]), std::cos(t[0]), 0.0);
  Eigen::Vector3d end(0.1 * std::cos(t[0]) + 0.4 * std::cos(t[0]) * std::cos(t[1]),
                      0.1 * std::sin(t[0]) + 0.4 * std::sin(t[0]) * std::cos(t[1]) - 0.188,
                      -0.4 * std::sin(t[1]));
  const double segment[2][3] = {{0.321, t[3], t[2]}, {0.16828, t[5], t[4]}};  // length, flex, roll
  for (const auto& s : segment) {
    const double length = s[0], flex = s[1], roll = s[2];
    const Eigen::Vector3d normal = dir.cross(side);
    const Eigen::Vector3d new_dir = std::cos(flex) * dir + std::sin(flex) * std::sin(roll) * side -
                                    std::sin(flex) * std::cos(roll) * normal;
    Eigen::Vector3d new_side = new_dir.cross(dir);
    if (new_side.norm() < 1e-30) new_side = side;
    side = new_side.normalized();
    dir = new_dir;
    end += length * dir;
  }
  return end;
}

TEST(ArmModelTest, ChainMassesAndLimitsOfReacher3D) {
  const RobotModel arm = LoadModel("arm/arm.urdf");
  EXPECT_FALSE(arm.floating_base);
  EXPECT_EQ(arm.links[arm.root_link].name, "world");
  EXPECT_NEAR(arm.TotalMass(), 46.19, 0.01);
  const std::vector<std::string> joints = {"r_shoulder_pan_joint",   "r_shoulder_lift_joint",
                                           "r_upper_arm_roll_joint", "r_elbow_flex_joint",
                                           "r_forearm_roll_joint",   "r_wrist_flex_joint",
                                           "r_wrist_roll_joint"};
  EXPECT_EQ(MovableJointNames(arm), joints);
  EXPECT_EQ(ActuatorJointNames(arm), joints);
  const double lower[] = {-2.2854, -0.5236, -3.9, -2.3213, 0, -2.094, 0};
  const double upper[] = {1.714602, 1.3963, 0.8, 0, 0, 0, 0};
  const double damping[] = {10, 10, 0.1, 1.0, 0.1, 0.1, 0.1};
  for (size_t i = 0; i < joints.size(); ++i) {
    SCOPED_TRACE(joints[i]);
    const Joint& j = arm.joints[arm.FindJoint(joints[i])];
    const bool unlimited = i == 4 || i == 6;  // forearm roll and wrist roll
    EXPECT_EQ(j.type, unlimited ? JointType::kContinuous : JointType::kRevolute);
    EXPECT_EQ(j.limited, !unlimited);
    if (!unlimited) {
      EXPECT_DOUBLE_EQ(j.lower, lower[i]);
      EXPECT_DOUBLE_EQ(j.upper, upper[i]);
    }
    EXPECT_EQ(j.damping, damping[i]);
    EXPECT_EQ(j.armature, 0.04);
    EXPECT_EQ(j.effort, 20.0);
  }
  const struct {
    const char* link;
    double mass;
  } masses[] = {{"r_shoulder_pan_link", 24.31},     {"r_shoulder_lift_link", 10.47},
                {"r_upper_arm_roll_link", 0.285},   {"r_upper_arm_link", 5.429},
                {"r_elbow_flex_link", 1.357},       {"r_forearm_roll_link", 0.285},
                {"r_forearm_link", 3.045},          {"r_wrist_flex_link", 0.0168},
                {"r_wrist_roll_link", 0.0168},      {"r_gripper_palm_link", 0.838},
                {"r_gripper_l_finger_link", 0.0329}};
  for (const auto& m : masses) {
    SCOPED_TRACE(m.link);
    const int l = arm.FindLink(m.link);
    ASSERT_GE(l, 0);
    ASSERT_TRUE(arm.links[l].inertial);
    EXPECT_NEAR(arm.links[l].inertial->mass, m.mass,
                0.0006 + 3e-4 * m.mass);  // spec: 4 digits, cut
    // Reacher3D has no contacts at all (contype 0 everywhere).
    EXPECT_TRUE(arm.links[l].collisions.empty());
  }
}

TEST(ArmModelTest, ForwardKinematicsMatchesTheAnalyticFormula) {
  const RobotModel arm = LoadModel("arm/arm.urdf");
  const int ee = arm.FindLink("end_effector");
  ASSERT_GE(ee, 0);
  const std::vector<int> movable = arm.MovableJoints();
  ASSERT_EQ(movable.size(), 7u);
  std::vector<double> q(arm.joints.size(), 0.0);
  // The zero pose: the arm straight along +x.
  const Eigen::Vector3d zero = LinkPose(arm, ee, q).translation();
  EXPECT_NEAR(zero.x(), 0.98928, 1e-12);
  EXPECT_NEAR(zero.y(), -0.188, 1e-12);
  EXPECT_NEAR(zero.z(), 0.0, 1e-12);
  // Random poses inside the joint ranges (unlimited rolls in [-pi, pi]).
  Rng rng(20240612);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    double theta[7];
    for (int i = 0; i < 7; ++i) {
      const Joint& j = arm.joints[movable[i]];
      theta[i] = j.limited ? rng.Uniform(j.lower, j.upper)
                           : rng.Uniform(-std::numbers::pi, std::numbers::pi);
      q[movable[i]] = theta[i];
    }
    const Eigen::Vector3d ours = LinkPose(arm, ee, q).translation();
    const Eigen::Vector3d analytic = ReacherAnalyticEE(theta);
    worst = std::max(worst, (ours - analytic).norm());
    // The end effector is the midpoint of the two finger-tip-link origins.
    const Eigen::Vector3d tips =
        0.5 * (LinkPose(arm, arm.FindLink("r_gripper_l_finger_tip_link"), q).translation() +
               LinkPose(arm, arm.FindLink("r_gripper_r_finger_tip_link"), q).translation());
    EXPECT_NEAR((tips - ours).norm(), 0.0, 1e-12);
  }
  EXPECT_LT(worst, 1e-9);
  // The wrist roll alone never moves the end effector.
  std::vector<double> roll(arm.joints.size(), 0.0);
  roll[arm.FindJoint("r_wrist_roll_joint")] = 1.3;
  EXPECT_NEAR((LinkPose(arm, ee, roll).translation() - zero).norm(), 0.0, 1e-12);
}

TEST(PusherArmModelTest, BaseRangesTipAndMasses) {
  const RobotModel pusher = LoadModel("pusher_arm/pusher_arm.urdf");
  EXPECT_FALSE(pusher.floating_base);
  const Joint& pan = pusher.joints[pusher.FindJoint("r_shoulder_pan_joint")];
  EXPECT_TRUE(pan.origin.translation().isApprox(Eigen::Vector3d(0, -0.6, 0)));
  const std::vector<int> movable = pusher.MovableJoints();
  ASSERT_EQ(movable.size(), 7u);
  const double lower[] = {-2.2854, -0.5236, -1.5, -2.3213, -1.5, -1.094, -1.5};
  const double upper[] = {2.0, 1.3963, 1.7, 0, 1.5, 0, 1.5};
  const double damping[] = {1.0, 1.0, 0.1, 0.1, 0.1, 0.1, 0.1};
  for (int i = 0; i < 7; ++i) {
    const Joint& j = pusher.joints[movable[i]];
    SCOPED_TRACE(j.name);
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_DOUBLE_EQ(j.lower, lower[i]);
    EXPECT_DOUBLE_EQ(j.upper, upper[i]);
    EXPECT_EQ(j.damping, damping[i]);
    EXPECT_EQ(j.armature, 0.04);
    EXPECT_EQ(j.effort, 2.0);
  }
  ASSERT_EQ(pusher.actuators.size(), 7u);
  for (const Actuator& a : pusher.actuators) EXPECT_EQ(a.effort, 2.0);
  const struct {
    const char* link;
    double mass;
  } masses[] = {{"r_shoulder_pan_link", 7.294},    {"r_shoulder_lift_link", 3.142},
                {"r_upper_arm_roll_link", 0.0855}, {"r_upper_arm_link", 1.629},
                {"r_elbow_flex_link", 0.407},      {"r_forearm_roll_link", 0.0855},
                {"r_forearm_link", 0.843},         {"r_wrist_flex_link", 0.0050},
                {"r_wrist_roll_link", 0.181},      {"tips_arm", 0.0025}};
  double total = 0.0;
  for (const auto& m : masses) {
    SCOPED_TRACE(m.link);
    const int l = pusher.FindLink(m.link);
    ASSERT_GE(l, 0);
    ASSERT_TRUE(pusher.links[l].inertial);
    EXPECT_NEAR(pusher.links[l].inertial->mass, m.mass, 0.0006);
    total += pusher.links[l].inertial->mass;
  }
  EXPECT_NEAR(pusher.TotalMass(), total, 1e-12);  // no other mass in the model
  // The U-shaped tip: three capsules of r 0.02, the only colliding geometry of the arm.
  int colliders = 0;
  for (const Link& link : pusher.links) colliders += static_cast<int>(link.collisions.size());
  EXPECT_EQ(colliders, 3);
  const Link& roll = pusher.links[pusher.FindLink("r_wrist_roll_link")];
  ASSERT_EQ(roll.collisions.size(), 3u);
  const Eigen::Vector3d centres[] = {{0, 0, 0}, {0.05, -0.1, 0}, {0.05, 0.1, 0}};
  const double lengths[] = {0.2, 0.1, 0.1};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(roll.collisions[i].geometry.type, GeometryType::kCapsule);
    EXPECT_DOUBLE_EQ(roll.collisions[i].geometry.radius, 0.02);
    EXPECT_NEAR(roll.collisions[i].geometry.length, lengths[i], 1e-12);
    EXPECT_TRUE(roll.collisions[i].origin.translation().isApprox(centres[i], 1e-12) ||
                (roll.collisions[i].origin.translation() - centres[i]).norm() < 1e-12);
  }
  // The tip (tips_arm centre of mass) sits 0.1 ahead of the wrist: at the zero pose,
  // x = 0.1 + 0.4 + 0.321 + 0.1.
  const Link& tips = pusher.links[pusher.FindLink("tips_arm")];
  EXPECT_TRUE(tips.inertial->origin.translation().isApprox(Eigen::Vector3d(0.1, 0, 0), 1e-12));
  std::vector<double> q(pusher.joints.size(), 0.0);
  EXPECT_TRUE(LinkPose(pusher, pusher.FindLink("end_effector"), q)
                  .translation()
                  .isApprox(Eigen::Vector3d(0.921, -0.6, 0), 1e-12));
}

TEST(HumanoidModelTest, SeventeenHingesWithMuJoCoMassesAndActionOrder) {
  const RobotModel h = LoadModel("humanoid/humanoid.urdf");
  EXPECT_TRUE(h.floating_base);
  EXPECT_EQ(h.links[h.root_link].name, "torso");
  EXPECT_NEAR(h.initial_base_pose.translation().z(), 1.4, 0);
  // Body masses of MuJoCo's compiled humanoid (body_mass, density 1000).
  const struct {
    const char* link;
    double mass;
  } masses[] = {{"torso", 8.907463},
                {"lwaist", 2.26194671},
                {"pelvis", 6.61619411},
                {"right_thigh", 4.75175093},
                {"right_shin", 2.75569617},
                {"right_foot", 1.76714587},
                {"left_thigh", 4.75175093},
                {"left_shin", 2.75569617},
                {"left_foot", 1.76714587},
                {"right_upper_arm", 1.66108048},
                {"right_lower_arm", 1.22954018},
                {"left_upper_arm", 1.66108048},
                {"left_lower_arm", 1.22954018}};
  double bodies = 0.0;
  for (const auto& m : masses) {
    SCOPED_TRACE(m.link);
    const int l = h.FindLink(m.link);
    ASSERT_GE(l, 0);
    EXPECT_NEAR(h.links[l].inertial->mass, m.mass, 1e-6);
    bodies += m.mass;
  }
  // Seven 10 g frames sit between the hinges that share a MuJoCo body (robots/README.md).
  EXPECT_NEAR(h.TotalMass(), bodies + 7 * 0.01, 1e-6);
  const std::vector<std::string> action_order = {
      "abdomen_y",      "abdomen_z",       "abdomen_x",       "right_hip_x", "right_hip_z",
      "right_hip_y",    "right_knee",      "left_hip_x",      "left_hip_z",  "left_hip_y",
      "left_knee",      "right_shoulder1", "right_shoulder2", "right_elbow", "left_shoulder1",
      "left_shoulder2", "left_elbow"};
  EXPECT_EQ(ActuatorJointNames(h), action_order);
  EXPECT_EQ(h.MovableJoints().size(), 17u);
  const double efforts[] = {40, 40, 40, 40, 40, 120, 80, 40, 40, 120, 80, 10, 10, 10, 10, 10, 10};
  for (size_t i = 0; i < h.actuators.size(); ++i) EXPECT_EQ(h.actuators[i].effort, efforts[i]);
  const Joint& knee = h.joints[h.FindJoint("right_knee")];
  EXPECT_NEAR(knee.lower, -160 * kDeg, 1e-12);
  EXPECT_NEAR(knee.upper, -2 * kDeg, 1e-12);
  EXPECT_TRUE(knee.axis.isApprox(Eigen::Vector3d(0, -1, 0)));
  const Joint& shoulder = h.joints[h.FindJoint("left_shoulder1")];
  EXPECT_TRUE(shoulder.axis.isApprox(Eigen::Vector3d(2, -1, 1).normalized()));
  EXPECT_NEAR(shoulder.lower, -60 * kDeg, 1e-12);
  EXPECT_NEAR(shoulder.upper, 85 * kDeg, 1e-12);
  EXPECT_EQ(h.joints[h.FindJoint("abdomen_y")].damping, 5.0);
  EXPECT_EQ(h.joints[h.FindJoint("abdomen_y")].armature, 0.02);
  // At the zero pose with the torso at 1.4 m, a foot sphere centre is at
  // z = 1.4 - 0.26 - 0.165 - 0.04 - 0.403 - 0.45 + 0.1 = 0.182 m (sphere radius 0.075).
  std::vector<double> q(h.joints.size(), 0.0);
  const int foot = h.FindLink("right_foot");
  const Eigen::Vector3d centre =
      (h.initial_base_pose * LinkPose(h, foot, q) * h.links[foot].collisions[0].origin)
          .translation();
  EXPECT_NEAR(centre.z(), 0.182,
              0.002);  // the lwaist/pelvis tilt (quat 1 0 -0.002 0) moves it a little
  EXPECT_NEAR(centre.y(), -0.09, 1e-9);
}

TEST(PointModelTest, BallOnTwoSlidesWithForceMotors) {
  const RobotModel p = LoadModel("point/point.urdf");
  EXPECT_FALSE(p.floating_base);
  EXPECT_EQ(MovableJointNames(p), (std::vector<std::string>{"slide_x", "slide_y"}));
  EXPECT_EQ(ActuatorJointNames(p), (std::vector<std::string>{"slide_x", "slide_y"}));
  for (const Actuator& a : p.actuators) EXPECT_EQ(a.effort, 5.0);
  const Joint& x = p.joints[p.FindJoint("slide_x")];
  EXPECT_EQ(x.type, JointType::kPrismatic);
  EXPECT_TRUE(x.axis.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_EQ(x.damping, 2.0);
  EXPECT_TRUE(p.joints[p.FindJoint("slide_y")].axis.isApprox(Eigen::Vector3d::UnitY()));
  const Link& ball = p.links[p.FindLink("ball")];
  EXPECT_EQ(ball.inertial->mass, 1.0);
  ASSERT_EQ(ball.collisions.size(), 1u);
  EXPECT_EQ(ball.collisions[0].geometry.type, GeometryType::kSphere);
  // The ball rests on the floor: centre at z = r.
  std::vector<double> q(p.joints.size(), 0.0);
  q[p.FindJoint("slide_x")] = 1.5;
  q[p.FindJoint("slide_y")] = -2.0;
  EXPECT_TRUE(LinkPose(p, p.FindLink("ball"), q)
                  .translation()
                  .isApprox(Eigen::Vector3d(1.5, -2.0, ball.collisions[0].geometry.radius)));
}

}  // namespace
}  // namespace brhpo

#include "tests/sim/physics/test_models.h"

#include <cmath>

namespace brhpo::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
double Deg(double d) { return d * kPi / 180.0; }

int AddLink(RobotModel* m, const std::string& name) {
  Link link;
  link.name = name;
  m->links.push_back(link);
  return int(m->links.size()) - 1;
}

// A capsule from the link origin to `tip` (link frame), density-5 MuJoCo mass and inertia.
void AddCapsule(RobotModel* m, int link, const Eigen::Vector3d& tip, double radius, double mass,
                const Eigen::Vector3d& principal) {
  const double length = tip.norm();
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  frame.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), tip / length).toRotationMatrix();
  frame.translation() = 0.5 * tip;
  Geometry g;
  g.type = GeometryType::kCapsule;
  g.radius = radius;
  g.length = length;
  Collision c;
  c.origin = frame;
  c.geometry = g;
  Visual v;
  v.origin = frame;
  v.geometry = g;
  v.rgba = Eigen::Vector4d(0.8, 0.6, 0.4, 1.0);
  Inertial in;
  in.mass = mass;
  in.origin = frame;
  in.inertia = principal.asDiagonal();
  m->links[link].collisions.push_back(c);
  m->links[link].visuals.push_back(v);
  m->links[link].inertial = in;
}

int AddJoint(RobotModel* m, const std::string& name, JointType type, int parent, int child,
             const Eigen::Vector3d& xyz, const Eigen::Vector3d& axis) {
  Joint j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  j.origin = Eigen::Isometry3d::Identity();
  j.origin.translation() = xyz;
  j.axis = axis.normalized();
  m->joints.push_back(j);
  const int index = int(m->joints.size()) - 1;
  m->links[child].parent_joint = index;
  m->links[parent].child_joints.push_back(index);
  return index;
}

}  // namespace

RobotModel MakeAntModel() {
  RobotModel m;
  m.name = "ant";
  m.floating_base = true;
  m.initial_base_pose = Eigen::Isometry3d::Identity();
  m.initial_base_pose.translation() = Eigen::Vector3d(0, 0, 0.75);
  const int torso = AddLink(&m, "torso");
  m.root_link = torso;
  {
    Geometry g;
    g.type = GeometryType::kSphere;
    g.radius = 0.25;
    Collision c;
    c.geometry = g;
    Visual v;
    v.geometry = g;
    v.rgba = Eigen::Vector4d(0.8, 0.6, 0.4, 1.0);
    Inertial in;
    in.mass = 0.327249234749;
    in.inertia = 0.00818123086872 * Eigen::Matrix3d::Identity();
    m.links[torso].collisions.push_back(c);
    m.links[torso].visuals.push_back(v);
    m.links[torso].inertial = in;
  }
  const Eigen::Vector3d kShort(0.000567966083193, 0.000567966083193, 0.00011844189806);
  const Eigen::Vector3d kLong(0.00267479066004, 0.00267479066004, 0.000209432140633);
  const double kShortMass = 0.0391577537285;
  const double kLongMass = 0.0675922045327;
  // Leg i: direction (sx, sy); ankle axis and range from docs/tasks.md, "The original ant".
  struct Leg {
    double sx, sy;
    Eigen::Vector3d ankle_axis;
    double lo, hi;  // degrees
  };
  const Leg legs[4] = {{1, 1, {-1, 1, 0}, 30, 70},
                       {-1, 1, {1, 1, 0}, -70, -30},
                       {-1, -1, {-1, 1, 0}, -70, -30},
                       {1, -1, {1, 1, 0}, 30, 70}};
  int hip_joint[4], ankle_joint[4];
  for (int i = 0; i < 4; ++i) {
    const std::string n = std::to_string(i + 1);
    const Eigen::Vector3d d(0.2 * legs[i].sx, 0.2 * legs[i].sy, 0.0);
    const int thigh = AddLink(&m, "leg_" + n);
    AddCapsule(&m, thigh, d, 0.08, kShortMass, kShort);
    AddJoint(&m, "leg_" + n + "_weld", JointType::kFixed, torso, thigh, Eigen::Vector3d::Zero(),
             Eigen::Vector3d::UnitX());
    const int aux = AddLink(&m, "aux_" + n);
    AddCapsule(&m, aux, d, 0.08, kShortMass, kShort);
    hip_joint[i] =
        AddJoint(&m, "hip_" + n, JointType::kRevolute, thigh, aux, d, Eigen::Vector3d::UnitZ());
    const int foot = AddLink(&m, "foot_" + n);
    AddCapsule(&m, foot, 2.0 * d, 0.08, kLongMass, kLong);
    ankle_joint[i] =
        AddJoint(&m, "ankle_" + n, JointType::kRevolute, aux, foot, d, legs[i].ankle_axis);
    for (int j : {hip_joint[i], ankle_joint[i]}) {
      Joint& joint = m.joints[j];
      joint.limited = true;
      joint.armature = 1.0;
      joint.damping = 1.0;
      joint.effort = 30.0;
    }
    m.joints[hip_joint[i]].lower = Deg(-30);
    m.joints[hip_joint[i]].upper = Deg(30);
    m.joints[ankle_joint[i]].lower = Deg(legs[i].lo);
    m.joints[ankle_joint[i]].upper = Deg(legs[i].hi);
  }
  // Action order: hip_4, ankle_4, hip_1, ankle_1, hip_2, ankle_2, hip_3, ankle_3.
  for (int i : {3, 0, 1, 2}) {
    for (int j : {hip_joint[i], ankle_joint[i]}) {
      m.actuators.push_back(Actuator{m.joints[j].name, j, 30.0});
    }
  }
  return m;
}

RobotModel MakeArmModel() {
  RobotModel m;
  m.name = "arm";
  m.floating_base = false;
  const int base = AddLink(&m, "base");
  m.root_link = base;
  {
    Inertial in;
    in.mass = 5.0;
    in.inertia = 0.05 * Eigen::Matrix3d::Identity();
    m.links[base].inertial = in;
  }
  const int l1 = AddLink(&m, "link_1");
  AddCapsule(&m, l1, Eigen::Vector3d(0.1, 0, 0), 0.05, 1.0, Eigen::Vector3d(0.002, 0.002, 0.001));
  const int l2 = AddLink(&m, "link_2");
  AddCapsule(&m, l2, Eigen::Vector3d(0.4, 0, 0), 0.05, 2.0, Eigen::Vector3d(0.03, 0.03, 0.002));
  const int l3 = AddLink(&m, "link_3");
  AddCapsule(&m, l3, Eigen::Vector3d(0.3, 0, 0), 0.04, 1.0, Eigen::Vector3d(0.01, 0.01, 0.001));
  const int j1 = AddJoint(&m, "pan", JointType::kRevolute, base, l1, Eigen::Vector3d::Zero(),
                          Eigen::Vector3d::UnitZ());
  const int j2 = AddJoint(&m, "lift", JointType::kRevolute, l1, l2, Eigen::Vector3d(0.1, 0, 0),
                          Eigen::Vector3d::UnitY());
  const int j3 = AddJoint(&m, "elbow", JointType::kRevolute, l2, l3, Eigen::Vector3d(0.4, 0, 0),
                          Eigen::Vector3d::UnitY());
  for (int j : {j1, j2, j3}) {
    Joint& joint = m.joints[j];
    joint.limited = true;
    joint.lower = -1.5;
    joint.upper = 1.5;
    joint.armature = 0.04;
    joint.damping = 1.0;
    joint.effort = 20.0;
    m.actuators.push_back(Actuator{joint.name, j, 20.0});
  }
  return m;
}

}  // namespace brhpo::test

// RobotModel: a validated robot description, loaded from URDF, as plain immutable data.
//
// This is the contract between robots/ (which builds it from files and knows nothing of
// Bullet) and sim/ (which builds a btMultiBody from it). Frames follow URDF: a joint's origin
// is the child link frame expressed in the parent link frame; inertial, visual and collision
// origins are expressed in their link frame. SI units, z up.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace brhpo {

// A triangle mesh loaded through assimp, scale applied, in the geometry's own frame.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;  // per vertex; may be empty
  std::vector<uint32_t> indices;         // 3 per triangle
  std::string source;                    // resolved file path
};

enum class GeometryType { kBox, kSphere, kCylinder, kCapsule, kMesh };

struct Geometry {
  GeometryType type = GeometryType::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents (URDF <box size>), m
  double radius = 0.0;                             // sphere, cylinder, capsule, m
  double length = 0.0;   // cylinder: full length; capsule: cylindrical part only; along z, m
  std::string mesh_uri;  // as written in the file
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  std::shared_ptr<const TriangleMesh> mesh;  // kMesh: loaded and scaled
};

struct Visual {
  std::string name;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // link from visual
  Geometry geometry;
  std::string material;
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};
};

struct Collision {
  std::string name;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // link from collision
  Geometry geometry;
};

struct Inertial {
  // kg, >= 0. 0 is a massless link as written (PyBullet's convention: a mass-0 root is a fixed,
  // static base); such an inertial adds nothing to its body and its inertia is not used.
  double mass = 0.0;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // link from centre-of-mass frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();         // about the COM, in that frame, kg m^2
  // True when `inertia` is not the file's: it was missing, zero or near-singular and the loader
  // replaced it (RobotModel::repairs says with what).
  bool inertia_repaired = false;
};

struct Link {
  std::string name;
  std::optional<Inertial> inertial;  // absent (or mass 0): massless (a frame on a fixed joint)
  std::vector<Visual> visuals;
  std::vector<Collision> collisions;
  int parent_joint = -1;  // index into RobotModel::joints; -1 for the root
  std::vector<int> child_joints;
};

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed, kFloating };

// The URDF spelling of a joint type ("revolute", "continuous", ...), for reports and messages.
const char* JointTypeName(JointType type);

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  // index into RobotModel::links
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent link from child link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit, in the child (joint) frame
  bool limited = false;           // revolute and prismatic with <limit lower upper>
  double lower = 0.0;             // rad or m
  double upper = 0.0;             // rad or m
  double effort = 0.0;            // N m or N; 0 = not actuated
  double velocity = 0.0;          // rad/s or m/s; 0 = unlimited
  double damping = 0.0;           // N m s/rad or N s/m
  double friction = 0.0;          // N m or N
  double armature = 0.0;          // rotor inertia, kg m^2 or kg (see robots/README.md)
  double initial_position = 0.0;  // rad or m, the pose at reset
};

// One actuated degree of freedom: a torque (or force) motor on a joint.
struct Actuator {
  std::string name;
  int joint = -1;       // index into RobotModel::joints
  double effort = 0.0;  // |command| limit, N m or N (the action box is [-effort, effort])
};

struct RobotModel {
  std::string name;
  std::string source_file;  // the URDF path it was loaded from
  std::vector<Link> links;  // links[root_link] is the root
  std::vector<Joint> joints;
  std::vector<Actuator> actuators;  // in action order
  int root_link = 0;
  bool floating_base = false;         // true: the root moves freely (6 DOF)
  std::vector<std::string> warnings;  // unsupported tags, repairs, leniencies met while loading
  // The subset of `warnings` that changed the file's meaning to make it usable: repaired
  // inertias, a robot name taken from the file stem, extra shapes kept, duplicate materials.
  std::vector<std::string> repairs;
  // Why the base is fixed or floating, one sentence (e.g. "the root link 'lbr_iiwa_link_0' has
  // mass 0 (PyBullet's static-base convention)").
  std::string base_reason;
  // World from root link at reset (<brhpo:initial_base xyz rpy>, robots/README.md); identity
  // when the file does not say. For a fixed base this is where the root is welded to the world.
  Eigen::Isometry3d initial_base_pose = Eigen::Isometry3d::Identity();

  int FindLink(const std::string& name) const;   // -1 if absent
  int FindJoint(const std::string& name) const;  // -1 if absent
  double TotalMass() const;                      // sum of all inertial masses, kg
  // The link named `name`, or -1. Every link is a frame, also one merged into its parent body by
  // a fixed joint (an end effector, a camera mount): sim reports its pose.
  int FindFrame(const std::string& name) const { return FindLink(name); }

  // Indices of the joints that are not fixed, in model (file) order.
  std::vector<int> MovableJoints() const;
  // Links welded to `link` through fixed joints (including `link`), in model order.
  std::vector<int> WeldedGroup(int link) const;
};

}  // namespace brhpo

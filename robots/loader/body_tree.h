// MergeFixedJoints: the rigid bodies a physics engine moves, made by merging every link welded by a
// fixed joint into its parent's body (PyBullet's URDF_MERGE_FIXED_LINKS, MuJoCo's fused bodies).
//
// A body is a link reached from its parent by a moving joint (or the root), together with every
// link welded to it. Its mass is the sum of its links' masses (an inertial of mass 0 adds
// nothing); its centre of mass is their mass-weighted mean; its inertia is the sum of each
// link's inertia rotated into the body's root link frame and moved to the common centre of mass
// (parallel-axis theorem). Colliders and visuals stay on their links: a link's pose in its body
// is root_from_link, so names of merged links stay addressable as frames.
//
// Bodies come parents first, in depth-first preorder over the links' child joints (the order sim
// numbers Bullet links); body 0 holds the root. Never throws for a model LoadRobot returned;
// throws brhpo::Error for a malformed model (a cycle, a link not connected to the root).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "robots/loader/robot_model.h"

namespace brhpo {

struct RigidBody {
  int root_link = -1;      // model link whose frame is the body frame
  int parent_body = -1;    // -1 for body 0
  int joint = -1;          // moving model joint into this body; -1 for body 0
  std::vector<int> links;  // model links merged into this body, in model order
  double mass = 0.0;       // kg; 0 when no link of the body has mass
  // Body frame (root link) from the centre-of-mass frame, principal axes (right-handed).
  Eigen::Isometry3d root_from_com = Eigen::Isometry3d::Identity();
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();  // kg m^2, ascending
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM, root link axes, kg m^2
};

struct BodyTree {
  std::vector<RigidBody> bodies;                  // parents first; bodies[0] holds the root
  std::vector<int> link_body;                     // per model link: its body
  std::vector<Eigen::Isometry3d> root_from_link;  // per model link: body root link from link
};

BodyTree MergeFixedJoints(const RobotModel& model);

}  // namespace brhpo

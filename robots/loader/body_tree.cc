#include "robots/loader/body_tree.h"

#include <Eigen/Eigenvalues>
#include <string>

#include "common/error.h"

namespace brhpo {

BodyTree MergeFixedJoints(const RobotModel& m) {
  const std::string where = m.source_file.empty() ? m.name : m.source_file;
  auto fail = [&](const std::string& field, const std::string& message) {
    return Error(Location{where, 0, 0, field}, message);
  };
  const int num_links = static_cast<int>(m.links.size());
  if (num_links == 0) throw fail("robot", "the model has no links");
  if (m.root_link < 0 || m.root_link >= num_links) throw fail("robot", "root link out of range");

  BodyTree tree;
  tree.link_body.assign(num_links, -1);
  tree.root_from_link.assign(num_links, Eigen::Isometry3d::Identity());

  // Group links into bodies, parents before children (depth-first preorder with a stack).
  struct Item {
    int link;
    int body;
  };
  std::vector<Item> stack;
  tree.bodies.push_back(RigidBody{});
  tree.bodies[0].root_link = m.root_link;
  tree.link_body[m.root_link] = 0;
  stack.push_back({m.root_link, 0});
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    // A body is numbered when its parent body is expanded, so parents come first.
    for (const int ji : m.links[item.link].child_joints) {
      const Joint& j = m.joints[ji];
      const int child = j.child_link;
      if (child < 0 || child >= num_links)
        throw fail("joint '" + j.name + "'", "links out of range");
      if (tree.link_body[child] != -1)
        throw fail("joint '" + j.name + "'", "the links form a cycle");
      if (j.type == JointType::kFixed) {
        tree.link_body[child] = item.body;
        tree.root_from_link[child] = tree.root_from_link[item.link] * j.origin;
      } else {
        RigidBody body;
        body.root_link = child;
        body.joint = ji;
        body.parent_body = item.body;
        tree.link_body[child] = static_cast<int>(tree.bodies.size());
        tree.bodies.push_back(std::move(body));
      }
      stack.push_back({child, tree.link_body[child]});
    }
  }
  for (int l = 0; l < num_links; ++l) {
    if (tree.link_body[l] == -1) {
      throw fail("link '" + m.links[l].name + "'", "is not connected to the root link");
    }
    tree.bodies[tree.link_body[l]].links.push_back(l);
  }

  // Mass properties of each body in its root link frame: mass, centre of mass, then the
  // inertias rotated into that frame and moved to the common centre (parallel-axis theorem).
  auto has_mass = [&](int l) { return m.links[l].inertial && m.links[l].inertial->mass > 0.0; };
  for (RigidBody& body : tree.bodies) {
    double mass = 0.0;
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
    for (int l : body.links) {
      if (!has_mass(l)) continue;
      const Inertial& in = *m.links[l].inertial;
      mass += in.mass;
      first_moment += in.mass * (tree.root_from_link[l] * in.origin).translation();
    }
    body.mass = mass;
    if (!(mass > 0.0)) continue;
    const Eigen::Vector3d com = first_moment / mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (int l : body.links) {
      if (!has_mass(l)) continue;
      const Inertial& in = *m.links[l].inertial;
      const Eigen::Isometry3d root_from_inertial = tree.root_from_link[l] * in.origin;
      const Eigen::Matrix3d rot = root_from_inertial.rotation();
      const Eigen::Vector3d d = root_from_inertial.translation() - com;
      inertia += rot * in.inertia * rot.transpose() +
                 in.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
    Eigen::Matrix3d axes = eig.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
    body.inertia = inertia;
    body.principal_inertia = eig.eigenvalues();
    body.root_from_com.linear() = axes;
    body.root_from_com.translation() = com;
  }
  return tree;
}

}  // namespace brhpo

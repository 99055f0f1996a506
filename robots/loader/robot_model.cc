#include "robots/loader/robot_model.h"

namespace brhpo {

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kFixed:
      return "fixed";
    case JointType::kFloating:
      return "floating";
  }
  return "?";
}

int RobotModel::FindLink(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::FindJoint(const std::string& joint_name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  return -1;
}

double RobotModel::TotalMass() const {
  double total = 0.0;
  for (const Link& link : links) {
    if (link.inertial) total += link.inertial->mass;
  }
  return total;
}

std::vector<int> RobotModel::MovableJoints() const {
  std::vector<int> out;
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].type != JointType::kFixed) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<int> RobotModel::WeldedGroup(int link) const {
  std::vector<bool> in_group(links.size(), false);
  if (link < 0 || link >= static_cast<int>(links.size())) return {};
  // Walk up through fixed parent joints to the top of the group, then down through fixed joints.
  int top = link;
  while (links[top].parent_joint >= 0 &&
         joints[links[top].parent_joint].type == JointType::kFixed) {
    top = joints[links[top].parent_joint].parent_link;
  }
  std::vector<int> stack{top};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    in_group[l] = true;
    for (int j : links[l].child_joints) {
      if (joints[j].type == JointType::kFixed) stack.push_back(joints[j].child_link);
    }
  }
  std::vector<int> out;
  for (size_t i = 0; i < links.size(); ++i) {
    if (in_group[i]) out.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace brhpo

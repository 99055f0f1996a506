#include "robots/loader/simulation_check.h"

#include "common/error.h"
#include "robots/loader/body_tree.h"

namespace brhpo {
namespace {

double GroupMass(const RobotModel& model, const std::vector<int>& group) {
  double mass = 0.0;
  for (int l : group) {
    if (model.links[l].inertial) mass += model.links[l].inertial->mass;
  }
  return mass;
}

// "have no <inertial>" or, when some link declares mass 0, "have no mass (every <mass> is 0)".
std::string NoMass(const RobotModel& model, const std::vector<int>& group) {
  for (int l : group) {
    if (model.links[l].inertial) return "have no mass (every <mass> is 0)";
  }
  return "have no <inertial>";
}

std::string GroupNames(const RobotModel& model, const std::vector<int>& group) {
  std::string out;
  for (int l : group) out += (out.empty() ? "'" : ", '") + model.links[l].name + "'";
  return out;
}

}  // namespace

SimulationCheck CheckSimulation(const RobotModel& model) {
  SimulationCheck check;
  auto fail = [&](std::string reason) {
    check.ok = false;
    check.reasons.push_back(std::move(reason));
  };
  // A floating root must carry mass.
  if (model.floating_base) {
    const std::vector<int> group = model.WeldedGroup(model.root_link);
    if (!(GroupMass(model, group) > 0.0)) {
      fail("the floating root link '" + model.links[model.root_link].name +
           "' and the links welded to it (" + GroupNames(model, group) + ") " +
           NoMass(model, group));
    }
  }
  // Every moving joint must move something with mass.
  for (size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& joint = model.joints[j];
    if (joint.type == JointType::kFixed) continue;
    if (joint.type == JointType::kFloating) {
      fail("joint '" + joint.name +
           "' is floating: only a floating root is supported (remove the joint and its parent)");
      continue;
    }
    const std::vector<int> group = model.WeldedGroup(joint.child_link);
    if (!(GroupMass(model, group) > 0.0)) {
      fail("link '" + model.links[joint.child_link].name + "' moves behind joint '" + joint.name +
           "' but it and the links welded to it (" + GroupNames(model, group) + ") " +
           NoMass(model, group));
    }
  }
  // Validation on the merged bodies: a body with mass needs a positive definite inertia.
  if (check.ok) {
    const BodyTree tree = MergeFixedJoints(model);
    for (const RigidBody& body : tree.bodies) {
      if (body.mass > 0.0 && !(body.principal_inertia.minCoeff() > 0.0)) {
        fail("the body of link '" + model.links[body.root_link].name + "' (" +
             GroupNames(model, body.links) +
             " merged) has an inertia that is not positive definite (principal moments " +
             std::to_string(body.principal_inertia.x()) + ", " +
             std::to_string(body.principal_inertia.y()) + ", " +
             std::to_string(body.principal_inertia.z()) + ")");
      }
    }
  }
  for (const Actuator& a : model.actuators) {
    const Joint& joint = model.joints[a.joint];
    if (joint.type == JointType::kFixed || joint.type == JointType::kFloating) {
      fail("actuator '" + a.name + "' drives joint '" + joint.name + "', which has no motor axis");
    }
  }
  return check;
}

void RequireSimulatable(const RobotModel& model) {
  const SimulationCheck check = CheckSimulation(model);
  if (check.ok) return;
  std::string text;
  for (const std::string& r : check.reasons) text += (text.empty() ? "" : "; ") + r;
  throw Error(Location{model.source_file, 0, 0, ""}, "cannot be simulated: " + text);
}

}  // namespace brhpo

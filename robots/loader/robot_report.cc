#include "robots/loader/robot_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/text.h"
#include "robots/loader/body_tree.h"
#include "robots/loader/simulation_check.h"

namespace brhpo {
namespace {

const char* GeometryTypeName(GeometryType t) {
  switch (t) {
    case GeometryType::kBox:
      return "box";
    case GeometryType::kSphere:
      return "sphere";
    case GeometryType::kCylinder:
      return "cylinder";
    case GeometryType::kCapsule:
      return "capsule";
    case GeometryType::kMesh:
      return "mesh";
  }
  return "?";
}

std::string Vec(const Eigen::Vector3d& v) {
  return "(" + FormatNumber(v.x()) + " " + FormatNumber(v.y()) + " " + FormatNumber(v.z()) + ")";
}

Eigen::Vector3d Rpy(const Eigen::Matrix3d& r) {
  // Inverse of R = Rz(yaw) Ry(pitch) Rx(roll).
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0)));
}

std::string GeometryText(const Geometry& g) {
  switch (g.type) {
    case GeometryType::kBox:
      return "box " + Vec(g.size);
    case GeometryType::kSphere:
      return "sphere r " + FormatNumber(g.radius);
    case GeometryType::kCylinder:
      return "cylinder r " + FormatNumber(g.radius) + " l " + FormatNumber(g.length);
    case GeometryType::kCapsule:
      return "capsule r " + FormatNumber(g.radius) + " l " + FormatNumber(g.length);
    case GeometryType::kMesh: {
      std::string out = "mesh " + g.mesh_uri;
      if (g.mesh) out += " (" + std::to_string(g.mesh->indices.size() / 3) + " triangles)";
      return out;
    }
  }
  return "?";
}

nlohmann::json GeometryJson(const Geometry& g, const Eigen::Isometry3d& origin) {
  nlohmann::json j = {{"type", GeometryTypeName(g.type)}};
  const Eigen::Vector3d xyz = origin.translation(), rpy = Rpy(origin.linear());
  j["origin"] = {{"xyz", {xyz.x(), xyz.y(), xyz.z()}}, {"rpy", {rpy.x(), rpy.y(), rpy.z()}}};
  switch (g.type) {
    case GeometryType::kBox:
      j["size"] = {g.size.x(), g.size.y(), g.size.z()};
      break;
    case GeometryType::kSphere:
      j["radius"] = g.radius;
      break;
    case GeometryType::kCylinder:
    case GeometryType::kCapsule:
      j["radius"] = g.radius;
      j["length"] = g.length;
      break;
    case GeometryType::kMesh:
      j["filename"] = g.mesh_uri;
      j["scale"] = {g.mesh_scale.x(), g.mesh_scale.y(), g.mesh_scale.z()};
      if (g.mesh) {
        j["resolved"] = g.mesh->source;
        j["vertices"] = g.mesh->vertices.size();
        j["triangles"] = g.mesh->indices.size() / 3;
      }
      break;
  }
  return j;
}

}  // namespace

std::string RobotReportText(const RobotModel& m) {
  std::ostringstream out;
  const SimulationCheck check = CheckSimulation(m);
  out << "robot '" << m.name << "' (" << m.source_file << ")\n";
  out << "base: " << (m.floating_base ? "floating" : "fixed") << ", root link '"
      << m.links[m.root_link].name << "', initial position "
      << Vec(m.initial_base_pose.translation()) << "\n";
  if (!m.base_reason.empty()) out << "  (" << m.base_reason << ")\n";
  out << "total mass: " << FormatNumber(m.TotalMass()) << " kg\n";

  out << "links (" << m.links.size() << "):\n";
  for (const Link& l : m.links) {
    out << "  " << l.name << ": ";
    if (l.inertial) {
      out << "mass " << FormatNumber(l.inertial->mass) << " kg, com "
          << Vec(l.inertial->origin.translation());
      if (l.inertial->inertia_repaired) out << ", inertia repaired";
    } else {
      out << "massless";
    }
    for (const Visual& v : l.visuals) out << "; visual " << GeometryText(v.geometry);
    for (const Collision& c : l.collisions) out << "; collision " << GeometryText(c.geometry);
    out << "\n";
  }

  out << "joints (" << m.joints.size() << ", " << m.MovableJoints().size() << " movable):\n";
  for (const Joint& j : m.joints) {
    out << "  " << j.name << ": " << JointTypeName(j.type) << ", " << m.links[j.parent_link].name
        << " -> " << m.links[j.child_link].name;
    const bool one_dof = j.type == JointType::kRevolute || j.type == JointType::kContinuous ||
                         j.type == JointType::kPrismatic;
    if (one_dof) {
      const char* unit = j.type == JointType::kPrismatic ? " m" : " rad";
      out << ", axis " << Vec(j.axis);
      if (j.limited) {
        out << ", limits [" << FormatNumber(j.lower) << ", " << FormatNumber(j.upper) << "]"
            << unit;
      } else {
        out << ", unlimited";
      }
      out << ", effort " << FormatNumber(j.effort) << ", damping " << FormatNumber(j.damping)
          << ", armature " << FormatNumber(j.armature);
      if (j.friction != 0.0) out << ", friction " << FormatNumber(j.friction);
      if (j.velocity != 0.0) out << ", velocity " << FormatNumber(j.velocity);
    }
    out << "\n";
  }

  out << "actuators (" << m.actuators.size() << ", in action order):\n";
  for (size_t i = 0; i < m.actuators.size(); ++i) {
    const Actuator& a = m.actuators[i];
    const bool prismatic = m.joints[a.joint].type == JointType::kPrismatic;
    out << "  " << i << ": " << a.name << " on joint '" << m.joints[a.joint].name
        << "', |u| <= " << FormatNumber(a.effort) << (prismatic ? " N" : " N m") << "\n";
  }

  // The bodies sim builds: fixed joints merged (body_tree.h).
  const BodyTree tree = MergeFixedJoints(m);
  out << "bodies after merging fixed joints (" << tree.bodies.size() << "):\n";
  for (size_t b = 0; b < tree.bodies.size(); ++b) {
    const RigidBody& body = tree.bodies[b];
    out << "  " << b << ": " << m.links[body.root_link].name << " ("
        << (body.joint >= 0 ? "joint '" + m.joints[body.joint].name + "'" : std::string("base"))
        << "), mass " << FormatNumber(body.mass) << " kg";
    if (body.mass > 0.0) {
      out << ", com " << Vec(body.root_from_com.translation()) << ", principal inertia "
          << Vec(body.principal_inertia);
    }
    if (body.links.size() > 1) {
      out << ", merged:";
      for (int l : body.links) {
        if (l != body.root_link) out << " " << m.links[l].name;
      }
    }
    out << "\n";
  }
  out << "simulatable: " << (check.ok ? "yes" : "no") << "\n";
  for (const std::string& r : check.reasons) out << "  - " << r << "\n";
  out << "repairs (" << m.repairs.size() << ")" << (m.repairs.empty() ? "" : ":") << "\n";
  for (const std::string& r : m.repairs) out << "  " << r << "\n";
  out << "warnings (" << m.warnings.size() << ")" << (m.warnings.empty() ? "" : ":") << "\n";
  for (const std::string& w : m.warnings) out << "  " << w << "\n";
  return out.str();
}

std::string RobotReportJson(const RobotModel& m) {
  const SimulationCheck check = CheckSimulation(m);
  nlohmann::json j;
  j["name"] = m.name;
  j["source_file"] = m.source_file;
  j["floating_base"] = m.floating_base;
  j["base_reason"] = m.base_reason;
  j["root_link"] = m.links[m.root_link].name;
  j["total_mass"] = m.TotalMass();
  const Eigen::Vector3d base = m.initial_base_pose.translation();
  const Eigen::Vector3d base_rpy = Rpy(m.initial_base_pose.linear());
  j["initial_base"] = {{"xyz", {base.x(), base.y(), base.z()}},
                       {"rpy", {base_rpy.x(), base_rpy.y(), base_rpy.z()}}};
  j["links"] = nlohmann::json::array();
  for (const Link& l : m.links) {
    nlohmann::json link = {{"name", l.name}};
    if (l.inertial) {
      const Eigen::Vector3d com = l.inertial->origin.translation();
      const Eigen::Matrix3d world_inertia = l.inertial->origin.linear() * l.inertial->inertia *
                                            l.inertial->origin.linear().transpose();
      link["mass"] = l.inertial->mass;
      link["inertia_repaired"] = l.inertial->inertia_repaired;
      link["com"] = {com.x(), com.y(), com.z()};
      link["inertia"] = {world_inertia(0, 0), world_inertia(0, 1), world_inertia(0, 2),
                         world_inertia(1, 1), world_inertia(1, 2), world_inertia(2, 2)};
    } else {
      link["mass"] = nullptr;
    }
    link["parent_joint"] =
        l.parent_joint >= 0 ? nlohmann::json(m.joints[l.parent_joint].name) : nlohmann::json();
    link["visuals"] = nlohmann::json::array();
    for (const Visual& v : l.visuals) {
      nlohmann::json g = GeometryJson(v.geometry, v.origin);
      g["rgba"] = {v.rgba[0], v.rgba[1], v.rgba[2], v.rgba[3]};
      if (!v.material.empty()) g["material"] = v.material;
      link["visuals"].push_back(g);
    }
    link["collisions"] = nlohmann::json::array();
    for (const Collision& c : l.collisions)
      link["collisions"].push_back(GeometryJson(c.geometry, c.origin));
    j["links"].push_back(link);
  }
  j["joints"] = nlohmann::json::array();
  for (const Joint& jt : m.joints) {
    const Eigen::Vector3d xyz = jt.origin.translation(), rpy = Rpy(jt.origin.linear());
    nlohmann::json joint = {
        {"name", jt.name},
        {"type", JointTypeName(jt.type)},
        {"parent", m.links[jt.parent_link].name},
        {"child", m.links[jt.child_link].name},
        {"origin", {{"xyz", {xyz.x(), xyz.y(), xyz.z()}}, {"rpy", {rpy.x(), rpy.y(), rpy.z()}}}}};
    if (jt.type != JointType::kFixed && jt.type != JointType::kFloating) {
      joint["axis"] = {jt.axis.x(), jt.axis.y(), jt.axis.z()};
      joint["limited"] = jt.limited;
      if (jt.limited) {
        joint["lower"] = jt.lower;
        joint["upper"] = jt.upper;
      }
      joint["effort"] = jt.effort;
      joint["velocity"] = jt.velocity;
      joint["damping"] = jt.damping;
      joint["friction"] = jt.friction;
      joint["armature"] = jt.armature;
      joint["initial_position"] = jt.initial_position;
    }
    j["joints"].push_back(joint);
  }
  j["actuators"] = nlohmann::json::array();
  for (const Actuator& a : m.actuators) {
    j["actuators"].push_back(
        {{"name", a.name}, {"joint", m.joints[a.joint].name}, {"effort", a.effort}});
  }
  const BodyTree tree = MergeFixedJoints(m);
  j["bodies"] = nlohmann::json::array();
  for (const RigidBody& body : tree.bodies) {
    nlohmann::json links = nlohmann::json::array();
    for (int l : body.links) links.push_back(m.links[l].name);
    const Eigen::Vector3d com = body.root_from_com.translation();
    j["bodies"].push_back(
        {{"root_link", m.links[body.root_link].name},
         {"joint", body.joint >= 0 ? nlohmann::json(m.joints[body.joint].name) : nlohmann::json()},
         {"mass", body.mass},
         {"com", {com.x(), com.y(), com.z()}},
         {"principal_inertia",
          {body.principal_inertia.x(), body.principal_inertia.y(), body.principal_inertia.z()}},
         {"links", links}});
  }
  j["simulatable"] = check.ok;
  j["repairs"] = m.repairs;
  j["reasons"] = check.reasons;
  j["warnings"] = m.warnings;
  return j.dump(2) + "\n";
}

}  // namespace brhpo

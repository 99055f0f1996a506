#include "robots/loader/urdf_loader.h"

#include <tinyxml2.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "common/error.h"
#include "common/log.h"
#include "common/text.h"
#include "robots/loader/inertia_repair.h"
#include "robots/loader/mesh_loader.h"
#include "robots/loader/package_resolver.h"
#include "robots/loader/urdfdom_cross_check.h"

namespace brhpo {
namespace {

using tinyxml2::XMLElement;

constexpr char kNs[] = "brhpo:";  // prefix of our own elements and attributes

bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// Parses one floating-point number, allowing surrounding blanks.
std::optional<double> ParseNumber(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) {
    text.remove_prefix(1);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) {
    text.remove_suffix(1);
  }
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

// A hint when a value is xacro syntax left in the file ("$(find pkg)", "${radius * 2}").
std::string XacroHint(const std::string& text) {
  if (text.find("$(") == std::string::npos && text.find("${") == std::string::npos) return "";
  return "; this is xacro syntax, not URDF: the file needs xacro first "
         "(xacro robot.urdf.xacro > robot.urdf)";
}

std::vector<std::string> SplitBlanks(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  std::string word;
  while (in >> word) out.push_back(word);
  return out;
}

// A human description of a tinyxml2 error.
std::string XmlErrorText(tinyxml2::XMLError id) {
  using namespace tinyxml2;
  switch (id) {
    case XML_ERROR_FILE_NOT_FOUND:
      return "file not found";
    case XML_ERROR_FILE_COULD_NOT_BE_OPENED:
      return "file could not be opened";
    case XML_ERROR_FILE_READ_ERROR:
      return "file could not be read";
    case XML_ERROR_PARSING_ELEMENT:
      return "cannot parse an element";
    case XML_ERROR_PARSING_ATTRIBUTE:
      return "cannot parse an attribute";
    case XML_ERROR_PARSING_TEXT:
      return "cannot parse text";
    case XML_ERROR_PARSING_CDATA:
      return "cannot parse CDATA";
    case XML_ERROR_PARSING_COMMENT:
      return "cannot parse a comment";
    case XML_ERROR_PARSING_DECLARATION:
      return "cannot parse a declaration";
    case XML_ERROR_PARSING_UNKNOWN:
      return "cannot parse an unknown construct";
    case XML_ERROR_EMPTY_DOCUMENT:
      return "the document is empty";
    case XML_ERROR_MISMATCHED_ELEMENT:
      return "closing tag does not match the open element";
    case XML_ERROR_PARSING:
      return "parse error";
    case XML_ELEMENT_DEPTH_EXCEEDED:
      return "elements nested too deep";
    default:
      return "parse error";
  }
}

Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// One kind of ignored element, reported once.
struct Ignored {
  std::string what;  // e.g. "<gazebo>" or "<joint> <mimic>"
  int first_line = 0;
  int count = 0;
};

class UrdfReader {
 public:
  UrdfReader(std::string file, const LoadOptions& options)
      : file_(std::move(file)),
        options_(options),
        resolver_(std::filesystem::path(file_).parent_path().string(), options.package_path,
                  options.use_ros_package_path) {}

  RobotModel Read(const std::string& xml);

 private:
  // ---- locations and errors --------------------------------------------------------------
  Location At(const XMLElement* e, const std::string& field) const {
    return Location{file_, e != nullptr ? e->GetLineNum() : 0, 0, field};
  }
  [[noreturn]] void Fail(const XMLElement* e, const std::string& field,
                         const std::string& message) const {
    throw Error(At(e, field), message);
  }
  // An element we do not support: a warning (once per kind) or, in strict mode, an error.
  void Unsupported(const XMLElement* e, const std::string& field, const std::string& kind);
  // A leniency or a repair (robots/README.md, "Repairs and leniency"): a warning that is also
  // listed in RobotModel::repairs, or in strict mode the error "`strict_message` (strict mode)".
  void Lenient(const XMLElement* e, const std::string& field, const std::string& strict_message,
               const std::string& warning);
  // Replaces a link's missing, zero or near-singular inertia (after its collisions are read).
  void RepairInertia(Link& link);

  // ---- attributes ---------------------------------------------------------------------------
  std::string Attr(const XMLElement* e, const char* name, const std::string& field) const;
  double Number(const XMLElement* e, const char* name, const std::string& field,
                std::optional<double> fallback = std::nullopt) const;
  Eigen::VectorXd Numbers(const XMLElement* e, const char* name, int count,
                          const std::string& field, const Eigen::VectorXd& fallback) const;
  Eigen::Isometry3d Origin(const XMLElement* parent, const std::string& field) const;
  Eigen::Isometry3d Pose(const XMLElement* e, const std::string& field) const;
  // Our own attributes on a standard element: only `allowed` may appear.
  void CheckOwnAttributes(const XMLElement* e, const std::string& field,
                          const std::vector<std::string>& allowed) const;

  // ---- elements -----------------------------------------------------------------------------
  void ReadMaterial(const XMLElement* e, const std::string& field, bool top_level,
                    Eigen::Vector4d* rgba, std::string* name);
  Link ReadLink(const XMLElement* e);
  Inertial ReadInertial(const XMLElement* e, const std::string& field);
  std::vector<Geometry> ReadGeometry(const XMLElement* parent, const std::string& field);
  Geometry ReadShape(const XMLElement* shape, const std::string& field);
  Joint ReadJoint(const XMLElement* e, const RobotModel& model);
  JointType ReadJointType(const XMLElement* e, const std::string& field, const std::string& type);
  void ReadJointLinks(const XMLElement* e, const std::string& field, const RobotModel& model,
                      Joint& joint);
  void ReadJointLimits(const XMLElement* e, const std::string& field, const std::string& type,
                       bool moving_1dof, Joint& joint);
  void ReadJointDynamics(const XMLElement* e, const std::string& field, bool moving_1dof,
                         Joint& joint);
  void ReadActuators(const XMLElement* e, RobotModel& model);
  void BuildTree(RobotModel& model, const std::vector<const XMLElement*>& link_elements,
                 const std::vector<const XMLElement*>& joint_elements);

  // ---- the whole file, phase by phase (Read) -------------------------------------------------
  // The children of <robot> that Read handles after the links.
  struct RobotChildren {
    std::vector<const XMLElement*> links, joints;  // in file order
    const XMLElement* actuators = nullptr;         // <brhpo:actuators>
    const XMLElement* initial_base = nullptr;      // <brhpo:initial_base>
  };
  // The document's <robot> element; malformed XML is a located error.
  const XMLElement* ParseRobotElement(tinyxml2::XMLDocument& doc, const std::string& xml) const;
  void ReadRobotName(const XMLElement* robot, RobotModel& model);
  void ReadTopLevelMaterials(const XMLElement* robot);
  RobotChildren ReadLinksAndSortChildren(const XMLElement* robot, RobotModel& model);
  void AddJoints(RobotModel& model, const std::vector<const XMLElement*>& joint_elements);
  void ChooseBase(RobotModel& model) const;
  void ReadOrDefaultActuators(const XMLElement* actuators, RobotModel& model);
  void CollectWarnings(RobotModel& model);
  void CrossCheckWithRos(const std::string& xml, RobotModel& model) const;

  std::string file_;
  LoadOptions options_;
  PackageResolver resolver_;
  std::map<std::string, std::optional<Eigen::Vector4d>> materials_;  // name -> colour
  std::vector<Ignored> ignored_;
  std::vector<std::pair<int, std::string>> notes_;    // (line, warning) about suspicious values
  std::vector<std::pair<int, std::string>> repairs_;  // (line, warning), also in notes_
  // The inertia problem of the link being read, repaired once its collisions are known.
  struct PendingRepair {
    int line = 0;
    std::string field;    // "link 'a' <inertial> <inertia>"
    std::string problem;  // "all-zero inertia (eigenvalues 0, 0, 0)"
  };
  std::optional<PendingRepair> pending_repair_;
  std::map<std::string, std::shared_ptr<const TriangleMesh>> mesh_cache_;
};

void UrdfReader::Lenient(const XMLElement* e, const std::string& field,
                         const std::string& strict_message, const std::string& warning) {
  if (options_.strict) Fail(e, field, strict_message + " (strict mode)");
  const int line = e != nullptr ? e->GetLineNum() : 0;
  std::string text = file_ + ":" + std::to_string(line) + ": warning: " + field + ": " + warning;
  notes_.emplace_back(line, text);
  repairs_.emplace_back(line, std::move(text));
}

void UrdfReader::Unsupported(const XMLElement* e, const std::string& field,
                             const std::string& kind) {
  if (StartsWith(kind, "<xacro:") || StartsWith(e->Name(), "xacro:")) {
    Fail(e, field,
         "<" + std::string(e->Name()) +
             "> is xacro, not URDF: the file needs xacro first (xacro robot.urdf.xacro > "
             "robot.urdf)");
  }
  if (options_.strict) Fail(e, field, "unsupported element (strict mode)");
  for (Ignored& ig : ignored_) {
    if (ig.what == kind) {
      ++ig.count;
      return;
    }
  }
  ignored_.push_back(Ignored{kind, e->GetLineNum(), 1});
}

std::string UrdfReader::Attr(const XMLElement* e, const char* name,
                             const std::string& field) const {
  const char* value = e->Attribute(name);
  if (value == nullptr) Fail(e, field, std::string("missing attribute '") + name + "'");
  return value;
}

double UrdfReader::Number(const XMLElement* e, const char* name, const std::string& field,
                          std::optional<double> fallback) const {
  const char* text = e->Attribute(name);
  if (text == nullptr) {
    if (fallback) return *fallback;
    Fail(e, field, std::string("missing attribute '") + name + "'");
  }
  const std::optional<double> value = ParseNumber(text);
  if (!value || !std::isfinite(*value)) {
    Fail(e, field,
         std::string("attribute '") + name + "' = '" + text + "' is not a finite number" +
             XacroHint(text));
  }
  return *value;
}

Eigen::VectorXd UrdfReader::Numbers(const XMLElement* e, const char* name, int count,
                                    const std::string& field,
                                    const Eigen::VectorXd& fallback) const {
  const char* text = e->Attribute(name);
  if (text == nullptr) {
    if (fallback.size() == count) return fallback;
    Fail(e, field, std::string("missing attribute '") + name + "'");
  }
  const std::vector<std::string> words = SplitBlanks(text);
  Eigen::VectorXd out(count);
  bool ok = static_cast<int>(words.size()) == count;
  for (int i = 0; ok && i < count; ++i) {
    const std::optional<double> v = ParseNumber(words[i]);
    ok = v.has_value() && std::isfinite(*v);
    if (ok) out[i] = *v;
  }
  if (!ok) {
    Fail(e, field,
         std::string("attribute '") + name + "' = '" + text + "' needs " + std::to_string(count) +
             " finite numbers" + XacroHint(text));
  }
  return out;
}

Eigen::Isometry3d UrdfReader::Pose(const XMLElement* e, const std::string& field) const {
  const Eigen::Vector3d xyz = Numbers(e, "xyz", 3, field, Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = Numbers(e, "rpy", 3, field, Eigen::Vector3d::Zero());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = RotationFromRpy(rpy);
  pose.translation() = xyz;
  return pose;
}

Eigen::Isometry3d UrdfReader::Origin(const XMLElement* parent, const std::string& field) const {
  const XMLElement* origin = parent->FirstChildElement("origin");
  if (origin == nullptr) return Eigen::Isometry3d::Identity();
  if (origin->NextSiblingElement("origin") != nullptr) {
    Fail(origin->NextSiblingElement("origin"), field + " <origin>", "more than one <origin>");
  }
  return Pose(origin, field + " <origin>");
}

void UrdfReader::CheckOwnAttributes(const XMLElement* e, const std::string& field,
                                    const std::vector<std::string>& allowed) const {
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
    const std::string name = a->Name();
    if (!StartsWith(name, kNs)) continue;
    bool known = false;
    for (const std::string& ok : allowed) known = known || ok == name;
    if (!known) {
      std::string list;
      for (const std::string& ok : allowed) list += (list.empty() ? "" : ", ") + ok;
      Fail(e, field,
           "unknown attribute '" + name + "'" +
               (list.empty() ? std::string(" (none of ours belongs here)")
                             : " (known: " + list + ")"));
    }
  }
}

void UrdfReader::ReadMaterial(const XMLElement* e, const std::string& field, bool top_level,
                              Eigen::Vector4d* rgba, std::string* name_out) {
  const char* name_attr = e->Attribute("name");
  const std::string name = name_attr != nullptr ? name_attr : "";
  if (top_level && name.empty()) Fail(e, field, "missing attribute 'name'");
  std::optional<Eigen::Vector4d> colour;
  for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    const std::string tag = c->Name();
    if (tag == "color") {
      const Eigen::Vector4d v = Numbers(c, "rgba", 4, field + " <color>", Eigen::VectorXd());
      if ((v.array() < 0.0).any() || (v.array() > 1.0).any()) {
        Fail(c, field + " <color>", "rgba components must lie in [0, 1]");
      }
      colour = v;
    } else if (tag == "texture") {
      Unsupported(c, field + " <texture>", "<material> <texture>");
    } else {
      Unsupported(c, field + " <" + tag + ">", "<material> <" + tag + ">");
    }
  }
  if (top_level) {
    if (const auto it = materials_.find(name); it != materials_.end()) {
      const bool same = it->second.has_value() == colour.has_value() &&
                        (!colour || it->second->isApprox(*colour, 0.0));
      if (!same) {
        Fail(e, field, "material " + Quote(name) + " defined twice, with different colours");
      }
      Lenient(e, field, "material " + Quote(name) + " defined twice",
              "material " + Quote(name) + " defined twice, identically; the copy is ignored");
      return;
    }
    materials_[name] = colour;
    return;
  }
  // A material inside a visual: its own colour, or a reference to a named one.
  if (!colour) {
    if (name.empty()) Fail(e, field, "a <material> needs a name or a <color>");
    const auto it = materials_.find(name);
    if (it == materials_.end()) {
      Fail(e, field,
           "material " + Quote(name) + " is not defined (no top-level <material name=" +
               Quote(name) + "> and no <color> here)");
    }
    colour = it->second;
  } else if (!name.empty() && materials_.count(name) == 0) {
    materials_[name] = colour;  // as urdfdom: a named colour becomes available to later visuals
  }
  if (colour) *rgba = *colour;
  *name_out = name;
}

Inertial UrdfReader::ReadInertial(const XMLElement* e, const std::string& field) {
  Inertial inertial;
  inertial.origin = Origin(e, field);
  const XMLElement* mass = e->FirstChildElement("mass");
  if (mass == nullptr) Fail(e, field, "missing <mass>");
  inertial.mass = Number(mass, "value", field + " <mass>");
  if (!(inertial.mass >= 0.0)) {
    Fail(mass, field + " <mass>",
         "mass must be >= 0 (0 marks a massless link), got " + FormatNumber(inertial.mass));
  }
  const XMLElement* inertia = e->FirstChildElement("inertia");
  const std::string f = field + " <inertia>";
  if (inertia == nullptr) {
    // Massless: nothing to use. With mass: repaired from the collision shapes.
    if (inertial.mass > 0.0) {
      if (options_.strict) Fail(e, field, "missing <inertia> (strict mode: not repaired)");
      pending_repair_ = PendingRepair{e->GetLineNum(), f, "no <inertia>"};
    }
  } else {
    const double ixx = Number(inertia, "ixx", f), ixy = Number(inertia, "ixy", f),
                 ixz = Number(inertia, "ixz", f), iyy = Number(inertia, "iyy", f),
                 iyz = Number(inertia, "iyz", f), izz = Number(inertia, "izz", f);
    inertial.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  }
  if (inertia != nullptr && inertial.mass > 0.0) {
    Eigen::Vector3d eig;
    const InertiaProblem problem = ClassifyInertia(inertial.inertia, &eig);
    const std::string values =
        FormatNumber(eig[0]) + ", " + FormatNumber(eig[1]) + ", " + FormatNumber(eig[2]);
    if (problem == InertiaProblem::kNotPositive) {
      Fail(inertia, f, "inertia is not positive definite (eigenvalues " + values + ")");
    }
    if (problem != InertiaProblem::kNone) {
      const std::string what = problem == InertiaProblem::kZero
                                   ? "inertia is not positive definite (eigenvalues " + values + ")"
                                   : "inertia is near-singular (eigenvalues " + values + ")";
      if (options_.strict) Fail(inertia, f, what + " (strict mode: not repaired)");
      pending_repair_ = PendingRepair{inertia->GetLineNum(), f,
                                      problem == InertiaProblem::kZero
                                          ? "all-zero inertia"
                                          : "near-singular inertia (eigenvalues " + values + ")"};
    } else if (eig[0] + eig[1] < eig[2] * (1.0 - 1e-6)) {
      // Eigenvalues come sorted: a rigid body's smallest two principal moments sum to at least
      // the largest. Kept (the file's numbers are used as they are), but worth a warning.
      notes_.emplace_back(inertia->GetLineNum(),
                          file_ + ":" + std::to_string(inertia->GetLineNum()) + ": warning: " + f +
                              ": principal moments " + values +
                              " break the triangle inequality (no rigid body has this inertia)");
    }
  }
  for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    const std::string tag = c->Name();
    if (tag != "origin" && tag != "mass" && tag != "inertia") {
      Unsupported(c, field + " <" + tag + ">", "<inertial> <" + tag + ">");
    }
  }
  return inertial;
}

void UrdfReader::RepairInertia(Link& link) {
  if (!pending_repair_) return;
  const PendingRepair p = *pending_repair_;
  pending_repair_.reset();
  Inertial& in = *link.inertial;
  const InertiaEstimate estimate = EstimateInertia(in.mass, in.origin, link.collisions);
  in.inertia = estimate.inertia;
  in.inertia_repaired = true;
  const Eigen::Matrix3d& i = in.inertia;
  const std::string value = "ixx " + FormatNumber(i(0, 0)) + ", iyy " + FormatNumber(i(1, 1)) +
                            ", izz " + FormatNumber(i(2, 2)) + ", ixy " + FormatNumber(i(0, 1)) +
                            ", ixz " + FormatNumber(i(0, 2)) + ", iyz " + FormatNumber(i(1, 2));
  std::string text = file_ + ":" + std::to_string(p.line) + ": warning: " + p.field + ": " +
                     p.problem + " on a link of mass " + FormatNumber(in.mass) +
                     " kg; repaired with the inertia of " + estimate.method + ": " + value;
  notes_.emplace_back(p.line, text);
  repairs_.emplace_back(p.line, std::move(text));
}

std::vector<Geometry> UrdfReader::ReadGeometry(const XMLElement* parent, const std::string& field) {
  const XMLElement* g = parent->FirstChildElement("geometry");
  if (g == nullptr) Fail(parent, field, "missing <geometry>");
  if (g->NextSiblingElement("geometry") != nullptr) {
    Fail(g->NextSiblingElement("geometry"), field, "more than one <geometry>");
  }
  // The shapes inside; anything else (a misplaced <material>) is reported and ignored.
  std::vector<const XMLElement*> shapes;
  for (const XMLElement* c = g->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    const std::string tag = c->Name();
    if (tag == "box" || tag == "sphere" || tag == "cylinder" || tag == "capsule" || tag == "mesh") {
      shapes.push_back(c);
    } else if (tag == "material" || tag == "origin") {
      Unsupported(c, field + " <geometry> <" + tag + ">", "<geometry> <" + tag + ">");
    } else {
      Fail(c, field + " <geometry>",
           "unknown geometry <" + tag + "> (expected box, sphere, cylinder, capsule or mesh)");
    }
  }
  if (shapes.empty()) Fail(g, field + " <geometry>", "no shape inside <geometry>");
  if (shapes.size() > 1) {
    Lenient(shapes[1], field + " <geometry>", "more than one shape; one expected",
            std::to_string(shapes.size()) +
                " shapes in one <geometry> (URDF allows one); each is kept as its own element "
                "with the same origin");
  }
  std::vector<Geometry> out;
  for (const XMLElement* shape : shapes) out.push_back(ReadShape(shape, field));
  return out;
}

Geometry UrdfReader::ReadShape(const XMLElement* shape, const std::string& field) {
  const std::string tag = shape->Name();
  const std::string f = field + " <" + tag + ">";
  Geometry geometry;
  auto positive = [&](const char* attr, double v) {
    if (!(v > 0.0)) {
      Fail(shape, f, std::string(attr) + " must be > 0, got " + FormatNumber(v));
    }
  };
  if (tag == "box") {
    geometry.type = GeometryType::kBox;
    geometry.size = Numbers(shape, "size", 3, f, Eigen::VectorXd());
    if (!(geometry.size.minCoeff() > 0.0)) Fail(shape, f, "size components must be > 0");
  } else if (tag == "sphere") {
    geometry.type = GeometryType::kSphere;
    geometry.radius = Number(shape, "radius", f);
    positive("radius", geometry.radius);
  } else if (tag == "cylinder" || tag == "capsule") {
    geometry.type = tag == "cylinder" ? GeometryType::kCylinder : GeometryType::kCapsule;
    geometry.radius = Number(shape, "radius", f);
    geometry.length = Number(shape, "length", f);
    positive("radius", geometry.radius);
    if (tag == "cylinder") {
      positive("length", geometry.length);
    } else if (geometry.length < 0.0) {
      Fail(shape, f, "length must be >= 0, got " + FormatNumber(geometry.length));
    }
  } else if (tag == "mesh") {
    geometry.type = GeometryType::kMesh;
    geometry.mesh_uri = Attr(shape, "filename", f);
    if (const std::string hint = XacroHint(geometry.mesh_uri); !hint.empty()) {
      Fail(shape, f, "filename '" + geometry.mesh_uri + "'" + hint);
    }
    geometry.mesh_scale = Numbers(shape, "scale", 3, f, Eigen::Vector3d::Ones());
    if ((geometry.mesh_scale.array() == 0.0).any()) {
      Fail(shape, f, "scale components must be non-zero");
    }
    if (options_.load_meshes) {
      const std::string path = resolver_.Resolve(geometry.mesh_uri, At(shape, f));
      std::ostringstream key;
      key << path << '|' << geometry.mesh_scale.transpose();
      auto& cached = mesh_cache_[key.str()];
      if (cached == nullptr) cached = LoadTriangleMesh(path, geometry.mesh_scale, At(shape, f));
      geometry.mesh = cached;
    }
  } else {
    Fail(shape, field + " <geometry>",
         "unknown geometry <" + tag + "> (expected box, sphere, cylinder, capsule or mesh)");
  }
  return geometry;
}

Link UrdfReader::ReadLink(const XMLElement* e) {
  Link link;
  link.name = Attr(e, "name", "<link>");
  const std::string field = "link " + Quote(link.name);
  for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    const std::string tag = c->Name();
    if (tag == "inertial") {
      if (link.inertial) Fail(c, field + " <inertial>", "more than one <inertial>");
      link.inertial = ReadInertial(c, field + " <inertial>");
    } else if (tag == "visual" || tag == "collision") {
      const std::string f = field + " <" + tag + ">";
      const char* name = c->Attribute("name");
      const Eigen::Isometry3d origin = Origin(c, f);
      std::vector<Geometry> geometries = ReadGeometry(c, f);
      if (tag == "visual") {
        Visual v;
        v.name = name != nullptr ? name : "";
        v.origin = origin;
        if (const XMLElement* m = c->FirstChildElement("material")) {
          ReadMaterial(m, f + " <material>", false, &v.rgba, &v.material);
        }
        for (Geometry& g : geometries) {
          v.geometry = std::move(g);
          link.visuals.push_back(v);
        }
      } else {
        Collision col;
        col.name = name != nullptr ? name : "";
        col.origin = origin;
        for (Geometry& g : geometries) {
          col.geometry = std::move(g);
          link.collisions.push_back(col);
        }
      }
      for (const XMLElement* k = c->FirstChildElement(); k != nullptr;
           k = k->NextSiblingElement()) {
        const std::string kt = k->Name();
        const bool known =
            kt == "origin" || kt == "geometry" || (tag == "visual" && kt == "material");
        if (!known) Unsupported(k, f + " <" + kt + ">", "<" + tag + "> <" + kt + ">");
      }
    } else {
      Unsupported(c, field + " <" + tag + ">", "<link> <" + tag + ">");
    }
  }
  RepairInertia(link);
  return link;
}

Joint UrdfReader::ReadJoint(const XMLElement* e, const RobotModel& model) {
  Joint joint;
  joint.name = Attr(e, "name", "<joint>");
  const std::string field = "joint " + Quote(joint.name);
  CheckOwnAttributes(e, field, {"brhpo:initial_position"});
  const std::string type = Attr(e, "type", field);
  joint.type = ReadJointType(e, field, type);
  const bool moving_1dof = joint.type == JointType::kRevolute ||
                           joint.type == JointType::kContinuous ||
                           joint.type == JointType::kPrismatic;
  joint.origin = Origin(e, field);
  ReadJointLinks(e, field, model, joint);

  // Axis, in the joint frame.
  if (const XMLElement* a = e->FirstChildElement("axis"); a != nullptr && moving_1dof) {
    const Eigen::Vector3d axis = Numbers(a, "xyz", 3, field + " <axis>", Eigen::VectorXd());
    if (!(axis.norm() > 1e-12)) Fail(a, field + " <axis>", "axis must not be zero");
    joint.axis = axis.normalized();
  }
  ReadJointLimits(e, field, type, moving_1dof, joint);
  ReadJointDynamics(e, field, moving_1dof, joint);
  joint.initial_position = Number(e, "brhpo:initial_position", field, 0.0);

  // Everything else is reported.
  for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    const std::string tag = c->Name();
    if (tag == "origin" || tag == "parent" || tag == "child" || tag == "axis" || tag == "limit" ||
        tag == "dynamics") {
      continue;
    }
    Unsupported(c, field + " <" + tag + ">", "<joint> <" + tag + ">");
  }
  return joint;
}

JointType UrdfReader::ReadJointType(const XMLElement* e, const std::string& field,
                                    const std::string& type) {
  if (type == "revolute") return JointType::kRevolute;
  if (type == "continuous") return JointType::kContinuous;
  if (type == "prismatic") return JointType::kPrismatic;
  if (type == "fixed") return JointType::kFixed;
  if (type == "floating") return JointType::kFloating;
  if (type == "planar") {
    Fail(e, field,
         "joint type 'planar' is not supported (supported: revolute, continuous, prismatic, "
         "fixed, floating)");
  }
  Fail(e, field,
       "unknown joint type " + Quote(type) +
           " (expected revolute, continuous, prismatic, fixed or floating)");
}

// Parent and child links: both exist, and they differ.
void UrdfReader::ReadJointLinks(const XMLElement* e, const std::string& field,
                                const RobotModel& model, Joint& joint) {
  for (const char* role : {"parent", "child"}) {
    const XMLElement* r = e->FirstChildElement(role);
    if (r == nullptr) Fail(e, field, std::string("missing <") + role + ">");
    const std::string f = field + " <" + role + ">";
    const std::string link = Attr(r, "link", f);
    const int index = model.FindLink(link);
    if (index < 0) Fail(r, f, "link " + Quote(link) + " does not exist");
    (std::string(role) == "parent" ? joint.parent_link : joint.child_link) = index;
  }
  if (joint.parent_link == joint.child_link) {
    Fail(
        e, field,
        "joints form a cycle: " + Quote(model.links[joint.child_link].name) + " is its own parent");
  }
}

// <limit>: required for revolute and prismatic joints; effort and velocity of every moving
// joint, the range of all but continuous ones.
void UrdfReader::ReadJointLimits(const XMLElement* e, const std::string& field,
                                 const std::string& type, bool moving_1dof, Joint& joint) {
  const XMLElement* limit = e->FirstChildElement("limit");
  if (limit == nullptr &&
      (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic)) {
    Fail(e, field, "a " + type + " joint needs <limit lower upper effort velocity>");
  }
  if (limit == nullptr || !moving_1dof) return;
  const std::string f = field + " <limit>";
  joint.effort = Number(limit, "effort", f);
  joint.velocity = Number(limit, "velocity", f);
  if (joint.effort < 0.0) Fail(limit, f, "effort must be >= 0, got " + FormatNumber(joint.effort));
  // The largest motors of real robots give about 1e4 N m; beyond 1e6 the float networks'
  // action box overflows their losses.
  if (joint.effort > 1e6) {
    Fail(limit, f,
         "effort " + FormatNumber(joint.effort) + " is beyond 1e6 (N or N m); is it in units?");
  }
  if (joint.velocity < 0.0) {
    Fail(limit, f, "velocity must be >= 0, got " + FormatNumber(joint.velocity));
  }
  if (joint.type != JointType::kContinuous) {
    joint.limited = true;
    joint.lower = Number(limit, "lower", f, 0.0);
    joint.upper = Number(limit, "upper", f, 0.0);
    if (joint.lower > joint.upper) {
      Fail(limit, f,
           "lower limit " + FormatNumber(joint.lower) + " is above upper limit " +
               FormatNumber(joint.upper));
    }
  }
}

// <dynamics> of a moving joint, with our armature.
void UrdfReader::ReadJointDynamics(const XMLElement* e, const std::string& field, bool moving_1dof,
                                   Joint& joint) {
  const XMLElement* d = e->FirstChildElement("dynamics");
  if (d == nullptr || !moving_1dof) return;
  const std::string f = field + " <dynamics>";
  CheckOwnAttributes(d, f, {"brhpo:armature"});
  joint.damping = Number(d, "damping", f, 0.0);
  joint.friction = Number(d, "friction", f, 0.0);
  joint.armature = Number(d, "brhpo:armature", f, 0.0);
  if (joint.damping < 0.0) Fail(d, f, "damping must be >= 0, got " + FormatNumber(joint.damping));
  if (joint.friction < 0.0) {
    Fail(d, f, "friction must be >= 0, got " + FormatNumber(joint.friction));
  }
  if (joint.armature < 0.0) {
    Fail(d, f, "brhpo:armature must be >= 0, got " + FormatNumber(joint.armature));
  }
}

void UrdfReader::BuildTree(RobotModel& model, const std::vector<const XMLElement*>& link_elements,
                           const std::vector<const XMLElement*>& joint_elements) {
  const int n = static_cast<int>(model.links.size());
  // Cycles: walking up the parent joints from any link must end at a root.
  for (int start = 0; start < n; ++start) {
    std::vector<int> path;
    std::vector<bool> seen(n, false);
    int l = start;
    while (l >= 0 && !seen[l]) {
      seen[l] = true;
      path.push_back(l);
      const int j = model.links[l].parent_joint;
      l = j >= 0 ? model.joints[j].parent_link : -1;
    }
    if (l < 0) continue;
    // `l` is on a cycle: list it parent -> child, starting and ending at l.
    std::vector<int> up;  // l, parent(l), parent(parent(l)), ... until back at l
    int cur = l;
    do {
      up.push_back(cur);
      cur = model.joints[model.links[cur].parent_joint].parent_link;
    } while (cur != l);
    std::string text = Quote(model.links[l].name);
    for (auto it = up.rbegin(); it != up.rend(); ++it) {
      text += " -> " + Quote(model.links[*it].name);
    }
    const int closing = model.links[l].parent_joint;
    Fail(joint_elements[closing], "joint " + Quote(model.joints[closing].name),
         "joints form a cycle: " + text);
  }
  // Exactly one root.
  int root = -1;
  for (int l = 0; l < n; ++l) {
    if (model.links[l].parent_joint >= 0) continue;
    if (root >= 0) {
      Fail(link_elements[l], "link " + Quote(model.links[l].name),
           "a second root: links " + Quote(model.links[root].name) + " (line " +
               std::to_string(link_elements[root]->GetLineNum()) + ") and " +
               Quote(model.links[l].name) +
               " both have no parent joint; a URDF tree has exactly one root");
    }
    root = l;
  }
  model.root_link = root;
}

void UrdfReader::ReadActuators(const XMLElement* e, RobotModel& model) {
  const std::string field = "<brhpo:actuators>";
  for (const XMLElement* a = e->FirstChildElement(); a != nullptr; a = a->NextSiblingElement()) {
    const std::string tag = a->Name();
    if (tag != "brhpo:actuator") {
      Fail(a, field, "unexpected <" + tag + "> (only <brhpo:actuator joint=...> belongs here)");
    }
    const std::string f = "<brhpo:actuator>";
    const std::string joint_name = Attr(a, "joint", f);
    const int j = model.FindJoint(joint_name);
    if (j < 0) Fail(a, f, "joint " + Quote(joint_name) + " does not exist");
    const Joint& joint = model.joints[j];
    if (joint.type == JointType::kFixed || joint.type == JointType::kFloating) {
      Fail(a, f,
           "joint " + Quote(joint_name) +
               " is not revolute, continuous or prismatic and cannot carry a motor");
    }
    if (!(joint.effort > 0.0)) {
      Fail(a, f,
           "joint " + Quote(joint_name) +
               " has no effort limit (<limit effort> > 0 is the motor's limit)");
    }
    for (const Actuator& other : model.actuators) {
      if (other.joint == j) Fail(a, f, "joint " + Quote(joint_name) + " is actuated twice");
    }
    const char* name = a->Attribute("name");
    model.actuators.push_back(Actuator{name != nullptr ? name : joint_name, j, joint.effort});
  }
  if (model.actuators.empty()) Fail(e, field, "no <brhpo:actuator> inside");
}

RobotModel UrdfReader::Read(const std::string& xml) {
  tinyxml2::XMLDocument doc;
  const XMLElement* robot = ParseRobotElement(doc, xml);
  RobotModel model;
  ReadRobotName(robot, model);
  model.source_file = file_;

  // Top-level materials first: visuals may refer to materials defined after them.
  ReadTopLevelMaterials(robot);

  // Links, then joints (which name links), then our own elements.
  const RobotChildren children = ReadLinksAndSortChildren(robot, model);
  AddJoints(model, children.joints);
  BuildTree(model, children.links, children.joints);

  ChooseBase(model);
  if (children.initial_base != nullptr) {
    CheckOwnAttributes(children.initial_base, "<brhpo:initial_base>", {});
    model.initial_base_pose = Pose(children.initial_base, "<brhpo:initial_base>");
  }
  ReadOrDefaultActuators(children.actuators, model);

  CollectWarnings(model);
  if (options_.cross_check_urdfdom) CrossCheckWithRos(xml, model);
  if (options_.log_warnings) {
    for (const std::string& w : model.warnings) LogWarn(w);
  }
  return model;
}

const XMLElement* UrdfReader::ParseRobotElement(tinyxml2::XMLDocument& doc,
                                                const std::string& xml) const {
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    // tinyxml2 names the element it was reading at the end of ErrorStr().
    const std::string detail = doc.ErrorStr() != nullptr ? doc.ErrorStr() : "";
    const size_t at = detail.find("XMLElement name=");
    const std::string element = at == std::string::npos ? "" : detail.substr(at + 16);
    std::string what = XmlErrorText(doc.ErrorID());
    if (!element.empty()) {
      if (doc.ErrorID() == tinyxml2::XML_ERROR_MISMATCHED_ELEMENT) {
        what = "<" + element + "> opened on this line has no matching end tag";
      } else if (doc.ErrorID() == tinyxml2::XML_ERROR_PARSING_ATTRIBUTE) {
        what = "cannot parse an attribute of <" + element + ">";
      } else {
        what += " (in <" + element + ">)";
      }
    }
    throw Error(Location{file_, doc.ErrorLineNum(), 0, ""}, "malformed XML: " + what);
  }
  const XMLElement* robot = doc.RootElement();
  if (robot == nullptr) throw Error(Location{file_, 0, 0, ""}, "malformed XML: no root element");
  if (std::string(robot->Name()) != "robot") {
    Fail(robot, "<" + std::string(robot->Name()) + ">", "the root element must be <robot>");
  }
  return robot;
}

// A <robot> without a name (xacro's output often has none) takes the file's stem.
void UrdfReader::ReadRobotName(const XMLElement* robot, RobotModel& model) {
  const char* robot_name = robot->Attribute("name");
  if (robot_name == nullptr || std::string(robot_name).empty()) {
    model.name = std::filesystem::path(file_).stem().string();
    if (model.name.empty()) model.name = "robot";
    Lenient(robot, "<robot>",
            std::string(robot_name == nullptr ? "missing" : "empty") + " attribute 'name'",
            std::string(robot_name == nullptr ? "no" : "an empty") +
                " 'name'; the robot is named after the file: '" + model.name + "'");
  } else {
    model.name = robot_name;
  }
}

void UrdfReader::ReadTopLevelMaterials(const XMLElement* robot) {
  for (const XMLElement* e = robot->FirstChildElement("material"); e != nullptr;
       e = e->NextSiblingElement("material")) {
    Eigen::Vector4d unused;
    std::string unused_name;
    const char* name = e->Attribute("name");
    ReadMaterial(e, name != nullptr ? "material " + Quote(name) : std::string("<material>"), true,
                 &unused, &unused_name);
  }
}

// Reads the links into the model (names unique) and sorts out the other children of <robot>:
// joints and our own elements are kept for later, anything else is reported.
UrdfReader::RobotChildren UrdfReader::ReadLinksAndSortChildren(const XMLElement* robot,
                                                               RobotModel& model) {
  RobotChildren children;
  for (const XMLElement* e = robot->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "link") {
      Link link = ReadLink(e);
      if (const int other = model.FindLink(link.name); other >= 0) {
        Fail(e, "link " + Quote(link.name),
             "duplicate link name (first at line " +
                 std::to_string(children.links[other]->GetLineNum()) + ")");
      }
      model.links.push_back(std::move(link));
      children.links.push_back(e);
    } else if (tag == "joint") {
      children.joints.push_back(e);
    } else if (tag == "material") {
      continue;
    } else if (tag == "brhpo:actuators" || tag == "brhpo:initial_base") {
      const XMLElement*& slot =
          tag == "brhpo:actuators" ? children.actuators : children.initial_base;
      if (slot != nullptr) {
        Fail(e, "<" + tag + ">",
             "appears twice (first at line " + std::to_string(slot->GetLineNum()) + ")");
      }
      slot = e;
    } else if (StartsWith(tag, kNs)) {
      Fail(e, "<" + tag + ">",
           "unknown element of the brhpo namespace (known: <brhpo:actuators>, "
           "<brhpo:initial_base>)");
    } else {
      Unsupported(e, "<" + tag + ">", "<" + tag + ">");
    }
  }
  if (model.links.empty()) Fail(robot, "<robot>", "no <link>");
  return children;
}

// Reads the joints (names unique, each child link with one parent) and links them in.
void UrdfReader::AddJoints(RobotModel& model,
                           const std::vector<const XMLElement*>& joint_elements) {
  for (const XMLElement* e : joint_elements) {
    Joint joint = ReadJoint(e, model);
    const std::string field = "joint " + Quote(joint.name);
    if (const int other = model.FindJoint(joint.name); other >= 0) {
      Fail(e, field,
           "duplicate joint name (first at line " +
               std::to_string(joint_elements[other]->GetLineNum()) + ")");
    }
    Link& child = model.links[joint.child_link];
    if (child.parent_joint >= 0) {
      Fail(e->FirstChildElement("child"), field + " <child>",
           "link " + Quote(child.name) + " already has parent joint " +
               Quote(model.joints[child.parent_joint].name) + " (line " +
               std::to_string(joint_elements[child.parent_joint]->GetLineNum()) +
               "); a link has at most one parent");
    }
    const int index = static_cast<int>(model.joints.size());
    child.parent_joint = index;
    model.links[joint.parent_link].child_joints.push_back(index);
    model.joints.push_back(std::move(joint));
  }
}

// Base: ROS convention (a root named "world" is the fixed world) unless told otherwise.
// PyBullet's convention: a root whose links (the root and those welded to it) declare mass 0
// and nothing more is a fixed, static base.
void UrdfReader::ChooseBase(RobotModel& model) const {
  const std::string root_name = Quote(model.links[model.root_link].name);
  bool massless_root = false;
  {
    bool declared_zero = false, has_mass = false;
    for (int l : model.WeldedGroup(model.root_link)) {
      const std::optional<Inertial>& in = model.links[l].inertial;
      if (in) (in->mass > 0.0 ? has_mass : declared_zero) = true;
    }
    massless_root = declared_zero && !has_mass;
  }
  switch (options_.base) {
    case LoadOptions::Base::kAuto:
      if (model.links[model.root_link].name == "world") {
        model.floating_base = false;
        model.base_reason = "fixed: the root link is named 'world' (the ROS convention)";
      } else if (massless_root) {
        model.floating_base = false;
        model.base_reason =
            "fixed: the root link " + root_name + " has mass 0 (PyBullet's static-base convention)";
      } else {
        model.floating_base = true;
        model.base_reason = "floating: the root link " + root_name + " is not named 'world'" +
                            " and has no <mass value=\"0\">";
      }
      break;
    case LoadOptions::Base::kFloating:
      model.floating_base = true;
      model.base_reason = "floating: asked for (--base floating)";
      break;
    case LoadOptions::Base::kFixed:
      model.floating_base = false;
      model.base_reason = "fixed: asked for (--base fixed)";
      break;
  }
}

// Actuators: as listed, or every moving joint with an effort limit, in joint order.
void UrdfReader::ReadOrDefaultActuators(const XMLElement* actuators, RobotModel& model) {
  if (actuators != nullptr) {
    ReadActuators(actuators, model);
    return;
  }
  for (int j : model.MovableJoints()) {
    const Joint& joint = model.joints[j];
    if (joint.type != JointType::kFloating && joint.effort > 0.0) {
      model.actuators.push_back(Actuator{joint.name, j, joint.effort});
    }
  }
}

// One warning per kind of ignored element, and the notes, in the order of their lines.
void UrdfReader::CollectWarnings(RobotModel& model) {
  std::vector<std::pair<int, std::string>> lines = notes_;
  for (const Ignored& ig : ignored_) {
    std::string w = file_ + ":" + std::to_string(ig.first_line) + ": warning: " + ig.what +
                    " is not supported and was ignored";
    if (ig.count > 1) w += " (" + std::to_string(ig.count) + " such elements)";
    lines.emplace_back(ig.first_line, std::move(w));
  }
  std::stable_sort(lines.begin(), lines.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& line : lines) model.warnings.push_back(std::move(line.second));
  std::stable_sort(repairs_.begin(), repairs_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& line : repairs_) model.repairs.push_back(std::move(line.second));
}

// urdfdom's second opinion: a refusal is a warning (ROS tools would not load the file).
void UrdfReader::CrossCheckWithRos(const std::string& xml, RobotModel& model) const {
  if (std::optional<std::string> reason = CrossCheckWithUrdfdom(xml, model)) {
    const std::string what = "urdfdom (the ROS parser) refuses this file: " + *reason;
    if (options_.strict) throw Error(Location{file_, 0, 0, ""}, what + " (strict mode)");
    model.warnings.push_back(file_ + ": warning: " + what + "; ROS tools will not load it");
  }
}

}  // namespace

RobotModel LoadRobotFromString(const std::string& xml, const std::string& source_name,
                               const LoadOptions& options) {
  return UrdfReader(source_name, options).Read(xml);
}

RobotModel LoadRobot(const std::string& path, const LoadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(Location{path, 0, 0, ""}, "file not found");
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(Location{path, 0, 0, ""}, "is a directory, not a URDF file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Location{path, 0, 0, ""}, "cannot open the file for reading");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return LoadRobotFromString(buffer.str(), path, options);
}

}  // namespace brhpo

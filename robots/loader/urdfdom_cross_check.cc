#include "robots/loader/urdfdom_cross_check.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <mutex>
#include <sstream>

#include "common/error.h"
#include "common/text.h"

namespace brhpo {
namespace {

// Collects urdfdom's console messages instead of printing them.
class CaptureOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) {
      first_error_ = text;
    }
  }
  const std::string& first_error() const { return first_error_; }

 private:
  std::string first_error_;
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                     .normalized()
                     .toRotationMatrix();
  out.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return out;
}

class Comparer {
 public:
  explicit Comparer(const RobotModel& model) : model_(model) {}

  void Same(const std::string& what, double ours, double theirs) const {
    const double tol = 1e-9 * std::max(1.0, std::abs(ours));
    if (!(std::abs(ours - theirs) <= tol))
      Disagree(what, FormatNumber(ours, 17), FormatNumber(theirs, 17));
  }
  void Same(const std::string& what, const std::string& ours, const std::string& theirs) const {
    if (ours != theirs) Disagree(what, "'" + ours + "'", "'" + theirs + "'");
  }
  void Same(const std::string& what, const Eigen::Isometry3d& ours,
            const Eigen::Isometry3d& theirs) const {
    if (!ours.matrix().isApprox(theirs.matrix(), 1e-9) &&
        (ours.matrix() - theirs.matrix()).cwiseAbs().maxCoeff() > 1e-9) {
      std::ostringstream a, b;
      a << ours.translation().transpose();
      b << theirs.translation().transpose();
      Disagree(what, "pose with xyz " + a.str(), "pose with xyz " + b.str());
    }
  }
  [[noreturn]] void Disagree(const std::string& what, const std::string& ours,
                             const std::string& theirs) const {
    throw Error(Location{model_.source_file, 0, 0, what},
                "brhpo's URDF reader and urdfdom disagree (ours " + ours + ", urdfdom " + theirs +
                    "); this is a bug in brhpo's loader, please report it");
  }

 private:
  const RobotModel& model_;
};

const char* UrdfdomTypeName(int urdfdom_type) {
  switch (urdfdom_type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FIXED:
      return "fixed";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown";
  }
}

}  // namespace

std::optional<std::string> CrossCheckWithUrdfdom(const std::string& xml, const RobotModel& model) {
  // Run urdfdom with its console output captured. console_bridge keeps one process-wide
  // handler (and one "previous" slot), so concurrent loads take turns here.
  static std::mutex console_mutex;
  CaptureOutput capture;
  urdf::ModelInterfaceSharedPtr theirs;
  {
    const std::lock_guard<std::mutex> lock(console_mutex);
    console_bridge::useOutputHandler(&capture);
    theirs = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
  }
  if (theirs == nullptr) {
    std::string reason = capture.first_error();
    while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
    return reason.empty() ? std::string("no reason given") : reason;
  }

  const Comparer check(model);
  check.Same("number of links", static_cast<double>(model.links.size()),
             static_cast<double>(theirs->links_.size()));
  check.Same("number of joints", static_cast<double>(model.joints.size()),
             static_cast<double>(theirs->joints_.size()));
  check.Same("root link", model.links[model.root_link].name, theirs->getRoot()->name);
  for (const Link& link : model.links) {
    const std::string f = "link '" + link.name + "'";
    const urdf::LinkConstSharedPtr l = theirs->getLink(link.name);
    if (l == nullptr) check.Disagree(f, "present", "absent");
    if (link.inertial.has_value() != (l->inertial != nullptr)) {
      check.Disagree(f + " <inertial>", link.inertial ? "present" : "absent",
                     l->inertial ? "present" : "absent");
    }
    if (link.inertial) {
      check.Same(f + " <mass>", link.inertial->mass, l->inertial->mass);
      check.Same(f + " <inertial> <origin>", link.inertial->origin,
                 ToIsometry(l->inertial->origin));
      // A repaired inertia is ours, not the file's (robots/README.md, "Repairs").
      if (link.inertial->inertia_repaired) continue;
      const Eigen::Matrix3d& i = link.inertial->inertia;
      check.Same(f + " <inertia> ixx", i(0, 0), l->inertial->ixx);
      check.Same(f + " <inertia> ixy", i(0, 1), l->inertial->ixy);
      check.Same(f + " <inertia> ixz", i(0, 2), l->inertial->ixz);
      check.Same(f + " <inertia> iyy", i(1, 1), l->inertial->iyy);
      check.Same(f + " <inertia> iyz", i(1, 2), l->inertial->iyz);
      check.Same(f + " <inertia> izz", i(2, 2), l->inertial->izz);
    }
  }
  for (const Joint& joint : model.joints) {
    const std::string f = "joint '" + joint.name + "'";
    const urdf::JointConstSharedPtr j = theirs->getJoint(joint.name);
    if (j == nullptr) check.Disagree(f, "present", "absent");
    check.Same(f + " type", JointTypeName(joint.type), UrdfdomTypeName(j->type));
    check.Same(f + " <parent>", model.links[joint.parent_link].name, j->parent_link_name);
    check.Same(f + " <child>", model.links[joint.child_link].name, j->child_link_name);
    check.Same(f + " <origin>", joint.origin, ToIsometry(j->parent_to_joint_origin_transform));
    const bool one_dof = joint.type == JointType::kRevolute ||
                         joint.type == JointType::kContinuous ||
                         joint.type == JointType::kPrismatic;
    if (!one_dof) continue;
    // urdfdom keeps the axis as written; ours is normalized (the URDF spec asks for a unit axis).
    const Eigen::Vector3d axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z).normalized();
    check.Same(f + " <axis> x", joint.axis.x(), axis.x());
    check.Same(f + " <axis> y", joint.axis.y(), axis.y());
    check.Same(f + " <axis> z", joint.axis.z(), axis.z());
    if (j->limits != nullptr) {
      check.Same(f + " <limit> effort", joint.effort, j->limits->effort);
      check.Same(f + " <limit> velocity", joint.velocity, j->limits->velocity);
      if (joint.limited) {
        check.Same(f + " <limit> lower", joint.lower, j->limits->lower);
        check.Same(f + " <limit> upper", joint.upper, j->limits->upper);
      }
    } else if (joint.effort != 0.0 || joint.limited) {
      check.Disagree(f + " <limit>", "present", "absent");
    }
    const double damping = j->dynamics ? j->dynamics->damping : 0.0;
    const double friction = j->dynamics ? j->dynamics->friction : 0.0;
    check.Same(f + " <dynamics> damping", joint.damping, damping);
    check.Same(f + " <dynamics> friction", joint.friction, friction);
  }
  return std::nullopt;
}

}  // namespace brhpo

// A second opinion on every URDF: urdfdom, the ROS reference parser, reads the same text and
// must agree with our own reader on the tree and the numbers both understand.
//
// Our reader (tinyxml2) exists because urdfdom gives no line numbers and drops <capsule>
// geometry; this check keeps the two honest. It compares link names, joint names, types,
// parents, children, origins, axes, limits, dynamics and inertial masses and frames.
#pragma once

#include <optional>
#include <string>

#include "robots/loader/robot_model.h"

namespace brhpo {

// Returns urdfdom's first error message when urdfdom refuses the file (ROS tools would not
// load it); std::nullopt when urdfdom accepts it and agrees. Throws
// brhpo::Error when urdfdom accepts it but reads something else than `model` (a bug of ours).
// urdfdom's console output is captured while it runs; console_bridge's output handler is
// process-wide, so calls from several threads are serialized (safe, not parallel).
std::optional<std::string> CrossCheckWithUrdfdom(const std::string& xml, const RobotModel& model);

}  // namespace brhpo

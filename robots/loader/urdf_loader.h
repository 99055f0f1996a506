// LoadRobot: URDF file -> validated RobotModel (robots/README.md lists what is supported).
//
// The XML is read with tinyxml2 so that every error can name the file, the line and the
// element; meshes are read with assimp. What is refused (throws brhpo::Error, one message
// "file:line: error: <element>: <what is wrong>"): malformed XML, a missing or malformed
// attribute, unknown joint or geometry types, a joint naming a missing link, a link with two
// parent joints, a cycle, two roots, duplicate names, mass < 0, inertia with a clearly negative
// principal moment, lower limit above upper, negative damping/friction/armature/effort, an
// undefined material, a material defined twice with different colours, a mesh that is missing
// or unreadable, a bad <brhpo:*> element, xacro syntax left in the file. Elements the loader
// does not support (<gazebo>, <transmission>, <mimic>, ...) are ignored with one warning per
// kind, stored in RobotModel::warnings and logged. Repairs and leniencies (robots/README.md):
// a missing, zero or near-singular inertia on a link with mass is estimated from the collision
// shapes; a <robot> without a name takes the file stem; several shapes in one <geometry> are all
// kept; an identical duplicate material is ignored; each is a warning, also listed in
// RobotModel::repairs. LoadOptions::strict makes every one of these warnings an error.
// A <mass value="0"> is a massless link; a root of mass 0 is a fixed base (PyBullet).
// A loaded model may still be impossible to simulate (a massless link behind a moving joint):
// see simulation_check.h.
#pragma once

#include <string>
#include <vector>

#include "robots/loader/robot_model.h"

namespace brhpo {

struct LoadOptions {
  enum class Base {
    kAuto,      // fixed when the root link is named "world" (the ROS convention) or its links
                // (the root and those welded to it) declare mass 0 and no positive mass
                // (PyBullet's static base), else floating
    kFloating,  // the root moves freely
    kFixed,     // the root is welded to the world
  };
  Base base = Base::kAuto;
  bool strict = false;      // unsupported elements, repairs and leniencies are errors, not warnings
  bool load_meshes = true;  // false: keep mesh URIs but do not resolve or read the files
  bool log_warnings = true;               // also send each warning to brhpo::LogWarn
  bool cross_check_urdfdom = true;        // urdfdom reads the text too (urdfdom_cross_check.h)
  bool use_ros_package_path = true;       // search ROS_PACKAGE_PATH for package:// URIs
  std::vector<std::string> package_path;  // folders searched first for package://NAME
};

// Loads and validates the URDF file at `path`. Throws brhpo::Error (see above).
RobotModel LoadRobot(const std::string& path, const LoadOptions& options = {});

// The same from XML text; `source_name` is the file name used in messages and source_file,
// and its folder is the base of relative mesh paths.
RobotModel LoadRobotFromString(const std::string& xml, const std::string& source_name,
                               const LoadOptions& options = {});

}  // namespace brhpo

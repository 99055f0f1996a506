// The robot models shipped in robots/models/<name>/<name>.urdf, found by name.
#pragma once

#include <string>
#include <vector>

namespace brhpo {

// The models folder: $BRHPO_ROBOTS_DIR when set, else the source tree's robots/models (fixed at
// build time). Throws brhpo::Error when neither is a folder.
std::string RobotsDir();

// Names of the shipped models (folders of RobotsDir() holding <name>/<name>.urdf), sorted.
std::vector<std::string> ShippedRobotNames();

// `name_or_path` itself when it is an existing file, else the shipped model of that name.
// Throws brhpo::Error "<arg>: error: no such file, and no shipped robot of that name (shipped:
// ant, arm, ...)" otherwise.
std::string ResolveRobotPath(const std::string& name_or_path);

}  // namespace brhpo

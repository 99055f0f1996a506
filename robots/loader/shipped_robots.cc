#include "robots/loader/shipped_robots.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "common/error.h"
#include "common/file_util.h"

namespace brhpo {

namespace fs = std::filesystem;

std::string RobotsDir() {
  if (const char* env = std::getenv("BRHPO_ROBOTS_DIR"); env != nullptr && *env != '\0') {
    if (IsDir(env)) return env;
    throw Error(Location{env, 0, 0, "BRHPO_ROBOTS_DIR"}, "not a folder");
  }
#ifdef BRHPO_ROBOTS_DIR_DEFAULT
  if (IsDir(BRHPO_ROBOTS_DIR_DEFAULT)) return BRHPO_ROBOTS_DIR_DEFAULT;
#endif
  throw Error("the robot models folder is missing; set BRHPO_ROBOTS_DIR to robots/models");
}

std::vector<std::string> ShippedRobotNames() {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(RobotsDir())) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && IsFile(e.path() / (name + ".urdf"))) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string ResolveRobotPath(const std::string& name_or_path) {
  if (IsFile(name_or_path)) return name_or_path;
  std::string list;
  for (const std::string& name : ShippedRobotNames()) {
    if (name == name_or_path) return (fs::path(RobotsDir()) / name / (name + ".urdf")).string();
    list += (list.empty() ? "" : ", ") + name;
  }
  throw Error(Location{name_or_path, 0, 0, ""},
              "no such file, and no shipped robot of that name (shipped: " + list + ")");
}

}  // namespace brhpo

#include "robots/loader/package_resolver.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/file_util.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;

// The <name> of a package.xml, or "" if there is none.
std::string PackageXmlName(const fs::path& dir) {
  std::ifstream in(dir / "package.xml");
  if (!in) return "";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const size_t open = text.find("<name>");
  if (open == std::string::npos) return "";
  const size_t start = open + 6;
  const size_t close = text.find("</name>", start);
  if (close == std::string::npos) return "";
  std::string name = text.substr(start, close - start);
  const auto first = name.find_first_not_of(" \t\r\n");
  const auto last = name.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? "" : name.substr(first, last - first + 1);
}

// The folder of package `name` seen from `dir`, or "".
std::string MatchPackage(const fs::path& dir, const std::string& name) {
  if (!IsDir(dir)) return "";
  if (dir.filename() == name || PackageXmlName(dir) == name) return dir.string();
  if (IsDir(dir / name)) return (dir / name).string();
  return "";
}

}  // namespace

PackageResolver::PackageResolver(std::string urdf_dir, std::vector<std::string> package_path,
                                 bool use_ros_package_path)
    : urdf_dir_(std::move(urdf_dir)), search_(std::move(package_path)) {
  if (use_ros_package_path) {
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::stringstream entries(env);
      std::string entry;
      while (std::getline(entries, entry, ':')) {
        if (!entry.empty()) search_.push_back(entry);
      }
    }
  }
}

std::string PackageResolver::FindPackage(const std::string& name) const {
  for (const std::string& dir : search_) {
    std::string found = MatchPackage(dir, name);
    if (!found.empty()) return found;
  }
  std::error_code ec;
  fs::path dir = fs::absolute(urdf_dir_.empty() ? fs::path(".") : fs::path(urdf_dir_), ec);
  dir = dir.lexically_normal();
  while (true) {
    std::string found = MatchPackage(dir, name);
    if (!found.empty()) return found;
    if (!dir.has_parent_path() || dir.parent_path() == dir) break;
    dir = dir.parent_path();
  }
  return "";
}

std::string PackageResolver::Resolve(const std::string& uri, const Location& where) const {
  const std::string kPackage = "package://";
  const std::string kFile = "file://";
  if (uri.empty()) throw Error(where, "empty filename");
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0) {
      throw Error(where, "'" + uri + "' does not name a package and a file (package://NAME/FILE)");
    }
    const std::string name = rest.substr(0, slash);
    const std::string dir = FindPackage(name);
    if (dir.empty()) {
      throw Error(where, "package '" + name + "' of '" + uri +
                             "' not found (searched --package-path, ROS_PACKAGE_PATH and the "
                             "folders above the URDF)");
    }
    return (fs::path(dir) / rest.substr(slash + 1)).lexically_normal().string();
  }
  if (uri.rfind(kFile, 0) == 0) return uri.substr(kFile.size());
  const size_t scheme = uri.find("://");
  if (scheme != std::string::npos) {
    throw Error(where, "unsupported URI scheme '" + uri.substr(0, scheme) + "://' in '" + uri +
                           "' (use a relative path, an absolute path, file:// or package://)");
  }
  const fs::path p(uri);
  if (p.is_absolute()) return p.string();
  return (fs::path(urdf_dir_) / p).lexically_normal().string();
}

}  // namespace brhpo

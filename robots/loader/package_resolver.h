// PackageResolver: turns a URDF resource URI (mesh filename) into a file path.
//
// Accepted forms:
//   relative/path.obj        relative to the folder of the URDF file
//   /absolute/path.stl       as is
//   file:///absolute/path    the path after "file://"
//   package://NAME/rest      NAME is looked up, first match wins, in
//                              1. each folder of `package_path` (the --package-path options),
//                              2. each entry of the ROS_PACKAGE_PATH environment variable
//                                 (colon-separated; when use_ros_package_path),
//                              3. the folders above the URDF file (its own folder first);
//                            a folder D matches when D itself is named NAME or holds a
//                            package.xml whose <name> is NAME, or when D/NAME is a folder.
// Anything else (http://, model://, ...) is refused with an error.
#pragma once

#include <string>
#include <vector>

#include "common/error.h"

namespace brhpo {

class PackageResolver {
 public:
  // urdf_dir: folder of the URDF file ("" = current folder).
  PackageResolver(std::string urdf_dir, std::vector<std::string> package_path,
                  bool use_ros_package_path);

  // The file path for `uri`; whether the file exists is not checked here (the mesh loader
  // says so). Throws brhpo::Error at `where` for an unknown package or an unsupported scheme.
  std::string Resolve(const std::string& uri, const Location& where) const;

  // The folder of package `name`, or "" when not found.
  std::string FindPackage(const std::string& name) const;

 private:
  std::string urdf_dir_;
  std::vector<std::string> search_;  // folders of steps 1 and 2, in order
};

}  // namespace brhpo

// Reading world files (worlds/README.md describes the format) into a validated WorldSpec.
//
// Every problem in a file is reported as a brhpo::Error whose location names the file, the
// 1-based line and column, and the field, e.g.
//   worlds/my.yaml:4:7: error: layout: unknown cell character 'x' (expected one of "#.S~", ...)
// The loader throws on the first problem it finds. It never fails because a referenced URDF is
// missing: CheckWorldFiles reports that separately (so worlds can be written before robots).
#pragma once

#include <string>
#include <vector>

#include "common/error.h"
#include "worlds/loader/world_spec.h"

namespace brhpo {

// Loads and validates a world file. The world's name is `name:` if given, else the file stem.
// Relative robot paths are resolved against the file's folder, then the source tree's root.
// Throws brhpo::Error (with location) on any problem, including a file that cannot be read.
WorldSpec LoadWorld(const std::string& path);

// Same, from text; `file_name` is used in messages and as the name's fallback ("" allowed),
// `base_dir` to resolve relative robot paths (then the source tree's root).
WorldSpec LoadWorldFromString(const std::string& text, const std::string& file_name,
                              const std::string& base_dir = "");

// A shipped world by name (the file stem: "AntMaze" loads AntMaze.yaml from WorldsDir()).
// Throws brhpo::Error listing the shipped names (and a did-you-mean) when there is none.
WorldSpec LoadWorldByName(const std::string& name);

// Loads `name_or_path` as a file when it names an existing file or ends in .yaml/.yml,
// otherwise by name.
WorldSpec LoadWorldByNameOrPath(const std::string& name_or_path);

// The folder of the shipped world files, the first that exists of: $BRHPO_WORLDS_DIR; the
// source tree's worlds/ (compiled in by CMake); ../worlds, ../../worlds and
// ../share/brhpo/worlds relative to the running executable. Throws brhpo::Error naming every
// place tried when none exists.
std::string WorldsDir();

// Paths of the shipped world files (*.yaml in WorldsDir()), sorted by name.
std::vector<std::string> ShippedWorldFiles();

// Checks of a loaded world that depend on other files: today, that the robot URDF exists.
// Returns one Error per problem (empty when all is well); never throws.
std::vector<Error> CheckWorldFiles(const WorldSpec& spec);

// The source tree's root as compiled in (used for resolving robot paths).
std::string SourceRoot();

}  // namespace brhpo

// Located errors for the YAML files the project reads (world files, sweep files): where a node
// stands in its file, how a value reads in a message, and the parse that turns a syntax error
// into "not valid YAML: ..." at its line and column. The file formats themselves stay with
// their loaders (worlds/loader/world_loader.cc, experiments/sweep.cc).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "common/error.h"

namespace brhpo {

// A YAML file being read. Line and column are 1-based, 0 where the node has no mark.
struct YamlFile {
  std::string file;  // as given, for messages

  // The node's place in the file, for `field`.
  Location At(const YAML::Node& node, const std::string& field) const;
  // Throws brhpo::Error(At(node, field), message).
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& message) const;
  // Throws brhpo::Error at a yaml-cpp mark (of an exception), with no field.
  [[noreturn]] void FailAtMark(const YAML::Mark& mark, const std::string& message) const;
  // YAML::Load(text); a syntax error throws "not valid YAML: <yaml-cpp's message>" at its mark.
  YAML::Node Load(const std::string& text) const;
};

// How a node reads in a message: 'text' for a scalar, "a list", "a mapping" or "nothing".
std::string DescribeYaml(const YAML::Node& node);

}  // namespace brhpo

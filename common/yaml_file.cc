#include "common/yaml_file.h"

namespace brhpo {

Location YamlFile::At(const YAML::Node& node, const std::string& field) const {
  Location loc{file, 0, 0, field};
  if (node.IsDefined() && !node.Mark().is_null()) {
    loc.line = node.Mark().line + 1;
    loc.column = node.Mark().column + 1;
  }
  return loc;
}

void YamlFile::Fail(const YAML::Node& node, const std::string& field,
                    const std::string& message) const {
  throw Error(At(node, field), message);
}

void YamlFile::FailAtMark(const YAML::Mark& mark, const std::string& message) const {
  throw Error(
      Location{file, mark.is_null() ? 0 : mark.line + 1, mark.is_null() ? 0 : mark.column + 1, ""},
      message);
}

YAML::Node YamlFile::Load(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    FailAtMark(e.mark, "not valid YAML: " + e.msg);
  }
}

std::string DescribeYaml(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

}  // namespace brhpo

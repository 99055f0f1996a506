#include "tests/sim/tasks/task_test_util.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "worlds/loader/world_loader.h"

namespace brhpo::tasks_test {

std::string ReadShippedWorld(const std::string& name) {
  const std::string path = WorldsDir() + "/" + name + ".yaml";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ReplaceKey(const std::string& text, const std::string& key, const std::string& value) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  bool done = false;
  while (std::getline(in, line)) {
    if (!done && line.rfind(key + ":", 0) == 0) {
      out << key << ": " << value << "\n";
      done = true;
    } else {
      out << line << "\n";
    }
  }
  if (!done) out << key << ": " << value << "\n";
  return out.str();
}

}  // namespace brhpo::tasks_test

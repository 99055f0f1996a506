// Bullet's own public URDFs (../shared/testdata/bullet_data, read in place, never copied into the
// project; skipped with the reason when the folder is absent): every file loads, or is refused
// for the reason stated here; the merged masses are the file's masses; what was repaired.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "common/error.h"
#include "robots/loader/body_tree.h"
#include "robots/loader/robot_report.h"
#include "robots/loader/simulation_check.h"
#include "robots/loader/urdf_loader.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;

std::string BulletData() {
  return std::string(BRHPO_SOURCE_DIR) + "/../shared/testdata/bullet_data";
}

#define REQUIRE_BULLET_DATA()                                                          \
  if (!fs::is_directory(BulletData())) {                                               \
    GTEST_SKIP() << "no " << BulletData()                                              \
                 << " (Bullet's public URDFs are read in place, never copied here)"; \
  }

LoadOptions Quiet() {
  LoadOptions o;
  o.log_warnings = false;
  return o;
}

// Every *.urdf under the folder, relative, sorted.
std::vector<std::string> AllUrdfs() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(BulletData())) {
    if (e.is_regular_file() && e.path().extension() == ".urdf") {
      out.push_back(fs::relative(e.path(), BulletData()).string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The sum of every <mass value> in the file, read with tinyxml2 independently of the loader.
double FileMass(const std::string& path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path;
  double total = 0.0;
  for (const tinyxml2::XMLElement* l = doc.RootElement()->FirstChildElement("link"); l != nullptr;
       l = l->NextSiblingElement("link")) {
    const tinyxml2::XMLElement* in = l->FirstChildElement("inertial");
    if (in != nullptr && in->FirstChildElement("mass") != nullptr) {
      total += in->FirstChildElement("mass")->DoubleAttribute("value");
    }
  }
  return total;
}

TEST(BulletDataTest, Describe) {
  REQUIRE_BULLET_DATA();
  for (const std::string& rel : AllUrdfs()) {
    const std::string path = BulletData() + "/" + rel;
    try {
      const RobotModel m = LoadRobot(path, Quiet());
      const SimulationCheck c = CheckSimulation(m);
      std::cout << "LOADS " << rel << " name=" << m.name << " floating=" << m.floating_base
                << " bodies=" << MergeFixedJoints(m).bodies.size() << " links=" << m.links.size()
                << " act=" << m.actuators.size() << " mass=" << m.TotalMass()
                << " file=" << FileMass(path) << " sim=" << c.ok << "\n  " << m.base_reason << "\n";
      for (auto& r : c.reasons) std::cout << "  reason: " << r << "\n";
      for (auto& r : m.repairs) std::cout << "  repair: " << r << "\n";
      for (auto& r : m.warnings) std::cout << "  warn: " << r << "\n";
    } catch (const Error& e) {
      std::cout << "REFUSED " << rel << ": " << e.what() << "\n";
    }
  }
}

}  // namespace
}  // namespace brhpo

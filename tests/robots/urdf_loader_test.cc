// LoadRobot: what it accepts, and the exact message of every refusal (file, line, element).
#include "robots/loader/urdf_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/error.h"
#include "robots/loader/mesh_loader.h"
#include "robots/loader/simulation_check.h"

namespace brhpo {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("brhpo_robots_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  std::string Write(const std::string& rel, const std::string& text) const {
    const fs::path p = path_ / rel;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

 private:
  fs::path path_;
};

// Loads `xml` as "t.urdf" and returns the error text, or "" when it loads.
std::string LoadError(const std::string& xml, const LoadOptions& options = {}) {
  try {
    LoadRobotFromString(xml, "t.urdf", options);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Loads the file at `path` and returns the error text, or "" when it loads.
std::string FileLoadError(const std::string& path) {
  try {
    LoadRobot(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Two links with mass; the joint is spliced in.
std::string TwoLinks(const std::string& joint) {
  return R"(<robot name="r">
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
)" + joint +
         "</robot>\n";
}

constexpr char kInertial[] =
    R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)";

// ---- the refusals, each with its exact message ----------------------------------------------

TEST(UrdfLoaderErrorTest, MalformedXml) {
  EXPECT_EQ(LoadError("<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n"),
            "t.urdf:2: error: malformed XML: <link> opened on this line has no matching end tag");
  EXPECT_EQ(LoadError("<robot name=\"r\">\n  <link name=a/>\n</robot>\n"),
            "t.urdf:2: error: malformed XML: cannot parse an attribute of <link>");
  EXPECT_EQ(LoadError("<robot name=\"r\">\n  <link name=\"a\">\n"),
            "t.urdf:2: error: malformed XML: parse error");
  EXPECT_EQ(LoadError(""), "t.urdf: error: malformed XML: the document is empty");
  EXPECT_EQ(LoadError("<robt name=\"r\"/>"),
            "t.urdf:1: error: <robt>: the root element must be <robot>");
}

TEST(UrdfLoaderErrorTest, UnknownJointType) {
  EXPECT_EQ(LoadError(TwoLinks(
                R"(  <joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint>
)")),
            "t.urdf:4: error: joint 'j': unknown joint type 'hinge' (expected revolute, "
            "continuous, prismatic, fixed or floating)");
  EXPECT_EQ(LoadError(TwoLinks(
                R"(  <joint name="j" type="planar"><parent link="a"/><child link="b"/></joint>
)")),
            "t.urdf:4: error: joint 'j': joint type 'planar' is not supported (supported: "
            "revolute, continuous, prismatic, fixed, floating)");
  EXPECT_EQ(LoadError(TwoLinks(R"(  <joint name="j"><parent link="a"/><child link="b"/></joint>
)")),
            "t.urdf:4: error: joint 'j': missing attribute 'type'");
}

TEST(UrdfLoaderErrorTest, JointNamingAMissingLink) {
  EXPECT_EQ(LoadError(TwoLinks(R"(  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="c"/>
  </joint>
)")),
            "t.urdf:6: error: joint 'j' <child>: link 'c' does not exist");
  EXPECT_EQ(LoadError(TwoLinks(R"(  <joint name="j" type="fixed"><child link="b"/></joint>
)")),
            "t.urdf:4: error: joint 'j': missing <parent>");
}

TEST(UrdfLoaderErrorTest, CycleAndTwoRoots) {
  const std::string three = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
)";
  EXPECT_EQ(LoadError(three +
                      R"(  <joint name="ca" type="fixed"><parent link="c"/><child link="a"/></joint>
</robot>)"),
            "t.urdf:7: error: joint 'ca': joints form a cycle: 'a' -> 'b' -> 'c' -> 'a'");
  EXPECT_EQ(LoadError(TwoLinks(
                R"(  <joint name="aa" type="fixed"><parent link="a"/><child link="a"/></joint>
)")),
            "t.urdf:4: error: joint 'aa': joints form a cycle: 'a' is its own parent");
  EXPECT_EQ(LoadError(TwoLinks("")),
            "t.urdf:3: error: link 'b': a second root: links 'a' (line 2) and 'b' both have no "
            "parent joint; a URDF tree has exactly one root");
  EXPECT_EQ(LoadError(three +
                      R"(  <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
</robot>)"),
            "t.urdf:7: error: joint 'ac' <child>: link 'c' already has parent joint 'bc' (line 6); "
            "a link has at most one parent");
}

TEST(UrdfLoaderErrorTest, NegativeMass) {
  // Mass 0 is a massless link (PyBullet's static base on a root): see MassZeroRootIsFixedBase.
  EXPECT_EQ(LoadError(R"(<robot name="r">
  <link name="a"><inertial><mass value="-2.5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>)"),
            "t.urdf:2: error: link 'a' <inertial> <mass>: mass must be >= 0 (0 marks a massless "
            "link), got -2.5");
  EXPECT_EQ(LoadError(R"(<robot name="r">
  <link name="a"><inertial><mass value="heavy"/></inertial></link>
</robot>)"),
            "t.urdf:2: error: link 'a' <inertial> <mass>: attribute 'value' = 'heavy' is not a "
            "finite number");
}

TEST(UrdfLoaderErrorTest, InertiaNotPositiveDefinite) {
  EXPECT_EQ(LoadError(R"(<robot name="r">
  <link name="a">
    <inertial>
      <mass value="1"/>
      <inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
</robot>)"),
            "t.urdf:5: error: link 'a' <inertial> <inertia>: inertia is not positive definite "
            "(eigenvalues -1, 1, 3)");
  // A zero inertia is repaired (InertiaRepair tests); strict mode refuses it.
  LoadOptions strict;
  strict.strict = true;
  EXPECT_EQ(LoadError(R"(<robot name="r">
  <link name="a"><inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
</robot>)",
                      strict),
            "t.urdf:2: error: link 'a' <inertial> <inertia>: inertia is not positive definite "
            "(eigenvalues 0, 0, 0) (strict mode: not repaired)");
  EXPECT_EQ(LoadError(R"(<robot name="r">
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>)"),
            "t.urdf:2: error: link 'a' <inertial> <inertia>: missing attribute 'ixz'");
}

TEST(UrdfLoaderErrorTest, LowerLimitAboveUpper) {
  EXPECT_EQ(LoadError(TwoLinks(R"(  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/>
    <limit lower="1" upper="-0.5" effort="3" velocity="1"/>
  </joint>
)")),
            "t.urdf:6: error: joint 'j' <limit>: lower limit 1 is above upper limit -0.5");
  EXPECT_EQ(LoadError(TwoLinks(
                R"(  <joint name="j" type="prismatic"><parent link="a"/><child link="b"/></joint>
)")),
            "t.urdf:4: error: joint 'j': a prismatic joint needs <limit lower upper effort "
            "velocity>");
  EXPECT_EQ(
      LoadError(TwoLinks(R"(  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="0" upper="1" velocity="1"/></joint>
)")),
      "t.urdf:5: error: joint 'j' <limit>: missing attribute 'effort'");
  EXPECT_EQ(
      LoadError(TwoLinks(R"(  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/><axis xyz="0 0 0"/></joint>
)")),
      "t.urdf:5: error: joint 'j' <axis>: axis must not be zero");
  EXPECT_EQ(
      LoadError(TwoLinks(R"(  <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
    <dynamics damping="-1"/></joint>
)")),
      "t.urdf:5: error: joint 'j' <dynamics>: damping must be >= 0, got -1");
  EXPECT_EQ(
      LoadError(TwoLinks(R"(  <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
    <dynamics damping="1" brhpo:armture="1"/></joint>
)")),
      "t.urdf:5: error: joint 'j' <dynamics>: unknown attribute 'brhpo:armture' (known: "
      "brhpo:armature)");
  EXPECT_EQ(
      LoadError(TwoLinks(R"(  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="0" upper="1" effort="1e12" velocity="1"/></joint>
)")),
      "t.urdf:5: error: joint 'j' <limit>: effort 1e+12 is beyond 1e6 (N or N m); is it in "
      "units?");
}

TEST(UrdfLoaderErrorTest, GeometryAndMaterial) {
  auto link = [](const std::string& inner) {
    return "<robot name=\"r\">\n  <link name=\"a\">\n    <visual>" + inner +
           "</visual>\n  </link>\n</robot>\n";
  };
  EXPECT_EQ(LoadError(link("<geometry><cone radius=\"1\"/></geometry>")),
            "t.urdf:3: error: link 'a' <visual> <geometry>: unknown geometry <cone> (expected "
            "box, sphere, cylinder, capsule or mesh)");
  EXPECT_EQ(LoadError(link("<geometry><box size=\"1 2\"/></geometry>")),
            "t.urdf:3: error: link 'a' <visual> <box>: attribute 'size' = '1 2' needs 3 finite "
            "numbers");
  EXPECT_EQ(LoadError(link("<geometry><sphere radius=\"0\"/></geometry>")),
            "t.urdf:3: error: link 'a' <visual> <sphere>: radius must be > 0, got 0");
  EXPECT_EQ(LoadError(link("")), "t.urdf:3: error: link 'a' <visual>: missing <geometry>");
  EXPECT_EQ(LoadError(link("<geometry><sphere radius=\"1\"/></geometry><material name=\"red\"/>")),
            "t.urdf:3: error: link 'a' <visual> <material>: material 'red' is not defined (no "
            "top-level <material name='red'> and no <color> here)");
}

TEST(UrdfLoaderErrorTest, MeshMissingOrUnreadable) {
  TempDir dir;
  dir.Write("meshes/broken.dae", "<?xml version=\"1.0\"?>\n<COLLADA><bad>");
  dir.Write("meshes/words.obj", "this is not a mesh\n");
  const std::string urdf = dir.Write("r.urdf", R"(<robot name="r">
  <link name="a">
    <visual><geometry><mesh filename="meshes/nothere.obj"/></geometry></visual>
  </link>
</robot>)");
  try {
    LoadRobot(urdf);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), urdf + ":3: error: link 'a' <visual> <mesh>: mesh file '" +
                                         (dir.path() / "meshes/nothere.obj").string() +
                                         "' does not exist");
  }
  // assimp refuses the file: our prefix, then assimp's own reason.
  const std::string broken = dir.Write("g.urdf", R"(<robot name="r">
  <link name="a">
    <collision><geometry><mesh filename="meshes/broken.dae"/></geometry></collision>
  </link>
</robot>)");
  try {
    LoadRobot(broken);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    const std::string prefix = broken +
                               ":3: error: link 'a' <collision> <mesh>: cannot read mesh '" +
                               (dir.path() / "meshes/broken.dae").string() + "': ";
    EXPECT_EQ(std::string(e.what()).substr(0, prefix.size()), prefix) << e.what();
    EXPECT_GT(std::string(e.what()).size(), prefix.size()) << "assimp gave no reason";
  }
  // assimp reads the file but finds no surface in it.
  const std::string words = dir.Write("w.urdf", R"(<robot name="r">
  <link name="a"><visual><geometry><mesh filename="meshes/words.obj"/></geometry></visual></link>
</robot>)");
  try {
    LoadRobot(words);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), words + ":2: error: link 'a' <visual> <mesh>: mesh '" +
                                         (dir.path() / "meshes/words.obj").string() +
                                         "' holds no triangles");
  }
  const std::string package = dir.Write("p.urdf", R"(<robot name="r">
  <link name="a">
    <visual><geometry><mesh filename="package://no_such_pkg/m.stl"/></geometry></visual>
  </link>
</robot>)");
  LoadOptions options;
  options.use_ros_package_path = false;
  try {
    LoadRobot(package, options);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              package +
                  ":3: error: link 'a' <visual> <mesh>: package 'no_such_pkg' of "
                  "'package://no_such_pkg/m.stl' not found (searched --package-path, "
                  "ROS_PACKAGE_PATH and the folders above the URDF)");
  }
  EXPECT_EQ(LoadError(R"(<robot name="r">
  <link name="a"><visual><geometry><mesh filename="http://example.org/m.stl"/></geometry></visual></link>
</robot>)"),
            "t.urdf:2: error: link 'a' <visual> <mesh>: unsupported URI scheme 'http://' in "
            "'http://example.org/m.stl' (use a relative path, an absolute path, file:// or "
            "package://)");
}

// Sets an environment variable for one scope, and restores it afterwards as it was: unset, or
// set (possibly to the empty string).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// A one-link robot whose visual is the COLLADA file kept as fuzz input `fuzz_input` (in
// tests/fuzz/urdf_loader/, its first byte the fuzz target's mode byte), written into dir as
// meshes/<mesh_name>. Returns the URDF's path.
std::string RobotWithFuzzedCollada(TempDir& dir, const std::string& fuzz_input,
                                   const std::string& mesh_name, const std::string& urdf_name) {
  std::ifstream in(std::string(BRHPO_SOURCE_DIR) + "/tests/fuzz/urdf_loader/" + fuzz_input,
                   std::ios::binary);
  EXPECT_TRUE(in.good()) << fuzz_input;
  std::string dae((std::istreambuf_iterator<char>(in)), {});
  if (!dae.empty()) dae.erase(0, 1);  // the fuzz target's mode byte
  dir.Write("meshes/" + mesh_name, dae);
  return dir.Write(urdf_name,
                   "<robot name=\"r\">\n  <link name=\"a\"><visual><geometry><mesh "
                   "filename=\"meshes/" +
                       mesh_name + "\"/></geometry></visual></link>\n</robot>");
}

// A COLLADA number list with something else in it is refused before assimp reads the file
// (assimp 5.2 would loop on it without end, allocating without bound).
TEST(UrdfLoaderErrorTest, ColladaNumberListWithAWordInItIsRefused) {
  TempDir dir;
  const std::string urdf =
      RobotWithFuzzedCollada(dir, "collada-junk-in-p.bin", "junk.dae", "j.urdf");
  const auto start = std::chrono::steady_clock::now();
  try {
    LoadRobot(urdf);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), urdf +
                                         ":2: error: link 'a' <visual> <mesh>: cannot read mesh '" +
                                         (dir.path() / "meshes/junk.dae").string() +
                                         "': line 16: <p> holds 'a', not a number (a COLLADA "
                                         "number list holds numbers only)");
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

// A COLLADA file on which Debian's assimp 5.2 allocates without bound (found by fuzzing). assimp
// runs in a process of its own (brhpo-mesh-import), and the loader refuses the file once that
// process passes its memory or time limit; the loading process itself stays small and alive.
TEST(UrdfLoaderErrorTest, MeshOnWhichAssimpRunsAwayIsStoppedAtItsLimits) {
  TempDir dir;
  const std::string urdf =
      RobotWithFuzzedCollada(dir, "collada-runaway-memory.bin", "runaway.dae", "r.urdf");
  const std::string prefix = urdf + ":2: error: link 'a' <visual> <mesh>: cannot read mesh '" +
                             (dir.path() / "meshes/runaway.dae").string() + "': ";
  {
    ScopedEnv memory("BRHPO_MESH_MEMORY_MB", "200");
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(FileLoadError(urdf),
              prefix +
                  "assimp used over 200 MiB of memory on it (BRHPO_MESH_MEMORY_MB raises "
                  "the limit)");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              60.0);
  }
  {
    ScopedEnv memory("BRHPO_MESH_MEMORY_MB", "20000");
    ScopedEnv seconds("BRHPO_MESH_SECONDS", "1");
    EXPECT_EQ(FileLoadError(urdf),
              prefix + "assimp took over 1 s on it (BRHPO_MESH_SECONDS raises the limit)");
  }
  {
    ScopedEnv seconds("BRHPO_MESH_SECONDS", "soon");
    EXPECT_EQ(FileLoadError(urdf),
              prefix +
                  "environment variable BRHPO_MESH_SECONDS='soon' is not a positive whole "
                  "number");
  }
}

TEST(UrdfLoaderErrorTest, FileProblems) {
  try {
    LoadRobot("/nonexistent/robot.urdf");
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/robot.urdf: error: file not found");
  }
}

TEST(UrdfLoaderErrorTest, DuplicateNamesAndOwnElements) {
  EXPECT_EQ(LoadError(R"(<robot name="r">
  <link name="a"/>
  <link name="a"/>
</robot>)"),
            "t.urdf:3: error: link 'a': duplicate link name (first at line 2)");
  EXPECT_EQ(LoadError(TwoLinks(
                R"(  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
  <brhpo:actuators><brhpo:actuator joint="j"/></brhpo:actuators>
)")),
            "t.urdf:5: error: <brhpo:actuator>: joint 'j' is not revolute, continuous or "
            "prismatic and cannot carry a motor");
  EXPECT_EQ(LoadError(TwoLinks(
                R"(  <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>
  <brhpo:actuators><brhpo:actuator joint="j"/></brhpo:actuators>
)")),
            "t.urdf:5: error: <brhpo:actuator>: joint 'j' has no effort limit (<limit effort> > 0 "
            "is the motor's limit)");
  EXPECT_EQ(LoadError(TwoLinks(R"(  <brhpo:motors/>
)")),
            "t.urdf:4: error: <brhpo:motors>: unknown element of the brhpo namespace (known: "
            "<brhpo:actuators>, <brhpo:initial_base>)");
}

// The remaining refusals of links, materials, geometry, limits, dynamics and our own elements.
// `body` sits on line 2 of the document.
std::string OneLine(const std::string& body) {
  return "<robot name=\"r\">\n  " + body + "\n</robot>\n";
}
const std::string kI = kInertial;
const std::string kB = "<link name=\"b\">" + kI + "</link>";
std::string Hinge(const std::string& inner) {
  return "<link name=\"a\">" + kI + "</link>" + kB +
         "<joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>" + inner +
         "</joint>";
}

TEST(UrdfLoaderErrorTest, LinkMaterialAndGeometryDetails) {
  const auto visual = [](const std::string& geometry) {
    return OneLine("<link name=\"a\"><visual>" + geometry + "</visual></link>");
  };
  EXPECT_EQ(LoadError(visual("<origin/><origin/><geometry><sphere radius=\"1\"/></geometry>")),
            "t.urdf:2: error: link 'a' <visual> <origin>: more than one <origin>");
  EXPECT_EQ(LoadError(visual("<geometry><sphere radius=\"1\"/></geometry>"
                             "<geometry><sphere radius=\"1\"/></geometry>")),
            "t.urdf:2: error: link 'a' <visual>: more than one <geometry>");
  EXPECT_EQ(LoadError(visual("<geometry></geometry>")),
            "t.urdf:2: error: link 'a' <visual> <geometry>: no shape inside <geometry>");
  LoadOptions strict;
  strict.strict = true;
  EXPECT_EQ(
      LoadError(visual("<geometry><sphere radius=\"1\"/><box size=\"1 1 1\"/></geometry>"), strict),
      "t.urdf:2: error: link 'a' <visual> <geometry>: more than one shape; one expected "
      "(strict mode)");
  EXPECT_EQ(LoadError(visual("<geometry><box size=\"1 0 1\"/></geometry>")),
            "t.urdf:2: error: link 'a' <visual> <box>: size components must be > 0");
  EXPECT_EQ(LoadError(visual("<geometry><capsule radius=\"1\" length=\"-1\"/></geometry>")),
            "t.urdf:2: error: link 'a' <visual> <capsule>: length must be >= 0, got -1");
  EXPECT_EQ(LoadError(visual("<geometry><mesh filename=\"m.obj\" scale=\"1 0 1\"/></geometry>")),
            "t.urdf:2: error: link 'a' <visual> <mesh>: scale components must be non-zero");
  EXPECT_EQ(LoadError(visual("<geometry><mesh filename=\"\"/></geometry>")),
            "t.urdf:2: error: link 'a' <visual> <mesh>: empty filename");
  EXPECT_EQ(LoadError(visual("<geometry><mesh filename=\"package://onlyname\"/></geometry>")),
            "t.urdf:2: error: link 'a' <visual> <mesh>: 'package://onlyname' does not name a "
            "package and a file (package://NAME/FILE)");
  EXPECT_EQ(LoadError(visual("<geometry><sphere radius=\"1\"/></geometry><material/>")),
            "t.urdf:2: error: link 'a' <visual> <material>: a <material> needs a name or a "
            "<color>");
  EXPECT_EQ(LoadError(OneLine("<material><color rgba=\"1 0 0 1\"/></material><link name=\"a\"/>")),
            "t.urdf:2: error: <material>: missing attribute 'name'");
  EXPECT_EQ(LoadError(OneLine(
                "<material name=\"m\"><color rgba=\"1 0 2 1\"/></material><link name=\"a\"/>")),
            "t.urdf:2: error: material 'm' <color>: rgba components must lie in [0, 1]");
  EXPECT_EQ(
      LoadError(OneLine("<material name=\"m\"/><material name=\"m\"/><link name=\"a\"/>"), strict),
      "t.urdf:2: error: material 'm': material 'm' defined twice (strict mode)");
  EXPECT_EQ(LoadError(OneLine("<material name=\"m\"><color rgba=\"1 0 0 1\"/></material>"
                              "<material name=\"m\"><color rgba=\"0 1 0 1\"/></material>"
                              "<link name=\"a\"/>")),
            "t.urdf:2: error: material 'm': material 'm' defined twice, with different colours");
  EXPECT_EQ(LoadError(OneLine("<link name=\"a\"><inertial><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
                              "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>")),
            "t.urdf:2: error: link 'a' <inertial>: missing <mass>");
  EXPECT_EQ(LoadError(OneLine("<link name=\"a\"><inertial><mass value=\"1\"/></inertial></link>"),
                      strict),
            "t.urdf:2: error: link 'a' <inertial>: missing <inertia> (strict mode: not repaired)");
  EXPECT_EQ(LoadError(OneLine("<link name=\"a\">" + kI + kI + "</link>")),
            "t.urdf:2: error: link 'a' <inertial>: more than one <inertial>");
}

TEST(UrdfLoaderErrorTest, LimitsDynamicsAndActuatorDetails) {
  EXPECT_EQ(LoadError(OneLine(Hinge("<limit effort=\"-1\" velocity=\"1\"/>"))),
            "t.urdf:2: error: joint 'j' <limit>: effort must be >= 0, got -1");
  EXPECT_EQ(LoadError(OneLine(Hinge("<limit effort=\"1\" velocity=\"-1\"/>"))),
            "t.urdf:2: error: joint 'j' <limit>: velocity must be >= 0, got -1");
  EXPECT_EQ(LoadError(OneLine(Hinge("<dynamics friction=\"-1\"/>"))),
            "t.urdf:2: error: joint 'j' <dynamics>: friction must be >= 0, got -1");
  EXPECT_EQ(LoadError(OneLine(Hinge("<dynamics brhpo:armature=\"-1\"/>"))),
            "t.urdf:2: error: joint 'j' <dynamics>: brhpo:armature must be >= 0, got -1");
  const std::string limited = Hinge("<limit effort=\"1\" velocity=\"1\"/>");
  EXPECT_EQ(LoadError(OneLine(limited + "<brhpo:actuators><motor joint=\"j\"/></brhpo:actuators>")),
            "t.urdf:2: error: <brhpo:actuators>: unexpected <motor> (only <brhpo:actuator "
            "joint=...> belongs here)");
  EXPECT_EQ(
      LoadError(OneLine(limited + "<brhpo:actuators><brhpo:actuator joint=\"j\"/><brhpo:actuator "
                                  "joint=\"j\"/></brhpo:actuators>")),
      "t.urdf:2: error: <brhpo:actuator>: joint 'j' is actuated twice");
  EXPECT_EQ(LoadError(OneLine(limited + "<brhpo:actuators/>")),
            "t.urdf:2: error: <brhpo:actuators>: no <brhpo:actuator> inside");
  EXPECT_EQ(LoadError(OneLine("<link name=\"a\"/><brhpo:actuators/><brhpo:actuators/>")),
            "t.urdf:2: error: <brhpo:actuators>: appears twice (first at line 2)");
  EXPECT_EQ(LoadError(OneLine("")), "t.urdf:1: error: <robot>: no <link>");
  EXPECT_EQ(LoadError("<?xml version=\"1.0\"?>\n"),
            "t.urdf: error: malformed XML: no root element");
  EXPECT_EQ(LoadError(OneLine("<link name=\"a\"/>" + kB +
                              "<link name=\"c\"/>"
                              "<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child "
                              "link=\"b\"/></joint><joint name=\"j\" type=\"fixed\"><parent "
                              "link=\"a\"/><child link=\"c\"/></joint>")),
            "t.urdf:2: error: joint 'j': duplicate joint name (first at line 2)");
}

TEST(UrdfLoaderErrorTest, DirectoriesAndUnreadableFiles) {
  TempDir dir;
  fs::create_directories(dir.path() / "robot.urdf");
  fs::create_directories(dir.path() / "meshes/m.stl");
  try {
    LoadRobot((dir.path() / "robot.urdf").string());
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir.path() / "robot.urdf").string() + ": error: is a directory, not a URDF file");
  }
  const std::string urdf = dir.Write("r.urdf", OneLine("<link name=\"a\"><visual><geometry><mesh "
                                                       "filename=\"meshes/m.stl\"/></geometry>"
                                                       "</visual></link>"));
  try {
    LoadRobot(urdf);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), urdf + ":2: error: link 'a' <visual> <mesh>: mesh file '" +
                                         (dir.path() / "meshes/m.stl").string() +
                                         "' is a directory");
  }
  // Files without read permission (root reads them anyway, so only checked for other users).
  if (::geteuid() == 0) return;
  const std::string locked_mesh = dir.Write("meshes/locked.stl", "solid x\nendsolid x\n");
  fs::permissions(locked_mesh, fs::perms::none);
  const std::string with_locked = dir.Write(
      "l.urdf", OneLine("<link name=\"a\"><visual><geometry><mesh filename=\"meshes/locked.stl\"/>"
                        "</geometry></visual></link>"));
  try {
    LoadRobot(with_locked);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), with_locked +
                                         ":2: error: link 'a' <visual> <mesh>: mesh file '" +
                                         locked_mesh + "' cannot be opened for reading");
  }
  const std::string locked = dir.Write("locked.urdf", OneLine("<link name=\"a\"/>"));
  fs::permissions(locked, fs::perms::none);
  try {
    LoadRobot(locked);
    ADD_FAILURE() << "loaded";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), locked + ": error: cannot open the file for reading");
  }
}

// ---- unsupported elements: one warning per kind, or errors in strict mode -----------------

TEST(UrdfLoaderWarningTest, UnsupportedTagsAreWarnedOnceAndStrictModeRefusesThem) {
  const std::string xml = TwoLinks(R"(  <joint name="j" type="continuous">
    <parent link="a"/><child link="b"/>
    <mimic joint="k"/>
  </joint>
  <gazebo reference="a"><material>Gazebo/Red</material></gazebo>
  <gazebo reference="b"/>
  <transmission name="t"/>
  <gazebo/>
)");
  LoadOptions quiet;
  quiet.log_warnings = false;
  const RobotModel model = LoadRobotFromString(xml, "t.urdf", quiet);
  EXPECT_EQ(model.warnings,
            (std::vector<std::string>{
                "t.urdf:6: warning: <joint> <mimic> is not supported and was ignored",
                "t.urdf:8: warning: <gazebo> is not supported and was ignored (3 such elements)",
                "t.urdf:10: warning: <transmission> is not supported and was ignored"}));
  LoadOptions strict;
  strict.strict = true;
  EXPECT_EQ(LoadError(xml, strict), "t.urdf:8: error: <gazebo>: unsupported element (strict mode)");
}

TEST(UrdfLoaderWarningTest, ImpossibleInertiaIsKeptWithAWarning) {
  LoadOptions quiet;
  quiet.log_warnings = false;
  const RobotModel m = LoadRobotFromString(R"(<robot name="r">
  <link name="a"><inertial><mass value="1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"/></inertial></link>
</robot>)",
                                           "t.urdf", quiet);
  EXPECT_EQ(m.links[0].inertial->inertia(2, 2), 3.0);  // the file's numbers, as they are
  EXPECT_EQ(m.warnings, (std::vector<std::string>{
                            "t.urdf:3: warning: link 'a' <inertial> <inertia>: principal moments "
                            "1, 1, 3 break the triangle inequality (no rigid body has this "
                            "inertia)"}));
}

TEST(UrdfLoaderWarningTest, UrdfdomRefusalIsAWarning) {
  // A <mimic> without its joint: we ignore <mimic> (warned), urdfdom refuses the whole file.
  const std::string xml = TwoLinks(R"(  <joint name="j" type="continuous">
    <parent link="a"/><child link="b"/><mimic/>
  </joint>
)");
  LoadOptions quiet;
  quiet.log_warnings = false;
  const RobotModel model = LoadRobotFromString(xml, "t.urdf", quiet);
  ASSERT_EQ(model.warnings.size(), 2u);
  EXPECT_EQ(model.warnings[0],
            "t.urdf:5: warning: <joint> <mimic> is not supported and was ignored");
  EXPECT_EQ(model.warnings[1],
            "t.urdf: warning: urdfdom (the ROS parser) refuses this file: joint mimic: no mimic "
            "joint specified; ROS tools will not load it");
  quiet.cross_check_urdfdom = false;
  EXPECT_EQ(LoadRobotFromString(xml, "t.urdf", quiet).warnings.size(), 1u);
}

// ---- what loads -----------------------------------------------------------------------------

TEST(UrdfLoaderTest, AllGeometriesJointsAndMaterials) {
  const std::string xml = std::string(R"(<robot name="demo" xmlns:brhpo="urn:brhpo:urdf">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="world"/>
  <link name="base">)") + kInertial +
                          R"(
    <visual name="v"><origin xyz="1 2 3" rpy="0 0 1.5707963267948966"/>
      <geometry><box size="0.1 0.2 0.3"/></geometry><material name="red"/></visual>
    <visual><geometry><cylinder radius="0.1" length="0.5"/></geometry>
      <material name="green"><color rgba="0 1 0 0.5"/></material></visual>
    <collision><geometry><capsule radius="0.05" length="0.3"/></geometry></collision>
    <collision><geometry><sphere radius="0.2"/></geometry></collision>
  </link>
  <link name="l1">)" + kInertial +
                          R"(</link>
  <link name="l2">)" + kInertial +
                          R"(</link>
  <link name="l3">)" + kInertial +
                          R"(</link>
  <link name="l4">)" + kInertial +
                          R"(</link>
  <joint name="weld" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0 -0.6 0"/></joint>
  <joint name="rev" type="revolute" brhpo:initial_position="0.25"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 2"/><limit lower="-1" upper="1" effort="5" velocity="2"/>
    <dynamics damping="0.5" friction="0.1" brhpo:armature="0.04"/></joint>
  <joint name="cont" type="continuous"><parent link="l1"/><child link="l2"/>
    <limit effort="3" velocity="0"/></joint>
  <joint name="pri" type="prismatic"><parent link="l2"/><child link="l3"/>
    <limit lower="-0.1" upper="0.2" effort="0" velocity="1"/></joint>
  <joint name="free" type="floating"><parent link="l3"/><child link="l4"/></joint>
</robot>)";
  const RobotModel m = LoadRobotFromString(xml, "demo.urdf");
  EXPECT_TRUE(m.warnings.empty());
  EXPECT_FALSE(m.floating_base);  // the root is "world"
  EXPECT_EQ(m.links[m.root_link].name, "world");
  EXPECT_DOUBLE_EQ(m.TotalMass(), 5.0);
  const Link& base = m.links[m.FindLink("base")];
  ASSERT_EQ(base.visuals.size(), 2u);
  EXPECT_EQ(base.visuals[0].name, "v");
  EXPECT_EQ(base.visuals[0].geometry.type, GeometryType::kBox);
  EXPECT_TRUE(base.visuals[0].geometry.size.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(base.visuals[0].origin.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  // rpy yaw 90 deg: x goes to y.
  EXPECT_TRUE((base.visuals[0].origin.linear() * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_EQ(base.visuals[0].material, "red");
  EXPECT_TRUE(base.visuals[0].rgba.isApprox(Eigen::Vector4d(1, 0, 0, 1)));
  EXPECT_EQ(base.visuals[1].geometry.type, GeometryType::kCylinder);
  EXPECT_TRUE(base.visuals[1].rgba.isApprox(Eigen::Vector4d(0, 1, 0, 0.5)));
  ASSERT_EQ(base.collisions.size(), 2u);
  EXPECT_EQ(base.collisions[0].geometry.type, GeometryType::kCapsule);
  EXPECT_DOUBLE_EQ(base.collisions[0].geometry.length, 0.3);
  EXPECT_EQ(base.collisions[1].geometry.type, GeometryType::kSphere);

  const Joint& weld = m.joints[m.FindJoint("weld")];
  EXPECT_EQ(weld.type, JointType::kFixed);
  EXPECT_TRUE(weld.origin.translation().isApprox(Eigen::Vector3d(0, -0.6, 0)));
  const Joint& rev = m.joints[m.FindJoint("rev")];
  EXPECT_EQ(rev.type, JointType::kRevolute);
  EXPECT_TRUE(rev.axis.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(rev.limited);
  EXPECT_EQ(rev.lower, -1.0);
  EXPECT_EQ(rev.upper, 1.0);
  EXPECT_EQ(rev.effort, 5.0);
  EXPECT_EQ(rev.velocity, 2.0);
  EXPECT_EQ(rev.damping, 0.5);
  EXPECT_EQ(rev.friction, 0.1);
  EXPECT_EQ(rev.armature, 0.04);
  EXPECT_EQ(rev.initial_position, 0.25);
  const Joint& cont = m.joints[m.FindJoint("cont")];
  EXPECT_EQ(cont.type, JointType::kContinuous);
  EXPECT_FALSE(cont.limited);
  EXPECT_TRUE(cont.axis.isApprox(Eigen::Vector3d::UnitX()));  // URDF default axis
  const Joint& pri = m.joints[m.FindJoint("pri")];
  EXPECT_EQ(pri.type, JointType::kPrismatic);
  EXPECT_EQ(pri.lower, -0.1);
  EXPECT_EQ(m.joints[m.FindJoint("free")].type, JointType::kFloating);
  // Without <brhpo:actuators>: every moving joint with effort > 0, in joint order.
  ASSERT_EQ(m.actuators.size(), 2u);
  EXPECT_EQ(m.actuators[0].name, "rev");
  EXPECT_EQ(m.actuators[0].effort, 5.0);
  EXPECT_EQ(m.actuators[1].name, "cont");
  // A floating joint inside the tree cannot be simulated.
  const SimulationCheck check = CheckSimulation(m);
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.reasons,
            (std::vector<std::string>{"joint 'free' is floating: only a floating root is supported "
                                      "(remove the joint and its parent)"}));
  EXPECT_EQ(m.FindLink("nothere"), -1);
  EXPECT_EQ(m.FindJoint("nothere"), -1);
}

TEST(UrdfLoaderTest, BaseOptionOverridesTheWorldConvention) {
  const std::string xml =
      TwoLinks(R"(  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
)");
  EXPECT_TRUE(LoadRobotFromString(xml, "t.urdf").floating_base);
  LoadOptions fixed;
  fixed.base = LoadOptions::Base::kFixed;
  EXPECT_FALSE(LoadRobotFromString(xml, "t.urdf", fixed).floating_base);
}

TEST(UrdfLoaderTest, MasslessLinkBehindAMovingJointCannotBeSimulated) {
  const std::string xml = std::string(R"(<robot name="r">
  <link name="a">)") + kInertial +
                          R"(</link>
  <link name="b"/>
  <link name="c"/>
  <link name="d"/>
  <link name="e">)" + kInertial +
                          R"(</link>
  <joint name="hinge" type="continuous"><parent link="a"/><child link="b"/></joint>
  <joint name="weld" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="frame" type="fixed"><parent link="a"/><child link="d"/></joint>
  <joint name="hinge2" type="continuous"><parent link="d"/><child link="e"/></joint>
</robot>)";
  const RobotModel m = LoadRobotFromString(xml, "t.urdf");  // valid data ...
  const SimulationCheck check = CheckSimulation(m);         // ... but not simulatable
  EXPECT_FALSE(check.ok);
  EXPECT_EQ(check.reasons, (std::vector<std::string>{
                               "link 'b' moves behind joint 'hinge' but it and the links welded "
                               "to it ('b', 'c') have no <inertial>"}));
  try {
    RequireSimulatable(m);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "t.urdf: error: cannot be simulated: link 'b' moves behind joint 'hinge' but it "
                 "and the links welded to it ('b', 'c') have no <inertial>");
  }
  // A massless floating root (the RViz-only tutorial robots) is refused too.
  const RobotModel lone =
      LoadRobotFromString("<robot name=\"x\"><link name=\"a\"/></robot>", "x.urdf");
  EXPECT_EQ(CheckSimulation(lone).reasons,
            (std::vector<std::string>{
                "the floating root link 'a' and the links welded to it ('a') have no <inertial>"}));
}

// ---- meshes: OBJ and STL with scale, package:// resolution ---------------------------------

constexpr char kTriangleObj[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n";
constexpr char kTetraStl[] = R"(solid t
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 0.577 0.577 0.577
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid t
)";

std::string MeshRobot(const std::string& filename, const std::string& scale) {
  return "<robot name=\"m\">\n  <link name=\"a\">\n    <visual><geometry><mesh filename=\"" +
         filename + "\"" + (scale.empty() ? "" : " scale=\"" + scale + "\"") +
         "/></geometry></visual>\n  </link>\n</robot>\n";
}

TEST(UrdfLoaderMeshTest, ObjAndStlWithScale) {
  TempDir dir;
  dir.Write("meshes/quad.obj", kTriangleObj);
  dir.Write("meshes/tetra.stl", kTetraStl);
  const RobotModel obj = LoadRobot(dir.Write("obj.urdf", MeshRobot("meshes/quad.obj", "2 3 4")));
  const auto& quad = obj.links[0].visuals[0].geometry;
  ASSERT_TRUE(quad.mesh);
  EXPECT_EQ(quad.mesh->vertices.size(), 4u);  // indexed: the quad's 4 corners
  EXPECT_EQ(quad.mesh->indices.size(), 6u);   // triangulated: 2 triangles
  EXPECT_EQ(quad.mesh_uri, "meshes/quad.obj");
  EXPECT_TRUE(quad.mesh_scale.isApprox(Eigen::Vector3d(2, 3, 4)));
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& v : quad.mesh->vertices) hi = hi.cwiseMax(v);
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(2, 3, 0)));  // the scale is applied

  const RobotModel stl =
      LoadRobot(dir.Write("stl.urdf", MeshRobot("meshes/tetra.stl", "0.5 0.5 0.5")));
  const auto& tetra = stl.links[0].visuals[0].geometry;
  ASSERT_TRUE(tetra.mesh);
  // STL stores a normal per face: corners shared by faces of different normals stay apart.
  EXPECT_EQ(tetra.mesh->vertices.size(), 12u);
  EXPECT_EQ(tetra.mesh->normals.size(), 12u);
  EXPECT_EQ(tetra.mesh->indices.size(), 12u);
  for (const auto& v : tetra.mesh->vertices) EXPECT_LE(v.maxCoeff(), 0.5 + 1e-12);

  LoadOptions no_meshes;
  no_meshes.load_meshes = false;
  const RobotModel lazy =
      LoadRobot(dir.Write("lazy.urdf", MeshRobot("meshes/absent.obj", "")), no_meshes);
  EXPECT_EQ(lazy.links[0].visuals[0].geometry.mesh, nullptr);
}

// A minimal COLLADA file: one triangle in centimetres, Z_UP.
constexpr char kTriangleDae[] = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri">
      <mesh>
        <source id="tri-pos">
          <float_array id="tri-pos-array" count="9">0 0 0 100 0 0 0 0 100</float_array>
          <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
            <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
          </accessor></technique_common>
        </source>
        <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
        <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene"><node id="n"><instance_geometry url="#tri"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)";

TEST(UrdfLoaderMeshTest, DaeUnitIsAppliedAndItsUpAxisIsNot) {
  TempDir dir;
  dir.Write("meshes/tri.dae", kTriangleDae);
  const RobotModel m = LoadRobot(dir.Write("dae.urdf", MeshRobot("meshes/tri.dae", "2 2 2")));
  const auto& mesh = m.links[0].visuals[0].geometry.mesh;
  ASSERT_TRUE(mesh);
  ASSERT_EQ(mesh->vertices.size(), 3u);
  // 100 cm = 1 m, times the URDF scale 2; z stays z (no Z_UP -> Y_UP rotation).
  EXPECT_TRUE(mesh->vertices[1].isApprox(Eigen::Vector3d(2, 0, 0), 1e-6));
  EXPECT_TRUE(mesh->vertices[2].isApprox(Eigen::Vector3d(0, 0, 2), 1e-6));
}

TEST(UrdfLoaderMeshTest, PackageUrisResolveThroughOptionEnvironmentAndParents) {
  TempDir dir;
  dir.Write("ws/src/my_pkg/package.xml", "<package><name>my_pkg</name></package>");
  dir.Write("ws/src/my_pkg/meshes/quad.obj", kTriangleObj);
  dir.Write("other/renamed_folder/package.xml", "<package>\n <name> other_pkg </name>\n</package>");
  dir.Write("other/renamed_folder/quad.obj", kTriangleObj);
  LoadOptions options;
  options.use_ros_package_path = false;
  // 1. Above the URDF: the package folder holds the URDF.
  const std::string inside =
      dir.Write("ws/src/my_pkg/urdf/r.urdf", MeshRobot("package://my_pkg/meshes/quad.obj", ""));
  EXPECT_EQ(LoadRobot(inside, options).links[0].visuals[0].geometry.mesh->source,
            (dir.path() / "ws/src/my_pkg/meshes/quad.obj").string());
  // 2. --package-path: a folder holding package folders, or the package folder itself.
  const std::string outside =
      dir.Write("elsewhere/r.urdf", MeshRobot("package://my_pkg/meshes/quad.obj", ""));
  EXPECT_THROW(LoadRobot(outside, options), Error);
  options.package_path = {(dir.path() / "ws/src").string()};
  EXPECT_EQ(LoadRobot(outside, options).links[0].visuals[0].geometry.mesh->source,
            (dir.path() / "ws/src/my_pkg/meshes/quad.obj").string());
  // A folder whose package.xml names the package matches whatever the folder is called.
  const std::string named =
      dir.Write("elsewhere/o.urdf", MeshRobot("package://other_pkg/quad.obj", ""));
  options.package_path = {(dir.path() / "other/renamed_folder").string()};
  EXPECT_EQ(LoadRobot(named, options).links[0].visuals[0].geometry.mesh->source,
            (dir.path() / "other/renamed_folder/quad.obj").string());
  // 3. ROS_PACKAGE_PATH, colon-separated.
  LoadOptions ros;
  ScopedEnv ros_path("ROS_PACKAGE_PATH", "/nonexistent:" + (dir.path() / "ws/src").string());
  EXPECT_EQ(LoadRobot(outside, ros).links[0].visuals[0].geometry.mesh->source,
            (dir.path() / "ws/src/my_pkg/meshes/quad.obj").string());
}

TEST(UrdfLoaderTest, ConcurrentLoadsGiveTheSameModel) {
  const std::string ant = BRHPO_SOURCE_DIR "/robots/models/ant/ant.urdf";
  std::vector<double> masses(4, 0.0);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) {
    threads.emplace_back([&, i] { masses[i] = LoadRobot(ant).TotalMass(); });
  }
  for (std::thread& t : threads) t.join();
  for (double m : masses) EXPECT_EQ(m, masses[0]);
  EXPECT_NEAR(masses[0], 0.91088, 1e-5);
}

// Mesh imports from many threads at once while others allocate and throw: each import is a
// program started afresh, so no lock another thread holds can stop it (a forked copy of this
// process could wait for ever on one, as CI saw under clang 14's AddressSanitizer).
TEST(UrdfLoaderMeshTest, ImportsFromManyThreadsWhileOthersAllocateAndThrow) {
  TempDir dir;
  dir.Write("quad.obj", kTriangleObj);
  const std::string urdf = dir.Write("r.urdf", MeshRobot("quad.obj", "1 2 3"));
  std::atomic<bool> stop{false};
  std::vector<std::thread> busy;
  for (int i = 0; i < 2; ++i) {
    busy.emplace_back([&] {
      while (!stop) {
        std::vector<std::string> junk(64, std::string(100, 'x'));
        try {
          throw Error("busy");
        } catch (const Error&) {
        }
      }
    });
  }
  std::vector<double> top(6, 0.0);  // the largest y of each thread's last mesh
  std::vector<std::thread> loaders;
  for (int i = 0; i < 6; ++i) {
    loaders.emplace_back([&, i] {
      for (int k = 0; k < 4; ++k) {
        const RobotModel model = LoadRobot(urdf);
        const TriangleMesh& mesh = *model.links[0].visuals[0].geometry.mesh;
        double y = 0;
        for (const Eigen::Vector3d& v : mesh.vertices) y = std::max(y, v.y());
        top[i] = y;
      }
    });
  }
  for (std::thread& t : loaders) t.join();
  stop = true;
  for (std::thread& t : busy) t.join();
  for (double z : top) EXPECT_DOUBLE_EQ(z, top[0]);
  EXPECT_DOUBLE_EQ(top[0], 2.0);  // the quad's far edge, y scaled by 2
}

// The import program is found beside the running program, in the build, or where
// BRHPO_MESH_IMPORTER says; a wrong name there, or a program that crashes, is a clear error.
TEST(UrdfLoaderMeshTest, ImportProgramIsFoundOrNamedInTheError) {
  TempDir dir;
  dir.Write("quad.obj", kTriangleObj);
  const std::string urdf = dir.Write("r.urdf", MeshRobot("quad.obj", ""));
  EXPECT_NE(MeshImporterPath().find("brhpo-mesh-import"), std::string::npos);
  const std::string prefix = urdf + ":3: error: link 'a' <visual> <mesh>: cannot read mesh '" +
                             (dir.path() / "quad.obj").string() + "': ";
  {
    ScopedEnv importer("BRHPO_MESH_IMPORTER", (dir.path() / "nowhere").string());
    EXPECT_EQ(FileLoadError(urdf),
              prefix + "environment variable BRHPO_MESH_IMPORTER='" +
                  (dir.path() / "nowhere").string() +
                  "' does not name an executable file (the mesh import program, "
                  "brhpo-mesh-import)");
  }
  {
    const std::string crash = dir.Write("crash.sh", "#!/bin/sh\nkill -SEGV $$\n");
    fs::permissions(crash, fs::perms::owner_all);
    ScopedEnv importer("BRHPO_MESH_IMPORTER", crash);
    EXPECT_EQ(FileLoadError(urdf),
              prefix +
                  "assimp crashed on it (Segmentation fault); the file is malformed or uses a "
                  "part of the format assimp cannot read");
  }
}

}  // namespace
}  // namespace brhpo

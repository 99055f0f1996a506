// Fuzz target: the URDF loader, and through it the mesh loader (assimp). The first byte picks
// what the rest is:
//   even: URDF text, loaded with meshes from a scratch folder that holds fuzz.stl, fuzz.obj and
//         fuzz.dae (the last mesh inputs written there);
//   odd:  the bytes of a mesh file (STL, OBJ or DAE by the byte's next bits), loaded through a
//         fixed one-link URDF that names it, so that a fuzzed mesh goes through assimp.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.h"
#include "robots/loader/urdf_loader.h"

namespace {

constexpr const char* kExtensions[] = {"stl", "obj", "dae"};

std::string MeshUrdf(const std::string& file) {
  return "<robot name=\"m\"><link name=\"base\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" "
         "iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial><collision><geometry>"
         "<mesh filename=\"" +
         file + "\" scale=\"0.5 1 2\"/></geometry></collision><visual><geometry><mesh filename=\"" +
         file + "\"/></geometry></visual></link></robot>";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string& dir = brhpo::fuzz::ScratchDir();
  brhpo::LoadOptions options;
  options.log_warnings = false;
  options.use_ros_package_path = false;
  return brhpo::fuzz::Refusals([&] {
    if (data[0] % 2 == 0) {
      const std::string xml(reinterpret_cast<const char*>(data + 1), size - 1);
      (void)brhpo::LoadRobotFromString(xml, dir + "/fuzz.urdf", options);
    } else {
      const std::string file = std::string("fuzz.") + kExtensions[(data[0] >> 1) % 3];
      brhpo::fuzz::WriteBytes(dir + "/" + file, data + 1, size - 1);
      (void)brhpo::LoadRobotFromString(MeshUrdf(file), dir + "/mesh.urdf", options);
    }
  });
}

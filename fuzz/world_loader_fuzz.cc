// Fuzz target: the world loader (YAML text -> validated WorldSpec, robots resolved against the
// shipped worlds' folder), and the file checks that `brhpo world check` runs after it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.h"
#include "worlds/loader/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return brhpo::fuzz::Refusals([&] {
    const brhpo::WorldSpec spec = brhpo::LoadWorldFromString(text, "fuzz.yaml", brhpo::WorldsDir());
    (void)brhpo::CheckWorldFiles(spec);
  });
}

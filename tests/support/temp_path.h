// A path of its own for one test: under the system's temp directory, with the process id and a
// per-process counter in the name, so that two checkouts (or two ctest -j processes) running
// the same test never write the same file.
#pragma once

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

namespace brhpo::testing {

inline std::string UniqueTempPath(const std::string& name) {
  static std::atomic<int> counter{0};
  return (std::filesystem::temp_directory_path() /
          ("brhpo_" + name + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++)))
      .string();
}

}  // namespace brhpo::testing

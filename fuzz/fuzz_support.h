// What the fuzz targets share: the rule that a brhpo::Error is the right answer to bad input
// (anything else that escapes, a crash, a hang or a leak is a bug), and a per-process scratch
// folder for targets whose code under test reads files.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"

namespace brhpo::fuzz {

// A folder of this process's own under the system's temp directory (created on first use).
inline const std::string& ScratchDir() {
  static const std::string dir = [] {
    const std::filesystem::path p =
        std::filesystem::temp_directory_path() / ("brhpo_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p.string();
  }();
  return dir;
}

inline void WriteBytes(const std::string& path, const uint8_t* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// Runs body; a brhpo::Error (a located refusal) is an accepted outcome.
template <typename Body>
int Refusals(Body&& body) {
  try {
    body();
  } catch (const brhpo::Error&) {
  }
  return 0;
}

}  // namespace brhpo::fuzz

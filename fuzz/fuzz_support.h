// What the fuzz targets share: the rule that a brhpo::Error is the right answer to bad input
// (anything else that escapes, a crash, a hang or a leak is a bug), and a per-process scratch
// folder for targets whose code under test reads files.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "common/error.h"

namespace brhpo::fuzz {

// A folder of this process's own under the system's temp directory (created on first use).
// Its name is the same in every run of a target (brhpo_fuzz_<program>, held with a lock), so
// that paths in messages, and the coverage of code that walks them, repeat under the same
// seed. When another process holds it, a fresh mkdtemp folder is used instead.
inline const std::string& ScratchDir() {
  static const std::string dir = [] {
    namespace fs = std::filesystem;
    const fs::path fixed =
        fs::temp_directory_path() / (std::string("brhpo_fuzz_") + program_invocation_short_name);
    std::error_code ec;
    fs::create_directories(fixed, ec);
    const int lock = ::open((fixed / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock >= 0 && ::flock(lock, LOCK_EX | LOCK_NB) == 0) return fixed.string();  // kept open
    if (lock >= 0) ::close(lock);
    std::string pattern = (fs::temp_directory_path() / "brhpo_fuzz_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot make a scratch folder " + pattern);
    }
    return pattern;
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

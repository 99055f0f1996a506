#include "common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/error.h"

namespace brhpo {
namespace {

// BRHPO_TEST_SLOW_WRITE_MS, read once (atomic_file.h); 0 when unset or not a number in range.
int SlowWriteMs() {
  static const int ms = [] {
    const char* v = std::getenv("BRHPO_TEST_SLOW_WRITE_MS");
    if (v == nullptr) return 0;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    return end != v && *end == '\0' && n > 0 && n <= 10000 ? static_cast<int>(n) : 0;
  }();
  return ms;
}

}  // namespace

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw Error(Location{path, 0, 0, ""},
                std::string("cannot create temporary file: ") + std::strerror(errno));
  }
  // Writes contents[from, to) in full (write(2) may take fewer bytes at a time).
  const auto write_range = [&](size_t from, size_t to) {
    while (from < to) {
      const ssize_t n = ::write(fd, contents.data() + from, to - from);
      if (n < 0) {
        if (errno == EINTR) continue;
        const std::string reason = std::strerror(errno);
        ::close(fd);
        std::remove(tmp.c_str());
        throw Error(Location{path, 0, 0, ""}, "write failed: " + reason);
      }
      from += static_cast<size_t>(n);
    }
  };
  const int pause_ms = SlowWriteMs();
  if (pause_ms > 0) {
    const size_t half = contents.size() / 2;
    write_range(0, half);
    std::this_thread::sleep_for(std::chrono::milliseconds(pause_ms));
    write_range(half, contents.size());
  } else {
    write_range(0, contents.size());
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw Error(Location{path, 0, 0, ""}, "flush failed: " + reason);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw Error(Location{path, 0, 0, ""}, "rename failed: " + reason);
  }
}

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(Location{path, 0, 0, ""}, "cannot open file");
  std::ostringstream out;
  out << in.rdbuf();
  if (in.bad()) throw Error(Location{path, 0, 0, ""}, "read failed");
  return out.str();
}

}  // namespace brhpo

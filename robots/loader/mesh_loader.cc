#include "robots/loader/mesh_loader.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "robots/loader/mesh_wire.h"

extern char** environ;

#if defined(__clang__)
#define BRHPO_NO_COVERAGE __attribute__((no_sanitize("coverage")))
#else
#define BRHPO_NO_COVERAGE
#endif

namespace brhpo {
namespace {

// COLLADA (XML) files: the number lists must hold numbers only. assimp 5.2 (Debian 12) never
// stops reading a <p> or <float_array> list that holds another character: it loops, growing
// its arrays without bound (tens of GB in minutes; found by fuzz_urdf_loader, input in
// tests/fuzz/urdf_loader/). Throws at `where`, naming the file's line and the list.
void CheckColladaNumberLists(const std::string& text, const std::string& path,
                             const Location& where) {
  static const char* const kLists[] = {"p", "vcount", "float_array", "int_array", "v", "h"};
  for (const char* list : kLists) {
    const std::string open = std::string("<") + list;
    for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
      const size_t after = at + open.size();
      if (after >= text.size() ||
          (text[after] != '>' && text[after] != ' ' && text[after] != '\t' && text[after] != '\n' &&
           text[after] != '\r')) {
        continue;  // another element whose name starts the same way
      }
      const size_t close = text.find('>', after);
      if (close == std::string::npos || text[close - 1] == '/') continue;
      const size_t end = text.find('<', close + 1);
      for (size_t i = close + 1; i < end && i < text.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (std::isdigit(c) || std::isspace(c) || c == '-' || c == '+' || c == '.' || c == 'e' ||
            c == 'E') {
          continue;
        }
        const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + i, '\n'));
        char shown[8];
        std::snprintf(shown, sizeof(shown), c >= 0x20 && c < 0x7f ? "'%c'" : "0x%02x", c);
        throw Error(where, "cannot read mesh '" + path + "': line " + std::to_string(line) + ": <" +
                               list + "> holds " + shown +
                               ", not a number (a COLLADA number list holds numbers only)");
      }
    }
  }
}

// By extension, or by a <COLLADA> element near the start of the text (as assimp detects it).
bool IsCollada(const std::string& path, const std::string& text) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".dae") return true;
  return text.substr(0, 511).find("<COLLADA") != std::string::npos;
}

// ---- assimp in a process of its own --------------------------------------------------------
// assimp 5.2 (Debian 12) is not robust against malformed files: fuzzing found COLLADA inputs on
// which it dereferences null, or asks for 6 GB (tests/fuzz/urdf_loader/). A user's broken mesh
// must end in an Error naming the file, not in a crash of the whole run, so the import runs in
// the program brhpo-mesh-import (mesh_import_main.cc), which writes the flattened triangles into
// an in-memory file; the caller watches its time and memory and turns a crash, a hang or
// runaway memory into an Error. It is a program started afresh (posix_spawn), not a fork of the
// caller: a forked copy of a multithreaded caller inherits the locks its other threads held at
// that moment (the allocator's, with clang 14's AddressSanitizer) and could wait on one for ever
// (CI saw four threads loading the ant at once hang that way).

// Limits of the import process: BRHPO_MESH_MEMORY_MB (default 4096) of resident memory and
// BRHPO_MESH_SECONDS (default 120) of wall time.
long EnvLimit(const char* name, long fallback) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value <= 0) {
    throw Error(std::string("environment variable ") + name + "='" + text +
                "' is not a positive whole number");
  }
  return value;
}

bool IsExecutable(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

// Resident memory of process `pid` in bytes (0 when it cannot be read).
BRHPO_NO_COVERAGE long long ResidentBytes(pid_t pid) {
  std::ifstream statm("/proc/" + std::to_string(pid) + "/statm");
  long long pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0;
  return resident * ::sysconf(_SC_PAGESIZE);
}

// A number as text that reads back as exactly the same double.
std::string ExactText(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

// Imports `path` in the import program; throws Error(reason) on any failure. The program writes
// its reply into an anonymous in-memory file (its stdout) that the caller reads in one piece
// once it has ended, and the watchdog loop is hidden from coverage: how often it turns depends
// on timing, and a fuzzer's runs must repeat with the same seed.
BRHPO_NO_COVERAGE TriangleMesh ImportIsolated(const std::string& path,
                                              const Eigen::Vector3d& scale) {
  const long memory_mb = EnvLimit("BRHPO_MESH_MEMORY_MB", 4096);
  const long seconds = EnvLimit("BRHPO_MESH_SECONDS", 120);
  const std::string program = MeshImporterPath();
  int fd = ::memfd_create("brhpo-mesh-import", MFD_CLOEXEC);
  if (fd >= 0 && fd <= STDERR_FILENO) {  // a caller without stdin/stdout/stderr
    const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, STDERR_FILENO + 1);
    ::close(fd);
    fd = moved;
  }
  if (fd < 0) {
    throw Error(std::string("cannot make a buffer for the import process: ") +
                std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
  // What assimp or a sanitizer would print about the file is replaced by the caller's message.
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> args = {program, path, ExactText(scale.x()), ExactText(scale.y()),
                                   ExactText(scale.z())};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    ::close(fd);
    throw Error("cannot start the import program " + program + ": " + std::strerror(spawned));
  }

  const auto start = std::chrono::steady_clock::now();
  std::string killed;  // why the caller stopped the import process, if it did
  int status = 0;
  for (int wait_ms = 1;; wait_ms = std::min(2 * wait_ms, 20)) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) {
      killed = std::string("lost the import process: ") + std::strerror(errno);
      break;
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > static_cast<double>(seconds)) {
      killed = "assimp took over " + std::to_string(seconds) +
               " s on it (BRHPO_MESH_SECONDS raises the limit)";
    } else if (ResidentBytes(pid) > static_cast<long long>(memory_mb) * 1024 * 1024) {
      killed = "assimp used over " + std::to_string(memory_mb) +
               " MiB of memory on it (BRHPO_MESH_MEMORY_MB raises the limit)";
    }
    if (!killed.empty()) {
      ::kill(pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      break;
    }
    ::usleep(static_cast<useconds_t>(wait_ms) * 1000);
  }
  std::string reply;
  struct stat info {};
  if (killed.empty() && ::fstat(fd, &info) == 0 && info.st_size > 0) {
    reply.resize(static_cast<size_t>(info.st_size));
    size_t got = 0;
    while (got < reply.size()) {
      const ssize_t n =
          ::pread(fd, reply.data() + got, reply.size() - got, static_cast<off_t>(got));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      got += static_cast<size_t>(n);
    }
    reply.resize(got);
  }
  ::close(fd);
  if (!killed.empty()) throw Error(killed);
  if (WIFSIGNALED(status)) {
    throw Error(std::string("assimp crashed on it (") + ::strsignal(WTERMSIG(status)) +
                "); the file is malformed or uses a part of the format assimp cannot read");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("assimp failed on it (the import process ended with status " +
                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                "); the file is malformed or uses a part of the format assimp cannot read");
  }
  return DecodeMeshReply(reply);
}

}  // namespace

std::shared_ptr<const TriangleMesh> LoadTriangleMesh(const std::string& path,
                                                     const Eigen::Vector3d& scale,
                                                     const Location& where) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(where, "mesh file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) throw Error(where, "mesh file '" + path + "' is a directory");
  if (!fs::is_regular_file(path, ec)) {
    throw Error(where, "mesh file '" + path + "' is not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) throw Error(where, "mesh file '" + path + "' cannot be opened for reading");
  // Read once, for the checks assimp needs done before it sees the file.
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  if (IsCollada(path, text)) CheckColladaNumberLists(text, path, where);

  auto mesh = std::make_shared<TriangleMesh>();
  try {
    *mesh = ImportIsolated(path, scale);
  } catch (const Error& e) {
    throw Error(where, "cannot read mesh '" + path + "': " + e.message());
  }
  mesh->source = path;
  for (const uint32_t index : mesh->indices) {
    if (index >= mesh->vertices.size()) {
      throw Error(where, "cannot read mesh '" + path + "': a face names vertex " +
                             std::to_string(index) + " of " +
                             std::to_string(mesh->vertices.size()));
    }
  }
  for (const Eigen::Vector3d& v : mesh->vertices) {
    if (!v.allFinite()) {
      throw Error(where, "mesh '" + path + "' holds a vertex that is not a finite number");
    }
  }
  if (mesh->indices.empty()) {
    throw Error(where, "mesh '" + path + "' holds no triangles");
  }
  if (mesh->normals.size() != mesh->vertices.size()) mesh->normals.clear();
  return mesh;
}

std::string MeshImporterPath() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("BRHPO_MESH_IMPORTER"); env != nullptr && *env != '\0') {
    if (!IsExecutable(env)) {
      throw Error(std::string("environment variable BRHPO_MESH_IMPORTER='") + env +
                  "' does not name an executable file (the mesh import program, "
                  "brhpo-mesh-import)");
    }
    return env;
  }
  std::vector<fs::path> looked;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) looked.push_back(self.parent_path() / "brhpo-mesh-import");
  looked.emplace_back(BRHPO_MESH_IMPORTER_DEFAULT);
  for (const fs::path& p : looked) {
    if (IsExecutable(p)) return p.string();
  }
  std::string where;
  for (const fs::path& p : looked) where += (where.empty() ? "" : ", ") + p.string();
  throw Error("cannot find the mesh import program brhpo-mesh-import (looked at " + where +
              "); build it with the project, or name it in BRHPO_MESH_IMPORTER");
}

}  // namespace brhpo

#include "robots/loader/mesh_loader.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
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

#if defined(__clang__)
#define BRHPO_NO_COVERAGE __attribute__((no_sanitize("coverage")))
#else
#define BRHPO_NO_COVERAGE
#endif

namespace brhpo {
namespace {

// Appends the triangles of `node` and its children, with their accumulated transforms.
void CollectNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                 const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  aiMatrix3x3 normal_transform(transform);
  normal_transform.Inverse().Transpose();
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    if (node.mMeshes[m] >= scene.mNumMeshes || scene.mMeshes[node.mMeshes[m]] == nullptr) {
      throw Error("node '" + std::string(node.mName.C_Str()) + "' names mesh " +
                  std::to_string(node.mMeshes[m]) + " of " + std::to_string(scene.mNumMeshes));
    }
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const uint32_t base = static_cast<uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out.vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
      if (mesh.HasNormals()) {
        aiVector3D n = normal_transform * mesh.mNormals[v];
        // A scaled normal transforms with the inverse scale.
        Eigen::Vector3d nn(n.x / scale.x(), n.y / scale.y(), n.z / scale.z());
        const double len = nn.norm();
        out.normals.push_back(len > 0 ? Eigen::Vector3d(nn / len) : Eigen::Vector3d::UnitZ());
      }
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not surfaces
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices) {
          throw Error("a face of mesh '" + std::string(mesh.mName.C_Str()) + "' names vertex " +
                      std::to_string(face.mIndices[k]) + " of " +
                      std::to_string(mesh.mNumVertices));
        }
        out.indices.push_back(base + face.mIndices[k]);
      }
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    if (node.mChildren[c] == nullptr) continue;
    CollectNode(scene, *node.mChildren[c], transform, scale, out);
  }
}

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

// ---- assimp in a child process -------------------------------------------------------------
// assimp 5.2 (Debian 12) is not robust against malformed files: fuzzing found COLLADA inputs on
// which it dereferences null, or asks for 6 GB (tests/fuzz/urdf_loader/). A user's broken mesh
// must end in an Error naming the file, not in a crash of the whole run, so the import runs in
// a forked child that writes the flattened triangles into an in-memory file; the parent watches
// its time and memory and turns a crash, a hang or runaway memory into an Error.

// Reads the scene with assimp and flattens it (the part that runs in the child).
TriangleMesh ImportWithAssimp(const std::string& path, const Eigen::Vector3d& scale) {
  Assimp::Importer importer;
  // URDF reads mesh coordinates in the link frame as they are (RViz and Gazebo do the same):
  // assimp must not turn a Z_UP COLLADA file into its own Y-up convention. The file's <unit>
  // is still applied.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_JoinIdenticalVertices | aiProcess_Triangulate | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "incomplete scene";
    throw Error(reason);
  }
  TriangleMesh mesh;
  CollectNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, mesh);
  return mesh;
}

// The child's message: one byte (0 triangles follow, 1 an error message follows), then
// uint64 counts and the raw arrays, or the message's bytes.
void Append(std::string& out, const void* data, size_t bytes) {
  out.append(static_cast<const char*>(data), bytes);
}

std::string Encode(const TriangleMesh& mesh) {
  std::string out(1, '\0');
  const uint64_t counts[3] = {mesh.vertices.size(), mesh.normals.size(), mesh.indices.size()};
  Append(out, counts, sizeof(counts));
  for (const Eigen::Vector3d& v : mesh.vertices) Append(out, v.data(), 3 * sizeof(double));
  for (const Eigen::Vector3d& n : mesh.normals) Append(out, n.data(), 3 * sizeof(double));
  if (!mesh.indices.empty()) {
    Append(out, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
  }
  return out;
}

// Decodes the child's message; throws Error(reason) when it is an error or malformed.
TriangleMesh Decode(const std::string& in) {
  if (in.empty()) throw Error("the import process sent nothing");
  if (in[0] == 1) throw Error(in.substr(1));
  uint64_t counts[3];
  if (in[0] != 0 || in.size() < 1 + sizeof(counts)) {
    throw Error("the import process sent a malformed reply");
  }
  std::memcpy(counts, in.data() + 1, sizeof(counts));
  const uint64_t need = 1 + sizeof(counts) + (counts[0] + counts[1]) * 3 * sizeof(double) +
                        counts[2] * sizeof(uint32_t);
  if (counts[0] > in.size() || counts[1] > in.size() || counts[2] > in.size() ||
      need != in.size()) {
    throw Error("the import process sent a malformed reply");
  }
  TriangleMesh mesh;
  const char* at = in.data() + 1 + sizeof(counts);
  auto read_points = [&](std::vector<Eigen::Vector3d>& points, uint64_t n) {
    points.resize(n);
    for (Eigen::Vector3d& p : points) {
      std::memcpy(p.data(), at, 3 * sizeof(double));
      at += 3 * sizeof(double);
    }
  };
  read_points(mesh.vertices, counts[0]);
  read_points(mesh.normals, counts[1]);
  mesh.indices.resize(counts[2]);
  if (counts[2] > 0) std::memcpy(mesh.indices.data(), at, counts[2] * sizeof(uint32_t));
  return mesh;
}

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

// Resident memory of process `pid` in bytes (0 when it cannot be read).
BRHPO_NO_COVERAGE long long ResidentBytes(pid_t pid) {
  std::ifstream statm("/proc/" + std::to_string(pid) + "/statm");
  long long pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0;
  return resident * ::sysconf(_SC_PAGESIZE);
}

[[noreturn]] void RunChild(int fd, const std::string& path, const Eigen::Vector3d& scale) {
  // What assimp or a sanitizer would print about the file is replaced by the parent's message.
  const int null_fd = ::open("/dev/null", O_WRONLY);
  if (null_fd >= 0) {
    ::dup2(null_fd, STDOUT_FILENO);
    ::dup2(null_fd, STDERR_FILENO);
  }
  std::string reply;
  try {
    reply = Encode(ImportWithAssimp(path, scale));
  } catch (const std::exception& e) {
    reply = std::string(1, '\1') + (dynamic_cast<const Error*>(&e) != nullptr
                                        ? static_cast<const Error&>(e).message()
                                        : std::string(e.what()));
  }
  for (size_t done = 0; done < reply.size();) {
    const ssize_t n = ::write(fd, reply.data() + done, reply.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::_exit(3);
    done += static_cast<size_t>(n);
  }
  ::_exit(0);  // no atexit handlers or static destructors: they belong to the parent
}

// Imports `path` in a child process; throws Error(reason) on any failure. The child writes its
// reply into an anonymous in-memory file that the parent reads in one piece once the child has
// ended, and the watchdog loop is hidden from coverage: how often it turns, or how a pipe would
// split the reply, depends on timing, and a fuzzer's runs must repeat with the same seed.
BRHPO_NO_COVERAGE TriangleMesh ImportIsolated(const std::string& path,
                                              const Eigen::Vector3d& scale) {
  const long memory_mb = EnvLimit("BRHPO_MESH_MEMORY_MB", 4096);
  const long seconds = EnvLimit("BRHPO_MESH_SECONDS", 120);
  const int fd = ::memfd_create("brhpo-mesh-import", MFD_CLOEXEC);
  if (fd < 0) {
    throw Error(std::string("cannot make a buffer for the import process: ") +
                std::strerror(errno));
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fd);
    throw Error(std::string("cannot start the import process: ") + std::strerror(err));
  }
  if (pid == 0) RunChild(fd, path, scale);

  const auto start = std::chrono::steady_clock::now();
  std::string killed;  // why the parent stopped the child, if it did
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
  return Decode(reply);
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

}  // namespace brhpo

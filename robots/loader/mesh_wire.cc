#include "robots/loader/mesh_wire.h"

#include <cstdint>
#include <cstring>

#include "common/error.h"

namespace brhpo {
namespace {

void Append(std::string& out, const void* data, size_t bytes) {
  out.append(static_cast<const char*>(data), bytes);
}

}  // namespace

std::string EncodeMeshReply(const TriangleMesh& mesh) {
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

std::string EncodeMeshError(const std::string& message) { return std::string(1, '\1') + message; }

TriangleMesh DecodeMeshReply(const std::string& in) {
  if (in.empty()) throw Error("the import process sent nothing");
  if (in[0] == 1) throw Error(in.substr(1));
  uint64_t counts[3];
  if (in[0] != 0 || in.size() < 1 + sizeof(counts)) {
    throw Error("the import process sent a malformed reply");
  }
  std::memcpy(counts, in.data() + 1, sizeof(counts));
  if (counts[0] > in.size() || counts[1] > in.size() || counts[2] > in.size() ||
      1 + sizeof(counts) + (counts[0] + counts[1]) * 3 * sizeof(double) +
              counts[2] * sizeof(uint32_t) !=
          in.size()) {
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

}  // namespace brhpo

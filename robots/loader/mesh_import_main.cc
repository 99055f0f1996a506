// brhpo-mesh-import PATH SX SY SZ: reads the mesh file at PATH with assimp, flattens its nodes
// into one triangle mesh scaled component-wise by (SX, SY, SZ), and writes the reply of
// robots/loader/mesh_wire.h on stdout. The loader (mesh_loader.cc) starts it as a program of
// its own for each mesh, watches its time and memory, and reads the reply: assimp is not robust
// against malformed files, and a fresh process is the only place where it may crash, hang or
// allocate without bound that a multithreaded caller survives (a forked copy of the caller
// inherits whatever locks its other threads held, and can wait on them for ever).
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <unistd.h>

#include <assimp/Importer.hpp>
#include <cerrno>
#include <cstdlib>
#include <exception>
#include <string>

#include "common/error.h"
#include "robots/loader/mesh_wire.h"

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

double ParseScale(const char* text) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0') throw Error(std::string("scale '") + text + "' is not a number");
  return value;
}

}  // namespace
}  // namespace brhpo

int main(int argc, char** argv) {
  std::string reply;
  if (argc != 5) {
    reply = brhpo::EncodeMeshError(
        "usage: brhpo-mesh-import PATH SX SY SZ (the mesh loader starts this program)");
  } else {
    try {
      const Eigen::Vector3d scale(brhpo::ParseScale(argv[2]), brhpo::ParseScale(argv[3]),
                                  brhpo::ParseScale(argv[4]));
      reply = brhpo::EncodeMeshReply(brhpo::ImportWithAssimp(argv[1], scale));
    } catch (const brhpo::Error& e) {
      reply = brhpo::EncodeMeshError(e.message());
    } catch (const std::exception& e) {
      reply = brhpo::EncodeMeshError(e.what());
    }
  }
  for (size_t done = 0; done < reply.size();) {
    const ssize_t n = ::write(STDOUT_FILENO, reply.data() + done, reply.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ::_exit(3);
    done += static_cast<size_t>(n);
  }
  // No leak report or static destructors: what assimp keeps at exit is not the caller's concern.
  ::_exit(0);
}

#include "robots/loader/mesh_loader.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>

namespace brhpo {
namespace {

// Appends the triangles of `node` and its children, with their accumulated transforms.
void CollectNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                 const Eigen::Vector3d& scale, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  aiMatrix3x3 normal_transform(transform);
  normal_transform.Inverse().Transpose();
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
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
      for (int k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    CollectNode(scene, *node.mChildren[c], transform, scale, out);
  }
}

}  // namespace

std::shared_ptr<const TriangleMesh> LoadTriangleMesh(const std::string& path,
                                                     const Eigen::Vector3d& scale,
                                                     const Location& where) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(where, "mesh file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) throw Error(where, "mesh file '" + path + "' is a directory");
  if (!std::ifstream(path).good()) {
    throw Error(where, "mesh file '" + path + "' cannot be opened for reading");
  }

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
    throw Error(where, "cannot read mesh '" + path + "': " + reason);
  }

  auto mesh = std::make_shared<TriangleMesh>();
  mesh->source = path;
  CollectNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, *mesh);
  if (mesh->indices.empty()) {
    throw Error(where, "mesh '" + path + "' holds no triangles");
  }
  if (mesh->normals.size() != mesh->vertices.size()) mesh->normals.clear();
  return mesh;
}

}  // namespace brhpo

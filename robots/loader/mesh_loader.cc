#include "robots/loader/mesh_loader.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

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

}  // namespace

std::shared_ptr<const TriangleMesh> LoadTriangleMesh(const std::string& path,
                                                     const Eigen::Vector3d& scale,
                                                     const Location& where) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(where, "mesh file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) throw Error(where, "mesh file '" + path + "' is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) throw Error(where, "mesh file '" + path + "' cannot be opened for reading");
  // Read once, for the checks assimp needs done before it sees the file.
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  if (IsCollada(path, text)) CheckColladaNumberLists(text, path, where);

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

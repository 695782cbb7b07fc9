#include "sim/world/mesh_file.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <functional>

#include "common/yaml_file.h"

namespace save::sim {

TriangleMesh LoadMeshFile(const std::string& path, const Eigen::Vector3d& scale, size_t max_triangles) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw YamlError(path + ": no such mesh file");
  // assimp holds a whole file in memory before the triangles can be counted: a file this
  // large (a 4 M-triangle binary STL is 200 MB) is refused before it is read.
  const uintmax_t bytes = fs::file_size(path, ec);
  if (!ec && bytes > kMaxMeshFileBytes) {
    throw YamlError(path + ": " + std::to_string(bytes >> 20) + " MiB, more than the " +
                    std::to_string(kMaxMeshFileBytes >> 20) + " MiB a mesh file may have");
  }
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  Assimp::Importer importer;
  // Points and lines carry no surface: leave them out rather than fail on them.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw YamlError(path + ": cannot read the mesh: " + importer.GetErrorString());
  }
  size_t triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) triangles += scene->mMeshes[m]->mNumFaces;
  if (triangles > max_triangles) {
    throw YamlError(path + ": " + std::to_string(triangles) + " triangles, more than the " +
                    std::to_string(max_triangles) + " a mesh may have");
  }
  // assimp turns a COLLADA file's up axis into y up (its own convention); Gazebo's world
  // is z up, so y up is turned back: (x, y, z) -> (x, -z, y).
  aiMatrix4x4 root;
  if (extension == ".dae") root = aiMatrix4x4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
  TriangleMesh mesh;
  const std::function<void(const aiNode*, const aiMatrix4x4&)> add = [&](const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 X = parent * node->mTransformation;
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      const aiMesh* m = scene->mMeshes[node->mMeshes[i]];
      if (!(m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
      const int base = static_cast<int>(mesh.vertices.size());
      for (unsigned v = 0; v < m->mNumVertices; ++v) {
        const aiVector3D p = X * m->mVertices[v];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          throw YamlError(path + ": vertex " + std::to_string(v) + " of mesh " + std::to_string(node->mMeshes[i]) + " is not finite");
        }
        mesh.vertices.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
      }
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiFace& face = m->mFaces[f];
        if (face.mNumIndices != 3) continue;
        mesh.triangles.push_back({base + int(face.mIndices[0]), base + int(face.mIndices[1]), base + int(face.mIndices[2])});
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) add(node->mChildren[c], X);
  };
  add(scene->mRootNode, root);
  if (mesh.triangles.empty()) throw YamlError(path + ": the mesh has no triangles");
  return mesh;
}

}  // namespace save::sim

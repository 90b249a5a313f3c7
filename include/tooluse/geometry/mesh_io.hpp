#pragma once
// Mesh files → TriangleMesh with Assimp (STL, OBJ, PLY, DAE, ...). The only header that includes
// Assimp; it comes with the tooluse::mesh component.
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <filesystem>
#include <string>

#include "tooluse/geometry/mesh.hpp"

namespace tooluse {

namespace detail {
inline void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, std::vector<Vector3>& vertices,
                        std::vector<Eigen::Vector3i>& faces) {
  const aiMatrix4x4 T = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 3)
        faces.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                           base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) append_node(scene, *node.mChildren[c], T, vertices, faces);
}
}  // namespace detail

/// Loads every triangle of a mesh file, in the file's units and frame (node transforms applied;
/// COLLADA's up-axis and unit conventions are Assimp's). Errors name the file and the problem:
/// missing, unreadable, no triangles, non-finite coordinates.
inline TriangleMesh load_mesh(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw Error("mesh file '" + path.string() + "' does not exist");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                              aiProcess_SortByPType | aiProcess_DropNormals);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw Error("mesh file '" + path.string() + "' could not be read: " + importer.GetErrorString());
  std::vector<Vector3> vertices;
  std::vector<Eigen::Vector3i> faces;
  detail::append_node(*scene, *scene->mRootNode, aiMatrix4x4(), vertices, faces);
  if (faces.empty()) throw Error("mesh file '" + path.string() + "' has no triangles");
  TriangleMesh mesh;
  mesh.vertices.resize(3, static_cast<Eigen::Index>(vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i) mesh.vertices.col(static_cast<Eigen::Index>(i)) = vertices[i];
  mesh.faces.resize(3, static_cast<Eigen::Index>(faces.size()));
  for (std::size_t i = 0; i < faces.size(); ++i) mesh.faces.col(static_cast<Eigen::Index>(i)) = faces[i];
  if (!mesh.vertices.allFinite()) throw Error("mesh file '" + path.string() + "' has non-finite vertex coordinates");
  return mesh;
}

}  // namespace tooluse

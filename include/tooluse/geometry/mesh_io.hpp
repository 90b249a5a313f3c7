#pragma once
// Mesh files → TriangleMesh with Assimp (STL, OBJ, PLY, DAE, ...). The only header that includes
// Assimp; it comes with the tooluse::mesh component. Polygons are split into triangles here, not
// by Assimp's Triangulate step, which aborts the process on some malformed PLY files (an
// ai_assert that Debian's build keeps).
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tooluse/geometry/mesh.hpp"
#include "tooluse/geometry/ply.hpp"

namespace tooluse {

/// The largest mesh file read, in bytes, and the most triangles a mesh may have.
inline constexpr std::uintmax_t max_mesh_file_bytes = 1ull << 30;
inline constexpr std::size_t max_mesh_triangles = 10'000'000;

namespace detail {
inline void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, std::vector<Vector3>& vertices,
                        std::vector<Eigen::Vector3i>& faces, int depth = 0) {
  if (depth > 1000) throw Error("its node tree is more than 1000 deep");
  const aiMatrix4x4 T = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    if (node.mMeshes[m] >= scene.mNumMeshes || scene.mMeshes[node.mMeshes[m]] == nullptr) throw Error("a node names a mesh it does not hold");
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh.mNumVertices) throw Error("a face names vertex " + std::to_string(face.mIndices[k]) + " of " + std::to_string(mesh.mNumVertices));
      for (unsigned k = 2; k < face.mNumIndices; ++k)  // a fan: points and lines give none
        faces.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[k - 1]),
                           base + static_cast<int>(face.mIndices[k]));
      if (faces.size() > max_mesh_triangles) throw Error("more than " + std::to_string(max_mesh_triangles) + " triangles");
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    if (node.mChildren[c]) append_node(scene, *node.mChildren[c], T, vertices, faces, depth + 1);
}

// PLY by the project's own parser: Assimp 5.2's PLY importer hangs on some malformed headers.
inline TriangleMesh load_ply_mesh(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open mesh file '" + path.string() + "'");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  PlyContents ply = parse_ply_mesh(bytes, path.string());
  if (ply.triangles.cols() == 0) throw Error("mesh file '" + path.string() + "' has no triangles");
  if (!ply.vertices.allFinite()) throw Error("mesh file '" + path.string() + "' has non-finite vertex coordinates");
  TriangleMesh mesh;
  mesh.vertices = std::move(ply.vertices);
  mesh.faces = std::move(ply.triangles);
  return mesh;
}
}  // namespace detail

/// Loads every triangle of a mesh file, in the file's units and frame (node transforms applied;
/// COLLADA's up-axis and unit conventions are Assimp's; PLY is read by geometry/ply.hpp). Errors name the file and the problem:
/// missing, unreadable, larger than `max_mesh_file_bytes` or `max_mesh_triangles`, no triangles,
/// non-finite coordinates.
inline TriangleMesh load_mesh(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw Error("mesh file '" + path.string() + "' does not exist");
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) throw Error("cannot read mesh file '" + path.string() + "': " + ec.message());
  if (bytes > max_mesh_file_bytes)
    throw Error("mesh file '" + path.string() + "' is " + std::to_string(bytes) + " bytes, more than the " + std::to_string(max_mesh_file_bytes) + " read");
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".ply") return detail::load_ply_mesh(path);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure | aiProcess_JoinIdenticalVertices | aiProcess_DropNormals);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw Error("mesh file '" + path.string() + "' could not be read: " + importer.GetErrorString());
  std::vector<Vector3> vertices;
  std::vector<Eigen::Vector3i> faces;
  try {
    detail::append_node(*scene, *scene->mRootNode, aiMatrix4x4(), vertices, faces);
  } catch (const Error& e) {
    throw Error("mesh file '" + path.string() + "': " + std::string(e.what()).substr(std::string("tooluse: ").size()));
  }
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

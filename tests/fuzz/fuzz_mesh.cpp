// load_mesh (Assimp) on arbitrary bytes as an OBJ, STL, PLY or DAE file (FUZZ_EXTENSION).
#include "fuzz_support.hpp"
#include "tooluse/geometry/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tooluse::fuzz::write_input(data, size, FUZZ_EXTENSION);
  tooluse::fuzz::expect_only_tooluse_errors([&] {
    const tooluse::TriangleMesh mesh = tooluse::load_mesh(path);
    tooluse::fuzz::require(mesh.faces.cols() > 0 && mesh.vertices.allFinite(), "a loaded mesh has triangles and finite vertices");
    tooluse::fuzz::require(mesh.faces.minCoeff() >= 0 && mesh.faces.maxCoeff() < mesh.vertices.cols(), "every face names a vertex");
  });
  return 0;
}

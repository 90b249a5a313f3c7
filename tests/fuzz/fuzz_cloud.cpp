// load_point_cloud on arbitrary bytes, as a PLY, PCD or text cloud (FUZZ_EXTENSION picks which).
#include "fuzz_support.hpp"
#include "tooluse/perception/cloud_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tooluse::fuzz::write_input(data, size, FUZZ_EXTENSION);
  tooluse::fuzz::expect_only_tooluse_errors([&] {
    const tooluse::Points3 points = tooluse::load_point_cloud(path);
    tooluse::fuzz::require(points.cols() > 0 && points.allFinite(), "a loaded cloud has points, all finite");
  });
  return 0;
}

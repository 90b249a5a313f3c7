// Episodes on the YCB scans (registered only when the assets folder exists): meshes the project
// never generated, perceived from simulated scans, run on the simulated PR2.
#include "tooluse/geometry/mesh_io.hpp"
#include "tooluse/skills/episode.hpp"
#undef CHECK
#include <catch2/catch.hpp>

using namespace tooluse;

namespace {
skills::EpisodeObject ycb(const std::string& folder) {
  const auto path = std::filesystem::path(TOOLUSE_ASSETS_DIR) / "objects" / "ycb" / folder / "google_16k" / "textured.obj";
  return {folder, load_mesh(path), std::nullopt};
}
}  // namespace

TEST_CASE("YCB: the spatula and the knife scrape butter into the YCB bowl and mug", "[skills][sim][assets]") {
  for (const char* tool : {"033_spatula", "032_knife"})
    for (const char* container : {"024_bowl", "025_mug"}) {
      const auto r = skills::run_episode(Task::scrape, ycb(tool), ycb(container));
      INFO(tool << " into " << container << ": " << r.reason);
      REQUIRE(r.phases.size() == 3);
      CHECK(r.metric.value == 1.0);  // the butter is inside the container's footprint and height
      CHECK(r.success);
    }
}

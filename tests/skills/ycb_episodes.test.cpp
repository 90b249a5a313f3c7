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

TEST_CASE("YCB: the spatula scrapes butter into the YCB bowl", "[skills][sim][assets]") {
  const auto r = skills::run_episode(Task::scrape, ycb("033_spatula"), ycb("024_bowl"));
  INFO(r.reason);
  for (const auto& p : r.phases) INFO(p.name << ": " << p.reason);
  REQUIRE(r.phases.size() == 3);
  CHECK(r.metric.value == 1.0);  // the butter is inside the bowl's footprint and height
  CHECK(r.success);
}

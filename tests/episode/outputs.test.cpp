// What an episode leaves behind: a trajectory CSV that replays to the same end state, pictures
// of every phase and of the goal distance, and clear errors for files that are not trajectories.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "tooluse/episode/episode.hpp"
#include "tooluse/episode/json.hpp"
#include "tooluse/episode/picture.hpp"
#undef CHECK
#include <catch2/catch.hpp>

using namespace tooluse;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tooluse_skills_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
/// Width and height from a PNG's IHDR chunk; zeros when the file is not a PNG.
std::pair<int, int> png_size(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[24] = {};
  in.read(reinterpret_cast<char*>(b), 24);
  if (!in || b[0] != 0x89 || b[1] != 'P' || b[2] != 'N' || b[3] != 'G') return {0, 0};
  auto be = [&](int o) { return (b[o] << 24) | (b[o + 1] << 16) | (b[o + 2] << 8) | b[o + 3]; };
  return {be(16), be(20)};
}
}  // namespace

TEST_CASE("a scrape's trajectory CSV replays in the simulator to the same end state", "[skills][sim][replay]") {
  const auto tool = episode::kitchen_tool_object("spatula_flat");
  const auto bowl = episode::kitchen_container_object("bowl");
  const auto recorded = episode::run_episode(Task::scrape, tool, bowl);
  REQUIRE(recorded.success);
  const fs::path dir = scratch("replay");
  episode::write_trajectory_csv((dir / "trajectory.csv").string(), recorded);

  episode::EpisodeOptions options;
  options.replay = episode::read_trajectory_csv((dir / "trajectory.csv").string());
  REQUIRE(options.replay->times.size() == recorded.trajectory.size());
  const auto replayed = episode::run_episode(Task::scrape, tool, bowl, options);
  INFO(replayed.reason);
  CHECK(replayed.replayed);
  CHECK(replayed.phases.empty());  // no skill ran: only the recorded joints
  CHECK(replayed.success == recorded.success);
  CHECK(replayed.metric.value == recorded.metric.value);
  // the arm followed the recording, and the tool ended where it ended before
  const auto& a = recorded.trajectory.back();
  const auto& b = replayed.trajectory.back();
  CHECK((a.q - b.q).cwiseAbs().maxCoeff() < 0.01);
  CHECK((a.world_T_tool.translation() - b.world_T_tool.translation()).norm() < 0.005);
  // the butter ends in the bowl both times (the metric above), near the same place: it slides
  // once it drops, so the replay's rest point differs; measured 0.4-2.0 cm over seeds 0-4 in
  // Release and 2.3 cm for seed 0 under ASan + UBSan, hence 4 cm
  REQUIRE(a.material.size() == 1);
  REQUIRE(b.material.size() == 1);
  CHECK((a.material[0] - b.material[0]).norm() < 0.04);

  SECTION("pictures: one scene per phase and the settled end, and the goal-distance plot") {
    const auto paths = episode::save_phase_pictures((dir / "pictures").string(), recorded, tool.mesh, &bowl.mesh);
    REQUIRE(paths.size() == recorded.phases.size() + 1);
    for (const auto& p : paths) CHECK(png_size(p) == std::pair<int, int>(1040, 476));
    episode::save_error_plot((dir / "goal_distance.png").string(), recorded);
    CHECK(png_size(dir / "goal_distance.png") == std::pair<int, int>(900, 420));
  }
  SECTION("material lost off the table is drawn, but does not reframe the pictures") {
    auto lost = recorded;
    for (auto& shot : lost.snapshots) shot.material.push_back(recorded.table_top_centre + Eigen::Vector3d(0.1, 0, -3.0));
    const auto framed = episode::save_phase_pictures((dir / "framed").string(), recorded, tool.mesh, &bowl.mesh);
    const auto with_lost = episode::save_phase_pictures((dir / "lost").string(), lost, tool.mesh, &bowl.mesh);
    REQUIRE(framed.size() == with_lost.size());
    auto bytes = [](const std::string& path) {
      std::ifstream in(path, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), {});
    };
    for (std::size_t k = 0; k < framed.size(); ++k) {
      INFO(framed[k]);
      CHECK_FALSE(bytes(framed[k]).empty());
      CHECK(bytes(framed[k]) == bytes(with_lost[k]));  // the same pixels: the fall 3 m below is out of frame
    }
  }
  fs::remove_all(dir);
}

TEST_CASE("trajectory files that are not trajectories are refused with the line and the reason", "[skills][replay]") {
  const fs::path dir = scratch("csv");
  auto write = [&](const std::string& text) {
    std::ofstream(dir / "t.csv") << text;
    return (dir / "t.csv").string();
  };
  auto message = [&](const std::string& text) {
    try {
      episode::read_trajectory_csv(write(text));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message(""), Catch::Contains("is empty"));
  CHECK_THAT(message("t,a\n0,1\n"), Catch::Contains("must start with 'time'"));
  CHECK_THAT(message("time,a,b\n0,1\n"), Catch::Contains("line 2: 2 values, the header has 3"));
  CHECK_THAT(message("time,a\n0,1\n1,x\n"), Catch::Contains("line 3: 'x' in column 'a' is not a finite number"));
  CHECK_THAT(message("time,a\n0,nan\n"), Catch::Contains("not a finite number"));
  CHECK_THAT(message("time,a\n0,1\n0,2\n"), Catch::Contains("line 3: time does not increase"));
  CHECK_THAT(message("time,a\n"), Catch::Contains("no rows"));
  CHECK_THROWS_WITH(episode::read_trajectory_csv((dir / "missing.csv").string()), Catch::Contains("cannot read trajectory"));
  // a readable file for another robot: the episode says so and runs nothing
  episode::EpisodeOptions options;
  options.replay = episode::read_trajectory_csv(write("time,elbow\n0,0.1\n0.5,0.2\n"));
  const auto r = episode::run_episode(Task::cut, episode::kitchen_tool_object("chef_knife"), std::nullopt, options);
  CHECK_FALSE(r.success);
  CHECK_THAT(r.reason, Catch::Contains("not the arm's"));
  fs::remove_all(dir);
}

TEST_CASE("plots refuse data they cannot draw", "[io][plot]") {
  io::LinePlot plot;
  plot.title = "empty";
  CHECK_THROWS_WITH(io::save_png(plot, "/nonexistent/x.png"), Catch::Contains("no finite points"));
  plot.series.push_back({"nan", {0.0, 1.0}, {std::nan(""), std::nan("")}});
  CHECK_THROWS_WITH(io::save_png(plot, "/nonexistent/x.png"), Catch::Contains("no finite points"));
  plot.series[0].y = {0.0, 1.0};
  CHECK_THROWS_WITH(io::save_png(plot, "/nonexistent/dir/x.png"), Catch::Contains("cannot write picture"));
  io::HeatMap map;
  map.title = "ragged";
  map.rows = {"a"};
  map.columns = {"x", "y"};
  map.values = {{1.0}};
  CHECK_THROWS_WITH(io::save_png(map, "/nonexistent/x.png"), Catch::Contains("a row does not match the columns"));
}

// Every input a fuzz target once failed on (tests/fuzz/regressions/TARGET/*), given to the reader
// that target drives: each is read or refused with a one-line tooluse::Error, nothing else.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tooluse/episode/json.hpp"
#include "tooluse/episode/settings.hpp"
#include "tooluse/geometry/corpus.hpp"
#include "tooluse/geometry/mesh_io.hpp"
#include "tooluse/kinematics/urdf.hpp"
#include "tooluse/perception/cloud_io.hpp"

namespace fs = std::filesystem;
namespace ep = tooluse::episode;

namespace {
std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The reader a target fuzzes, on one input file.
void read_as(const std::string& target, const fs::path& input) {
  const std::string bytes = read_bytes(input);
  if (target.rfind("fuzz_cloud_", 0) == 0) {
    (void)tooluse::parse_point_cloud(bytes, "." + target.substr(11), input.string());
  } else if (target.rfind("fuzz_mesh_", 0) == 0) {
    const fs::path copy = fs::temp_directory_path() / ("tooluse_regression." + target.substr(10));
    fs::copy_file(input, copy, fs::copy_options::overwrite_existing);
    (void)tooluse::load_mesh(copy);
  } else if (target == "fuzz_urdf") {
    (void)tooluse::kinematics::parse_urdf(bytes);
  } else if (target == "fuzz_settings") {
    ep::EpisodeOptions options;
    std::istringstream lines(bytes);
    for (std::string line; std::getline(lines, line);) {
      try {
        ep::set_episode_option(options, line);
      } catch (const tooluse::Error& e) {
        CHECK(std::string(e.what()).find('\n') == std::string::npos);
      }
    }
  } else if (target == "fuzz_corpus_names") {
    (void)tooluse::parse_corpus_name(bytes);
    (void)tooluse::expand_corpus_names(bytes, tooluse::corpus_tool_kinds());
  } else if (target == "fuzz_result_json") {
    (void)nlohmann::json::parse(bytes, nullptr, false).get<ep::EpisodeResult>();
  } else if (target == "fuzz_trajectory_csv") {
    (void)ep::read_trajectory_csv(input.string());
  } else {
    FAIL("no reader for the fuzz target '" << target << "'");
  }
}
}  // namespace

TEST_CASE("inputs that fuzzing found are read or refused with one clear line", "[io][errors][fuzz]") {
  const fs::path root = fs::path(TOOLUSE_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
  REQUIRE(fs::is_directory(root));
  int inputs = 0;
  for (const auto& target : fs::directory_iterator(root)) {
    for (const auto& input : fs::directory_iterator(target.path())) {
      INFO(input.path().string());
      ++inputs;
      try {
        read_as(target.path().filename().string(), input.path());
      } catch (const tooluse::Error& e) {
        const std::string what = e.what();
        CHECK(what.rfind("tooluse: ", 0) == 0);
        CHECK(what.find('\n') == std::string::npos);
      }
    }
  }
  CHECK(inputs > 0);
}

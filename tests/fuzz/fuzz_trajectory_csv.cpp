// read_trajectory_csv on arbitrary bytes: what it accepts has finite, increasing times and one
// value per named joint in every row.
#include "fuzz_support.hpp"
#include "tooluse/episode/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = tooluse::fuzz::write_input(data, size, ".csv");
  tooluse::fuzz::expect_only_tooluse_errors([&] {
    const tooluse::episode::JointTrajectory t = tooluse::episode::read_trajectory_csv(path);
    tooluse::fuzz::require(!t.times.empty() && t.times.size() == t.positions.size(), "one row of positions per time");
    for (std::size_t i = 0; i < t.times.size(); ++i) {
      tooluse::fuzz::require(std::isfinite(t.times[i]) && (i == 0 || t.times[i] > t.times[i - 1]), "times are finite and increase");
      tooluse::fuzz::require(t.positions[i].size() == static_cast<Eigen::Index>(t.joint_names.size()) && t.positions[i].allFinite(),
                             "every row has a finite value per joint");
    }
  });
  return 0;
}

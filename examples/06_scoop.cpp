// 06: scoop grains out of a bowl with a ladle.
// The skill drives the centre of the ladle's bowl, not its tip, down to the container's measured
// bottom; a container too shallow for the ladle's head is refused before anything moves.
#include <cstdio>

#include "tooluse/io/episode_json.hpp"
#include "tooluse/io/episode_picture.hpp"
#include "tooluse/geometry/primitives.hpp"

namespace sk = tooluse::skills;

int main() {
  const sk::EpisodeObject ladle = sk::kitchen_tool_object("ladle");
  const sk::EpisodeObject bowl = sk::kitchen_container_object("bowl");
  const sk::EpisodeResult r = sk::run_episode(tooluse::Task::scoop, ladle, bowl);
  std::printf("measured depth %.3f m; %s (%s)\n", r.container_model->depth, r.success ? "SUCCESS" : "FAILURE", r.reason.c_str());
  const auto pictures = tooluse::io::save_phase_pictures("06_scoop", r, ladle.mesh, &bowl.mesh);
  tooluse::io::save_error_plot("06_scoop/goal_distance.png", r);
  std::printf("pictures: 06_scoop/ (%zu scenes and goal_distance.png)\n", pictures.size());

  // A tray 1.5 cm deep: the same call says why it will not scoop from it.
  const sk::EpisodeObject tray{"tray", tooluse::make_vessel({{0, 0}, {0.10, 0}, {0.10, 0.015}}, 0.004, 48), std::nullopt};
  const sk::EpisodeResult refused = sk::run_episode(tooluse::Task::scoop, ladle, tray);
  std::printf("tray: %s (%s)\n", refused.success ? "SUCCESS" : "FAILURE", refused.reason.c_str());
  return r.success && !refused.success ? 0 : 3;
}

// 06: scoop grains out of a bowl with a ladle.
// The skill drives the centre of the ladle's bowl, not its tip, down to the container's measured
// bottom; a container too shallow for the ladle's head is refused before anything moves.
#include <cstdio>

#include "tooluse/episode/episode.hpp"
#include "tooluse/episode/json.hpp"
#include "tooluse/episode/picture.hpp"
#include "tooluse/geometry/primitives.hpp"

namespace ep = tooluse::episode;

int main() {
  const ep::EpisodeObject ladle = ep::kitchen_tool_object("ladle");
  const ep::EpisodeObject bowl = ep::kitchen_container_object("bowl");
  const ep::EpisodeResult r = ep::run_episode(tooluse::Task::scoop, ladle, bowl);
  std::printf("measured depth %.3f m; %s (%s)\n", r.container_model->depth, r.success ? "SUCCESS" : "FAILURE", r.reason.c_str());
  const auto pictures = tooluse::episode::save_phase_pictures("06_scoop", r, ladle.mesh, &bowl.mesh);
  tooluse::episode::save_error_plot("06_scoop/goal_distance.png", r);
  std::printf("pictures: 06_scoop/ (%zu scenes and goal_distance.png)\n", pictures.size());

  // A tray 1.5 cm deep: the same call says why it will not scoop from it.
  const ep::EpisodeObject tray{"tray", tooluse::make_vessel({{0, 0}, {0.10, 0}, {0.10, 0.015}}, 0.004, 48), std::nullopt, std::nullopt};
  const ep::EpisodeResult refused = ep::run_episode(tooluse::Task::scoop, ladle, tray);
  std::printf("tray: %s (%s)\n", refused.success ? "SUCCESS" : "FAILURE", refused.reason.c_str());
  return r.success && !refused.success ? 0 : 3;
}

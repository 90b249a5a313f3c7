// 05: scrape butter off a spatula into a bowl, on the simulated PR2.
// The episode driver scans both objects, perceives them, puts the spatula in the right gripper
// at its perceived grasp, builds the scrape from the perceived heel and the measured rim, and
// runs it at 100 Hz until the butter's own verdict: is it inside the bowl?
#include <cstdio>

#include "tooluse/episode/episode.hpp"
#include "tooluse/episode/json.hpp"
#include "tooluse/episode/picture.hpp"

namespace ep = tooluse::episode;

int main() {
  const ep::EpisodeObject spatula = ep::kitchen_tool_object("spatula_flat");
  const ep::EpisodeObject bowl = ep::kitchen_container_object("bowl");
  const ep::EpisodeResult r = ep::run_episode(tooluse::Task::scrape, spatula, bowl);

  const auto& rim = r.container_model->rim;
  std::printf("perceived: heel %.3f %.3f %.3f (tool frame); rim centre %.3f %.3f %.3f, radius %.3f m\n", r.tool_features.heel.value.x(),
              r.tool_features.heel.value.y(), r.tool_features.heel.value.z(), rim.centre.x(), rim.centre.y(), rim.centre.z(), rim.radius());
  for (const auto& p : r.phases)
    std::printf("  %-13s %5.2f s to %5.2f s: %s\n", p.name.c_str(), p.start_time, p.end_time, p.reason.c_str());
  std::printf("scrape: %s (%s)\n", r.success ? "SUCCESS" : "FAILURE", r.reason.c_str());

  const auto pictures = tooluse::episode::save_phase_pictures("05_scrape", r, spatula.mesh, &bowl.mesh);
  tooluse::episode::save_error_plot("05_scrape/goal_distance.png", r);
  tooluse::episode::write_trajectory_csv("05_scrape/trajectory.csv", r);
  std::printf("pictures: 05_scrape/ (%zu scenes and goal_distance.png), trajectory: 05_scrape/trajectory.csv\n", pictures.size());
  return r.success ? 0 : 3;
}

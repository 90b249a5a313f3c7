// 07: cut a block with a chef's knife and with a table knife, and see a spatula refused.
// The blade comes down where its full-depth edge clears the far end of the material, presses to
// the table and pulls back; success is the block's own measure: every glue joint that lay across
// the blade's plane before the cut is broken. A table knife's blade is 18 mm deep and the block
// 32 mm high: held flat its handle would rest on the block, so it cuts tip-down, pitched until the
// blade's back end clears the block. A spatula has no blade, and the result says so.
#include <cstdio>

#include "tooluse/episode/episode.hpp"
#include "tooluse/episode/json.hpp"
#include "tooluse/episode/picture.hpp"

namespace ep = tooluse::episode;

int main() {
  int successes = 0;
  for (const char* name : {"chef_knife", "table_knife"}) {
    const ep::EpisodeObject knife = ep::kitchen_tool_object(name);
    const ep::EpisodeResult r = ep::run_episode(tooluse::Task::cut, knife, std::nullopt);
    const auto& f = r.tool_features;
    std::printf("%s: blade from %.3f m along the tool, edge to the tip %.3f m; %s (%s)\n", name, f.blade_point.value.x(),
                (f.tip.value - f.blade_point.value).dot(f.blade_direction.value), r.success ? "SUCCESS" : "FAILURE", r.reason.c_str());
    const std::string dir = std::string("07_cut_") + name;
    tooluse::episode::save_phase_pictures(dir, r, knife.mesh);
    tooluse::episode::save_error_plot(dir + "/goal_distance.png", r);
    std::printf("  pictures: %s/\n", dir.c_str());
    successes += r.success;
  }
  const ep::EpisodeResult refused = ep::run_episode(tooluse::Task::cut, ep::kitchen_tool_object("spatula_flat"), std::nullopt);
  std::printf("spatula_flat: %s (%s)\n", refused.success ? "SUCCESS" : "FAILURE", refused.reason.c_str());
  const bool explained = !refused.success && refused.reason.find("no part usable to cut") != std::string::npos;
  return successes == 2 && explained ? 0 : 3;
}

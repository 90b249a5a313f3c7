// 07: cut a block with a chef's knife, and see a knife too short for it fail.
// The blade comes down where its full-depth edge clears the far end of the material, presses to
// the table and pulls back; success is the block's own measure: no glue left across the blade's
// plane. A table knife's blade is 18 mm deep and the block 32 mm high: its handle meets the block
// before the edge is through, and the result counts the glue joints left across the cut.
#include <cstdio>

#include "tooluse/io/episode_json.hpp"
#include "tooluse/io/episode_picture.hpp"

namespace sk = tooluse::skills;

int main() {
  int failures = 0;
  for (const char* name : {"chef_knife", "table_knife"}) {
    const sk::EpisodeObject knife = sk::kitchen_tool_object(name);
    const sk::EpisodeResult r = sk::run_episode(tooluse::Task::cut, knife, std::nullopt);
    const auto& f = r.tool_features;
    std::printf("%s: blade from %.3f m along the tool, edge to the tip %.3f m; %s (%s)\n", name, f.blade_point.value.x(),
                (f.tip.value - f.blade_point.value).dot(f.blade_direction.value), r.success ? "SUCCESS" : "FAILURE", r.reason.c_str());
    const std::string dir = std::string("07_cut_") + name;
    tooluse::io::save_phase_pictures(dir, r, knife.mesh);
    tooluse::io::save_error_plot(dir + "/goal_distance.png", r);
    std::printf("  pictures: %s/\n", dir.c_str());
    failures += !r.success;
  }
  return failures == 1 ? 0 : 3;  // the chef's knife cuts, the table knife does not
}

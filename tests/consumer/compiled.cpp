// The compiled mode as a user's project takes it: headers that only declare the episode, linked
// against tooluse::compiled.
#include <cstdio>

#include <tooluse/episode/episode.hpp>

int main() {
  namespace ep = tooluse::episode;
  ep::EpisodeOptions options;
  options.rehearse_only = true;  // perceive, place, rehearse: the whole entry point, not the physics
  const ep::EpisodeResult result =
      ep::run_episode(tooluse::Task::scrape, ep::kitchen_tool_object("spatula_flat"), ep::kitchen_container_object("bowl"), options);
  std::printf("consumer (compiled): %s with %s and %s: %s\n", result.task.c_str(), result.tool.c_str(), result.container.c_str(),
              result.reason.c_str());
  return result.reason == "every goal within reach" ? 0 : 1;
}

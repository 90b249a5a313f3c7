// tooluse::compiled: run_episode, which dispatches to the three bundled tasks' episodes
// (bundled_episodes.hpp). It includes no task, skill or simulator header.
#include "tooluse/core/error.hpp"
#include "tooluse/episode/episode.hpp"

#include "bundled_episodes.hpp"

namespace tooluse::episode {

EpisodeResult run_episode(Task task, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                          const EpisodeOptions& options) {
  switch (task) {
    case Task::scrape: return detail::run_scrape(tool_object, container_object, options);
    case Task::scoop: return detail::run_scoop(tool_object, container_object, options);
    case Task::cut: return detail::run_cut(tool_object, container_object, options);
  }
  throw Error("unknown task");
}

}  // namespace tooluse::episode

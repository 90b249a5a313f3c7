#pragma once
// The definition of episode.hpp's `run_episode`: included by it in header-only use, compiled once
// into `tooluse::compiled` otherwise (src/episode*.cpp, one translation unit a task).
#include "tooluse/core/error.hpp"
#include "tooluse/episode/episode.hpp"
#include "tooluse/episode/simulate.hpp"
#include "tooluse/episode/tasks.hpp"

namespace tooluse::episode {

TOOLUSE_INLINE EpisodeResult run_episode(Task task, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                                         const EpisodeOptions& options) {
  switch (task) {
    case Task::scrape: return simulate(Scrape{options.scrape}, tool_object, container_object, options);
    case Task::scoop: return simulate(Scoop{options.scoop}, tool_object, container_object, options);
    case Task::cut: return simulate(Cut{options.cut}, tool_object, container_object, options);
  }
  throw Error("unknown task");
}

}  // namespace tooluse::episode

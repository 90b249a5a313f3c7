#pragma once
// The bundled tasks by name: `run_episode(Task::scrape, tool, container)` runs `Scrape` with the
// options' scrape parameters on the bundled PR2, and so on; `default_scene` names the bundled
// objects each task runs on when none are given.
#include "tooluse/episode/simulate.hpp"
#include "tooluse/episode/tasks.hpp"

namespace tooluse::episode {

/// Runs one episode of a bundled task with its parameters from `options`. Never throws for bad
/// objects or unreachable goals: the result says why.
inline EpisodeResult run_episode(Task task, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                                 const EpisodeOptions& options = {}) {
  switch (task) {
    case Task::scrape: return simulate(Scrape{options.scrape}, tool_object, container_object, options);
    case Task::scoop: return simulate(Scoop{options.scoop}, tool_object, container_object, options);
    case Task::cut: return simulate(Cut{options.cut}, tool_object, container_object, options);
  }
  throw Error("unknown task");
}

/// The scene each task runs on by default.
struct DefaultScene {
  std::string tool, container;
};
inline DefaultScene default_scene(Task task) {
  switch (task) {
    case Task::scrape: return {"spatula_flat", "bowl"};
    case Task::scoop: return {"ladle", "bowl"};
    case Task::cut: return {"chef_knife", "block"};
  }
  return {};
}

}  // namespace tooluse::episode

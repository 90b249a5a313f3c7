#pragma once
// The bundled tasks by name: `run_episode(Task::scrape, tool, container)` runs `Scrape` with the
// options' scrape parameters on the bundled PR2, and so on; `default_scene` names the bundled
// objects each task runs on when none are given. With `tooluse::compiled` (core/compiled.hpp)
// this header only declares `run_episode`: the three episodes are compiled once, in that library.
#include <optional>
#include <string>

#include "tooluse/core/compiled.hpp"
#include "tooluse/core/task.hpp"
#include "tooluse/episode/scene.hpp"

namespace tooluse::episode {

/// Runs one episode of a bundled task with its parameters from `options`. Never throws for bad
/// objects or unreachable goals: the result says why.
TOOLUSE_INLINE EpisodeResult run_episode(Task task, const EpisodeObject& tool_object, const std::optional<EpisodeObject>& container_object,
                                         const EpisodeOptions& options = {});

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

#ifndef TOOLUSE_COMPILED
#include "tooluse/episode/episode-inl.hpp"
#endif

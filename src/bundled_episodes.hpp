#pragma once
// tooluse::compiled's own: the bundled tasks' episodes, one translation unit each
// (episode_<task>.cpp), so that a change to one task's skill recompiles that task alone.
#include <optional>

#include "tooluse/episode/scene.hpp"

namespace tooluse::episode::detail {
EpisodeResult run_scrape(const EpisodeObject& tool, const std::optional<EpisodeObject>& container, const EpisodeOptions& options);
EpisodeResult run_scoop(const EpisodeObject& tool, const std::optional<EpisodeObject>& container, const EpisodeOptions& options);
EpisodeResult run_cut(const EpisodeObject& tool, const std::optional<EpisodeObject>& container, const EpisodeOptions& options);
}  // namespace tooluse::episode::detail

// tooluse::compiled: the cut episode on the bundled PR2, compiled once.
#include "tooluse/episode/cut_task.hpp"
#include "tooluse/episode/simulate.hpp"

#include "bundled_episodes.hpp"

namespace tooluse::episode::detail {
EpisodeResult run_cut(const EpisodeObject& tool, const std::optional<EpisodeObject>& container, const EpisodeOptions& options) {
  return simulate(Cut{options.cut}, tool, container, options);
}
}  // namespace tooluse::episode::detail

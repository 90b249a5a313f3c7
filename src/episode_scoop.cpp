// tooluse::compiled: the scoop episode on the bundled PR2, compiled once.
#include "tooluse/episode/scoop_task.hpp"
#include "tooluse/episode/simulate.hpp"

#include "bundled_episodes.hpp"

namespace tooluse::episode::detail {
EpisodeResult run_scoop(const EpisodeObject& tool, const std::optional<EpisodeObject>& container, const EpisodeOptions& options) {
  return simulate(Scoop{options.scoop}, tool, container, options);
}
}  // namespace tooluse::episode::detail

// tooluse::compiled: the scrape episode on the bundled PR2, compiled once.
#include "tooluse/episode/scrape_task.hpp"
#include "tooluse/episode/simulate.hpp"

#include "bundled_episodes.hpp"

namespace tooluse::episode::detail {
EpisodeResult run_scrape(const EpisodeObject& tool, const std::optional<EpisodeObject>& container, const EpisodeOptions& options) {
  return simulate(Scrape{options.scrape}, tool, container, options);
}
}  // namespace tooluse::episode::detail

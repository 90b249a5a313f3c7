// tooluse::compiled: the scrape episode on the bundled PR2, instantiated once.
#include "tooluse/episode/simulate.hpp"
#include "tooluse/episode/tasks.hpp"

namespace tooluse::episode {
template EpisodeResult simulate<pr2_arm_dof, Scrape>(Scrape, const RobotSetup&, const EpisodeObject&, const std::optional<EpisodeObject>&,
                                                  const EpisodeOptions&);
}  // namespace tooluse::episode

// tooluse::compiled: run_episode, which dispatches to the three bundled tasks. Their episodes are
// instantiated in episode_<task>.cpp, one translation unit each, so that they compile in parallel.
#include "tooluse/episode/simulate.hpp"
#include "tooluse/episode/tasks.hpp"

namespace tooluse::episode {
extern template EpisodeResult simulate<pr2_arm_dof, Scrape>(Scrape, const RobotSetup&, const EpisodeObject&,
                                                            const std::optional<EpisodeObject>&, const EpisodeOptions&);
extern template EpisodeResult simulate<pr2_arm_dof, Scoop>(Scoop, const RobotSetup&, const EpisodeObject&,
                                                           const std::optional<EpisodeObject>&, const EpisodeOptions&);
extern template EpisodeResult simulate<pr2_arm_dof, Cut>(Cut, const RobotSetup&, const EpisodeObject&, const std::optional<EpisodeObject>&,
                                                         const EpisodeOptions&);
}  // namespace tooluse::episode

#include "tooluse/episode/episode-inl.hpp"

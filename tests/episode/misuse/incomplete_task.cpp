// Must not compile: a task type without a verdict is not an EpisodeTask, and simulate says so.
#include "tooluse/episode/simulate.hpp"
#include "tooluse/episode/tasks.hpp"

namespace ep = tooluse::episode;

struct NoVerdict : ep::Scrape {
  void verdict() = delete;  // hides Scrape's
};

int main() {
  const auto r = ep::simulate(NoVerdict{}, ep::kitchen_tool_object("spatula_flat"), ep::kitchen_container_object("bowl"));
  return r.success ? 0 : 1;
}

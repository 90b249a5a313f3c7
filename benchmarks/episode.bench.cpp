// Whole episodes on the bundled scenes, as `tooluse run --task T` runs them: perception of the
// scanned tool and container, the grasp, the skill under the constraint controller at 100 Hz and
// the Bullet simulation at 500 Hz with its material, then the verdict. Reported per episode:
// the wall time (the benchmark's time), the simulated seconds, the real-time factor, the time
// perception took and whether the episode succeeded (a benchmark of a failing episode would time
// the wrong thing, so a failure is reported as an error).
#include <benchmark/benchmark.h>

#include "tooluse/episode/episode.hpp"

namespace {
namespace ep = tooluse::episode;
using tooluse::Task;

void run_default_scene(benchmark::State& state, Task task) {
  const ep::DefaultScene scene = ep::default_scene(task);
  const ep::EpisodeObject tool = ep::kitchen_tool_object(scene.tool);
  std::optional<ep::EpisodeObject> container;
  if (task != Task::cut) container = ep::kitchen_container_object(scene.container);
  double simulated = 0, wall = 0, perception_ms = 0;
  int episodes = 0;
  for (auto _ : state) {
    const ep::EpisodeResult r = ep::run_episode(task, tool, container);
    if (!r.success) {
      state.SkipWithError(("the episode failed: " + r.reason).c_str());
      return;
    }
    simulated += r.sim_time_s, wall += r.wall_time_s, perception_ms += r.perception_ms;
    ++episodes;
  }
  state.counters["sim_s"] = simulated / episodes;
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["perception_ms"] = perception_ms / episodes;
}

void BM_Episode_Scrape(benchmark::State& state) { run_default_scene(state, Task::scrape); }
void BM_Episode_Scoop(benchmark::State& state) { run_default_scene(state, Task::scoop); }
void BM_Episode_Cut(benchmark::State& state) { run_default_scene(state, Task::cut); }

// Each episode takes seconds: one iteration per repetition, the median of three reported.
BENCHMARK(BM_Episode_Scrape)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true);
BENCHMARK(BM_Episode_Scoop)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true);
BENCHMARK(BM_Episode_Cut)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true);
}  // namespace

BENCHMARK_MAIN();

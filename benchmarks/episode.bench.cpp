// Whole episodes, as `tooluse run` runs them: perception of the scanned tool and container, the
// grasp, the kinematic rehearsal, the skill under the constraint controller at 100 Hz and the
// Bullet simulation at 500 Hz with its material, then the verdict. The bundled scene of every
// task and, when the assets folder exists, one YCB scene per task. Reported per episode: the
// wall time (the benchmark's time), the simulated seconds, the real-time factor, and the wall
// time of perception, of the rehearsal and of Bullet's steps; then the phase pictures and the
// goal-distance plot `tooluse run --out` draws (pictures_ms, outside the benchmark's time) and
// the real-time factor with them; Bullet's wall time per step (physics_ms_per_step), and the
// fraction of episodes that succeeded. An episode refused before its skill ran is reported as an
// error: a benchmark of it would time the wrong thing. A verdict is not: a scoop that lifts 2
// grains where 3 are asked ran the same episode as one that lifts 3.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>

#include "tooluse/episode/episode.hpp"
#include "tooluse/episode/picture.hpp"
#include "tooluse/episode/tasks.hpp"
#include "tooluse/geometry/mesh_io.hpp"

namespace {
namespace ep = tooluse::episode;
using tooluse::Task;

/// s per physics step of the task's material, as the episode steps it
double physics_dt(Task task) {
  switch (task) {
    case Task::scoop: return ep::Scoop{}.physics_dt();
    default: return tooluse::sim::WorldOptions{}.physics_dt;
  }
}

void run_scene(benchmark::State& state, Task task, const ep::EpisodeObject& tool, const std::optional<ep::EpisodeObject>& container) {
  double simulated = 0, wall = 0, perception_ms = 0, rehearsal_ms = 0, physics_ms = 0, pictures_ms = 0;
  int episodes = 0, succeeded = 0;
  const auto pictures_dir = std::filesystem::temp_directory_path() / "tooluse_bench_episode";
  for (auto _ : state) {
    const ep::EpisodeResult r = ep::run_episode(task, tool, container);
    if (r.phases.empty()) {
      state.SkipWithError(("the skill did not run: " + r.reason).c_str());
      return;
    }
    simulated += r.sim_time_s, wall += r.wall_time_s, perception_ms += r.perception_ms;
    rehearsal_ms += r.rehearsal_ms, physics_ms += r.physics_ms;
    ++episodes, succeeded += r.success ? 1 : 0;
    state.PauseTiming();
    const auto start = std::chrono::steady_clock::now();
    ep::save_phase_pictures(pictures_dir.string(), r, tool.mesh, container ? &container->mesh : nullptr);
    ep::save_error_plot((pictures_dir / "goal_distance.png").string(), r);
    pictures_ms += 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.ResumeTiming();
  }
  state.counters["sim_s"] = simulated / episodes;
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["perception_ms"] = perception_ms / episodes;
  state.counters["rehearsal_ms"] = rehearsal_ms / episodes;
  state.counters["physics_ms"] = physics_ms / episodes;
  state.counters["pictures_ms"] = pictures_ms / episodes;
  state.counters["real_time_factor_with_pictures"] = simulated / (wall + 1e-3 * pictures_ms);
  state.counters["physics_ms_per_step"] = physics_ms / (simulated / physics_dt(task));
  state.counters["succeeded"] = static_cast<double>(succeeded) / episodes;
}

void run_default_scene(benchmark::State& state, Task task) {
  const ep::DefaultScene scene = ep::default_scene(task);
  std::optional<ep::EpisodeObject> container;
  if (task != Task::cut) container = ep::kitchen_container_object(scene.container);
  run_scene(state, task, ep::kitchen_tool_object(scene.tool), container);
}

ep::EpisodeObject ycb(const std::string& folder) {
  const auto path = std::filesystem::path(TOOLUSE_ASSETS_DIR) / "objects" / "ycb" / folder / "google_16k" / "textured.obj";
  return {folder, tooluse::load_mesh(path), std::nullopt, std::nullopt};
}

// Each episode takes seconds: one iteration per repetition, the median of three reported.
template <class Benchmark>
void episode_settings(Benchmark* b) {
  b->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->ReportAggregatesOnly(true);
}
}  // namespace

int main(int argc, char** argv) {
  episode_settings(benchmark::RegisterBenchmark("BM_Episode_Scrape", run_default_scene, Task::scrape));
  episode_settings(benchmark::RegisterBenchmark("BM_Episode_Scoop", run_default_scene, Task::scoop));
  episode_settings(benchmark::RegisterBenchmark("BM_Episode_Cut", run_default_scene, Task::cut));
  if (std::filesystem::exists(std::filesystem::path(TOOLUSE_ASSETS_DIR) / "objects" / "ycb")) {
    episode_settings(benchmark::RegisterBenchmark("BM_Episode_YCB_Scrape_Spatula_Bowl", [](benchmark::State& s) {
      run_scene(s, Task::scrape, ycb("033_spatula"), ycb("024_bowl"));
    }));
    episode_settings(benchmark::RegisterBenchmark("BM_Episode_YCB_Scoop_Spoon_Bowl", [](benchmark::State& s) {
      run_scene(s, Task::scoop, ycb("031_spoon"), ycb("024_bowl"));
    }));
    // 600 live grains filling the pot to 85 % over a bed
    episode_settings(benchmark::RegisterBenchmark("BM_Episode_YCB_Scoop_Spoon_TwoHandledPot", [](benchmark::State& s) {
      run_scene(s, Task::scoop, ycb("031_spoon"), ep::kitchen_container_object("two_handled_pot"));
    }));
    episode_settings(benchmark::RegisterBenchmark("BM_Episode_YCB_Cut_Knife", [](benchmark::State& s) {
      run_scene(s, Task::cut, ycb("032_knife"), std::nullopt);
    }));
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

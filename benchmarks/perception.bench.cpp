// Perception: the whole tool query (preprocess + segment + fits + features) and the container
// query, on the bundled procedural objects (complete clouds and single-view scans) and on scans of
// the YCB meshes when the assets folder exists. One core, medians over repetitions:
//   bench_perception --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>

#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/mesh_io.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/perception/pipeline.hpp"

namespace p = tooluse::perception;
using tooluse::Points3;

namespace {

Points3 scan_of(const tooluse::TriangleMesh& mesh, const Eigen::Vector3d& direction, double distance) {
  const Eigen::Vector3d centre = 0.5 * (mesh.vertices.rowwise().maxCoeff() + mesh.vertices.rowwise().minCoeff());
  return tooluse::scan_mesh(mesh, tooluse::look_at(centre + distance * direction.normalized(), centre), tooluse::DepthCamera{}, 1).points;
}

/// Times `perceive()` on one cloud; a cloud the pipeline refuses is reported, not a crash.
template <class Perceive>
void query(benchmark::State& state, const Points3& cloud, Perceive perceive) {
  try {
    for (auto _ : state) {
      auto r = perceive(cloud);
      benchmark::DoNotOptimize(r.time_ms);
      state.counters["voxels"] = static_cast<double>(r.cloud.points.cols());
    }
  } catch (const tooluse::Error& e) {
    state.SkipWithError(e.what());
    return;
  }
  state.counters["points"] = static_cast<double>(cloud.cols());
}

void tool_query(benchmark::State& state, const Points3& cloud, tooluse::Task task) {
  query(state, cloud, [task](const Points3& c) { return p::perceive_tool(c, task); });
}

void container_query(benchmark::State& state, const Points3& cloud) {
  query(state, cloud, [](const Points3& c) { return p::perceive_container(c); });
}

tooluse::Task task_of(const tooluse::ToolTruth& t) { return t.cut ? tooluse::Task::cut : t.scoop ? tooluse::Task::scoop : tooluse::Task::scrape; }

void register_all() {
  const Eigen::Vector3d tool_view(0.3, -0.4, 1.0), container_view(-0.64, 0.0, 0.77);
  for (const auto& name : tooluse::kitchen_tool_names()) {
    const auto tool = tooluse::kitchen_tool(name);
    const tooluse::TriangleMesh mesh = tool.object.mesh();
    const tooluse::Task task = task_of(tool.truth);
    benchmark::RegisterBenchmark(("BM_ToolQuery/complete/" + name).c_str(), tool_query, tooluse::sample_surface(mesh, 6000, 1), task)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_ToolQuery/scan/" + name).c_str(), tool_query, scan_of(mesh, tool_view, 0.5), task)
        ->Unit(benchmark::kMillisecond);
  }
  for (const auto& name : tooluse::kitchen_container_names()) {
    const tooluse::TriangleMesh mesh = tooluse::kitchen_container(name).object.mesh();
    benchmark::RegisterBenchmark(("BM_ContainerQuery/complete/" + name).c_str(), container_query, tooluse::sample_surface(mesh, 8000, 1))
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_ContainerQuery/scan/" + name).c_str(), container_query, scan_of(mesh, container_view, 0.7))
        ->Unit(benchmark::kMillisecond);
  }
  const std::filesystem::path ycb = std::filesystem::path(TOOLUSE_ASSETS_DIR) / "objects" / "ycb";
  if (!std::filesystem::exists(ycb)) return;
  const std::vector<std::pair<std::string, tooluse::Task>> tools = {
      {"033_spatula", tooluse::Task::scrape}, {"032_knife", tooluse::Task::cut}, {"031_spoon", tooluse::Task::scoop}, {"030_fork", tooluse::Task::scrape}};
  for (const auto& [name, task] : tools) {
    const auto file = ycb / name / "google_16k" / "textured.obj";
    if (!std::filesystem::exists(file)) continue;
    benchmark::RegisterBenchmark(("BM_ToolQuery/ycb_scan/" + name).c_str(), tool_query, scan_of(tooluse::load_mesh(file), tool_view, 0.5), task)
        ->Unit(benchmark::kMillisecond);
  }
  for (const std::string name : {"024_bowl", "025_mug", "029_plate", "019_pitcher_base"}) {
    const auto file = ycb / name / "google_16k" / "textured.obj";
    if (!std::filesystem::exists(file)) continue;
    benchmark::RegisterBenchmark(("BM_ContainerQuery/ycb_scan/" + name).c_str(), container_query, scan_of(tooluse::load_mesh(file), container_view, 0.7))
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

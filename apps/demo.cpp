// The tooluse demo on bundled defaults. It runs the most complete pipeline the library has so
// far, says what it ran, and writes its results and pictures to --out.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/io/features_json.hpp"
#include "tooluse/io/features_picture.hpp"
#include "tooluse/io/fit_json.hpp"
#include "tooluse/episode/scan.hpp"
#include "tooluse/perception/pipeline.hpp"
#include "tooluse/io/picture.hpp"
#include "tooluse/superquadric/fit.hpp"
#include "tooluse/superquadric/sampling.hpp"
#include "tooluse/superquadric/synthetic.hpp"

namespace sq = tooluse::superquadric;
namespace p = tooluse::perception;

namespace {

/// Every bundled tool and container, scanned as an episode scans it, perceived, compared with the truth.
nlohmann::json perception_stage(const std::string& out_dir) {
  nlohmann::json results = nlohmann::json::array();
  std::printf("\nPerception on the bundled kitchen, scanned as in an episode: a tool on a turntable, a container from the head (errors against the truth, mm):\n");
  std::printf("%-16s %-7s %-8s %7s %7s %7s %8s\n", "tool", "task", "usable", "grasp", "tip", "heel", "ms");
  for (const auto& name : tooluse::kitchen_tool_names()) {
    const auto tool = tooluse::kitchen_tool(name);
    const tooluse::Task task = tool.truth.cut ? tooluse::Task::cut : tool.truth.scoop ? tooluse::Task::scoop : tooluse::Task::scrape;
    const auto r = p::perceive_tool(tooluse::ScanPlan{}.scan_tool(tool.object.mesh(), 0), task);
    const auto& f = r.features;
    const double grasp = 1000 * (f.grasp_point.value - tool.truth.grasp_point).norm(), tip = 1000 * (f.tip.value - tool.truth.tip).norm(),
                 heel = 1000 * (f.heel.value - tool.truth.heel).norm();
    std::printf("%-16s %-7s %-8s %7.1f %7.1f %7.1f %8.1f\n", name.c_str(), std::string(tooluse::to_string(task)).c_str(),
                f.usable ? "yes" : "no", grasp, tip, heel, r.time_ms);
    p::draw_tool_features(out_dir + "/tool_" + name + ".png", r.model, f);
    results.push_back({{"tool", name}, {"features", p::to_json(r.model, f)}, {"grasp_error_mm", grasp}, {"tip_error_mm", tip},
                       {"heel_error_mm", heel}, {"time_ms", r.time_ms}});
  }
  std::printf("\n%-16s %7s %7s %9s %8s\n", "container", "rim", "radius", "depth", "ms");
  for (const auto& name : tooluse::kitchen_container_names()) {
    const auto c = tooluse::kitchen_container(name);
    const auto r = p::perceive_container(tooluse::episode::head_scan(c.object.mesh()));
    const double rim = 1000 * (r.model.rim.centre - c.truth.rim_centre).norm(), radius = 1000 * std::abs(r.model.rim.radius() - c.truth.rim_radius);
    const double depth = 100 * std::abs(r.model.depth - c.truth.depth) / c.truth.depth;
    std::printf("%-16s %7.1f %7.1f %7.1f %% %8.1f%s\n", name.c_str(), rim, radius, depth, r.time_ms,
                r.model.depth_confidence < 0.2 ? "  (bottom hidden: depth is a lower bound)" : "");
    p::draw_container_features(out_dir + "/container_" + name + ".png", r.model, Eigen::Vector3d(0.5, 0.0, c.truth.depth));
    results.push_back({{"container", name}, {"features", p::to_json(r.model)}, {"rim_centre_error_mm", rim}, {"time_ms", r.time_ms}});
  }
  return results;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tooluse demo"};
  std::string out_dir = "tooluse-demo";
  int cases = 20;
  app.add_option("--out", out_dir, "folder for results and pictures")->capture_default_str();
  app.add_option("--cases", cases, "shapes per condition")->check(CLI::Range(1, 1000))->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    std::filesystem::create_directories(out_dir);
    out_dir = std::filesystem::absolute(out_dir).lexically_normal().string();
    std::printf("tooluse demo: superquadric recovery under the EMS protocol (%d random shapes per\n"
                "condition, fixed seeds) and perception of every bundled tool and container.\n\n", cases);
    std::printf("%-24s %8s %10s %12s\n", "condition", "success", "median ms", "mean error");
    nlohmann::json results = nlohmann::json::array();
    for (const auto condition : {sq::RecoveryCondition::complete, sq::RecoveryCondition::partial,
                                 sq::RecoveryCondition::partial_noise, sq::RecoveryCondition::partial_noise_outliers,
                                 sq::RecoveryCondition::complete_outliers}) {
      std::vector<double> times;
      double error_sum = 0.0;
      int successes = 0;
      for (int k = 0; k < cases; ++k) {
        const sq::RecoveryCase c = sq::make_recovery_case(condition, 1000 + static_cast<std::uint64_t>(k));
        const sq::FitResult fit = sq::fit(c.cloud);
        const double error = sq::recovery_error(c.truth, fit.model);
        successes += error < 0.05;
        error_sum += error;
        times.push_back(fit.time_ms);
        results.push_back({{"condition", std::string(sq::to_string(condition))},
                           {"seed", 1000 + k},
                           {"error", error},
                           {"success", error < 0.05},
                           {"time_ms", fit.time_ms},
                           {"truth", c.truth},
                           {"fit", fit.model}});
        if (k == 0) {  // one picture per condition: the cloud and the fitted surface
          const Eigen::Vector3d low = c.truth.world_T_shape.translation() - Eigen::Vector3d::Constant(3.0);
          const Eigen::Vector3d high = c.truth.world_T_shape.translation() + Eigen::Vector3d::Constant(3.0);
          tooluse::Picture picture(640, 640, Eigen::Vector3d(-1, -0.6, -0.5), Eigen::Vector3d::UnitZ(), low, high);
          sq::visit(fit.model, [&](const auto& posed) { picture.draw_mesh(sq::triangle_mesh(posed), {240, 150, 60}); });
          picture.draw_points(c.cloud, {30, 80, 200}, 2);
          std::string name = std::string(sq::to_string(condition));
          std::replace(name.begin(), name.end(), '+', '_');
          picture.save_png(out_dir + "/fit_" + name + ".png");
        }
      }
      std::sort(times.begin(), times.end());
      std::printf("%-24s %5d/%-3d %10.2f %12.4f\n", std::string(sq::to_string(condition)).c_str(), successes, cases,
                  times[times.size() / 2], error_sum / cases);
    }
    const nlohmann::json perception = perception_stage(out_dir);
    std::ofstream(out_dir + "/results.json") << nlohmann::json{{"fits", results}, {"perception", perception}}.dump(1) << '\n';
    std::printf("\nresults:  %s/results.json\npictures: %s/fit_*.png (blue: cloud, orange: fitted surface)\n"
                "          %s/tool_*.png, container_*.png (parts and fitted shapes; grasp blue, tip red, heel orange,\n"
                "          action centre green, blade magenta; rim red, aperture green, bottom orange)\n",
                out_dir.c_str(), out_dir.c_str(), out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

// The tooluse demo on bundled defaults. It runs the most complete pipeline the library has so
// far, says what it ran, and writes its results and pictures to --out.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tooluse/io/fit_json.hpp"
#include "tooluse/io/picture.hpp"
#include "tooluse/superquadric/fit.hpp"
#include "tooluse/superquadric/sampling.hpp"
#include "tooluse/superquadric/synthetic.hpp"

namespace sq = tooluse::superquadric;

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
    std::printf("tooluse demo: the scrape / scoop / cut skills are not part of this build yet.\n"
                "Running the pipeline stage that is: superquadric recovery under the EMS protocol\n"
                "(%d random shapes per condition, fixed seeds).\n\n", cases);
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
                           {"truth", sq::to_json(c.truth)},
                           {"fit", sq::to_json(fit.model)}});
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
    std::ofstream(out_dir + "/results.json") << results.dump(1) << '\n';
    std::printf("\nresults:  %s/results.json\npictures: %s/fit_*.png (blue: cloud, orange: fitted surface)\n",
                out_dir.c_str(), out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

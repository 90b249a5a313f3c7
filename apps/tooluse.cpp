// The tooluse command-line program.
//   tooluse fit CLOUD [--model auto|superellipsoid|superparaboloid|tapered|bent|closed] [--json]
//                     [--surface OUT.ply] [--seed N]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <map>

#include "tooluse/io/fit_json.hpp"
#include "tooluse/perception/cloud_io.hpp"
#include "tooluse/superquadric/fit.hpp"
#include "tooluse/superquadric/sampling.hpp"

namespace sq = tooluse::superquadric;

namespace {

int run_fit(const std::string& cloud_path, const std::string& model, bool json, const std::string& surface,
            std::uint64_t seed) {
  static const std::map<std::string, sq::ModelChoice> choices = {
      {"auto", sq::ModelChoice::automatic},
      {"superellipsoid", sq::ModelChoice::superellipsoid},
      {"superparaboloid", sq::ModelChoice::superparaboloid},
      {"tapered", sq::ModelChoice::tapered_superellipsoid},
      {"bent", sq::ModelChoice::bent_superellipsoid},
      {"closed", sq::ModelChoice::closed_automatic}};
  const tooluse::Points3 cloud = tooluse::load_point_cloud(cloud_path);
  sq::FitOptions options;
  options.model = choices.at(model);
  options.seed = seed;
  const sq::FitResult result = sq::fit(cloud, options);
  if (!surface.empty()) {
    sq::visit(result.model, [&](const auto& posed) { tooluse::write_ply(surface, sq::triangle_mesh(posed, 48, 96)); });
  }
  if (json) {
    nlohmann::json out = sq::to_json(result.model);
    out["rms_radial"] = result.residuals.rms_radial;
    out["inlier_ratio"] = result.residuals.inlier_ratio;
    out["iterations"] = result.iterations;
    out["time_ms"] = result.time_ms;
    out["points"] = cloud.cols();
    out["status"] = result.status == sq::FitStatus::converged ? "converged" : "iteration_limit";
    std::cout << out.dump(2) << '\n';
  } else {
    const auto& m = result.model;
    std::printf("%s fitted to %ld points in %.2f ms (%d iterations)\n", std::string(sq::to_string(m.kind)).c_str(),
                static_cast<long>(cloud.cols()), result.time_ms, result.iterations);
    std::printf("  scale      %.6f %.6f %.6f m\n  exponents  e1 %.4f  e2 %.4f\n", m.scale.x(), m.scale.y(),
                m.scale.z(), m.e1, m.e2);
    if (m.kind == sq::ModelKind::tapered_superellipsoid) std::printf("  taper      %.4f %.4f\n", m.taper_x, m.taper_y);
    if (m.kind == sq::ModelKind::bent_superellipsoid)
      std::printf("  bend       %.4f 1/m at %.4f rad\n", m.bend_curvature, m.bend_angle);
    const Eigen::Vector3d t = m.world_T_shape.translation();
    std::printf("  centre     %.6f %.6f %.6f m\n  rms radial %.6f m over %.1f %% inliers\n", t.x(), t.y(), t.z(),
                result.residuals.rms_radial, 100.0 * result.residuals.inlier_ratio);
    if (!surface.empty()) std::printf("  surface    %s\n", surface.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tooluse: superquadric fitting and tool-use skills for unseen tools"};
  app.require_subcommand(1);

  auto* fit = app.add_subcommand("fit", "fit a superquadric to a point cloud (PLY, PCD or XYZ text, metres)");
  std::string cloud_path, model = "superellipsoid", surface;
  bool json = false;
  std::uint64_t seed = 0;
  fit->add_option("CLOUD", cloud_path, "point cloud file")->required();
  fit->add_option("--model", model, "model family")
      ->check(CLI::IsMember({"auto", "superellipsoid", "superparaboloid", "tapered", "bent", "closed"}))
      ->capture_default_str();
  fit->add_flag("--json", json, "print the result as JSON");
  fit->add_option("--surface", surface, "write the fitted surface as a PLY mesh");
  fit->add_option("--seed", seed, "seed of the deterministic subsampling")->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  try {
    if (fit->parsed()) return run_fit(cloud_path, model, json, surface, seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

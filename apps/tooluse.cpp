// The tooluse command-line program.
//   tooluse fit CLOUD [--model auto|superellipsoid|superparaboloid|tapered|bent|closed] [--outliers uniform|clutter] [--json]
//                     [--surface OUT.ply] [--seed N]
//   tooluse features tool CLOUD --task scrape|scoop|cut [--json] [--picture FILE.png]
//   tooluse features container CLOUD [--query X Y Z] [--json] [--picture FILE.png]
//   tooluse run --task scrape|scoop|cut [--tool MESH|NAME] [--container MESH|NAME]
//               [--tool-cloud CLOUD] [--container-cloud CLOUD] [--seed N] [--json] [--out DIR]
//               [--no-pictures] [--replay TRAJECTORY.csv] [--set NAME=VALUE]...
//   tooluse trials --task T --tools LIST --containers LIST [--seeds K] [--shard I/N] --out F.jsonl [--resume]
//                  [--set NAME=VALUE]...
//   tooluse settings [--task T] [--markdown]
//   tooluse report F.jsonl... [--picture HEAT.png] [--reasons]
//   tooluse eval-perception [--containers LIST] [--tools LIST] [--seeds K] [--jobs J] [--out F.jsonl]
//   tooluse corpus [--tools LIST] [--containers LIST] --out DIR
// CLOUD is a PLY, PCD or XYZ file in metres, kitchen:NAME for a bundled procedural object or
// gen:KIND:INDEX for a generated one
// (scanned by the simulated depth camera, or sampled whole with --complete).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>

#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/scanner.hpp"
#include "tooluse/geometry/mesh_io.hpp"
#include "commands.hpp"
#include "tooluse_build_commit.hpp"
#include "tooluse/episode/scan.hpp"
#include "tooluse/io/features_json.hpp"
#include "tooluse/io/features_picture.hpp"
#include "tooluse/io/fit_json.hpp"
#include "tooluse/perception/cloud_io.hpp"
#include "tooluse/perception/pipeline.hpp"
#include "tooluse/superquadric/fit.hpp"
#include "tooluse/superquadric/sampling.hpp"

namespace sq = tooluse::superquadric;

namespace {

/// A whole number from `lo` to `hi` as typed (digits only: no sign, no exponent, no wrap-around),
/// checked before CLI11 converts it; the message names the range and the text.
CLI::Validator whole_number(std::uint64_t lo, std::uint64_t hi) {
  const std::string range = "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || text[0] == '+' || ec != std::errc() || end != text.data() + text.size() || value < lo || value > hi)
          return "takes " + range + ", got '" + text + "'";
        return {};
      },
      range);
}

int run_fit(const std::string& cloud_path, const std::string& model, const std::string& outliers, bool json,
            const std::string& surface, std::uint64_t seed) {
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
  if (outliers == "clutter") options = sq::clutter_outliers(options);
  options.seed = seed;
  const sq::FitResult result = sq::fit(cloud, options);
  if (!surface.empty()) {
    sq::visit(result.model, [&](const auto& posed) { tooluse::write_ply(surface, sq::triangle_mesh(posed, 48, 96)); });
  }
  if (json) {
    nlohmann::json out = result;
    out["points"] = cloud.cols();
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

/// A file, kitchen:NAME or a generated gen:KIND:INDEX: the object scanned as an episode scans it
/// (a tool on a turntable, a container from the robot's head on the table), or sampled whole.
tooluse::Points3 read_cloud(const std::string& source, bool tool, bool complete) {
  const std::string prefix = "kitchen:";
  const bool bundled = source.rfind(prefix, 0) == 0, generated = source.rfind("gen:", 0) == 0;
  if (!bundled && !generated) return tooluse::load_point_cloud(source);
  const std::string name = bundled ? source.substr(prefix.size()) : source;
  const tooluse::episode::EpisodeObject object = tool ? tooluse::episode::kitchen_tool_object(name) : tooluse::episode::kitchen_container_object(name);
  if (complete) return tooluse::sample_surface(object.seen_mesh(), 6000, 1);
  return tool ? tooluse::ScanPlan{}.scan_tool(object.seen_mesh(), 0) : tooluse::episode::head_scan(object);
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

template <class Perception>
void print_json(nlohmann::json out, const Perception& r) {
  out["points"] = r.cloud.input_points;
  out["time_ms"] = r.time_ms;
  out["warnings"] = r.warnings;
  std::cout << out.dump(2) << '\n';
}

void print_point(const char* name, const tooluse::perception::Feature<Eigen::Vector3d>& f) {
  std::printf("  %-15s %9.5f %9.5f %9.5f   (confidence %.2f, part %d)\n", name, f.value.x(), f.value.y(), f.value.z(), f.confidence, f.part);
}

int run_tool_features(const std::string& source, const std::string& task_name, bool json, const std::string& picture, bool complete) {
  namespace p = tooluse::perception;
  const tooluse::Task task = tooluse::parse_task(task_name);
  const p::ToolPerception r = p::perceive_tool(read_cloud(source, true, complete), task);
  print_warnings(r.warnings);
  if (!picture.empty()) p::draw_tool_features(picture, r.model, r.features);
  if (json) {
    print_json(p::to_json(r.model, r.features), r);
    return 0;
  }
  const auto& f = r.features;
  std::printf("tool: %zu parts (%s), %s with part %d held by part %d: %s (score %.2f), %.1f ms\n", r.model.parts.size(),
              r.segmentation.method.c_str(), task_name.c_str(), f.action_part, f.handle_part, f.usable ? "usable" : "not usable",
              f.task_score, r.time_ms);
  if (!f.usable) std::printf("  %s\n", f.reason.c_str());
  print_point("grasp_point", f.grasp_point);
  print_point("tip", f.tip);
  print_point("heel", f.heel);
  print_point("action_centre", f.action_centre);
  print_point("major_axis", f.major_axis);
  if (task == tooluse::Task::cut) {
    print_point("blade_point", f.blade_point);
    print_point("blade_direction", f.blade_direction);
  }
  const Eigen::Vector3d up = f.tool_T_task.value.linear().col(2);
  std::printf("  %-15s %9.5f %9.5f %9.5f   (the task frame's up axis)\n", "task_up", up.x(), up.y(), up.z());
  if (!picture.empty()) std::printf("  picture         %s\n", picture.c_str());
  return 0;
}

int run_container_features(const std::string& source, const std::vector<double>& query, bool json, const std::string& picture,
                           bool complete) {
  namespace p = tooluse::perception;
  const p::ContainerPerception r = p::perceive_container(read_cloud(source, false, complete));
  print_warnings(r.warnings);
  std::optional<Eigen::Vector3d> q;
  if (query.size() == 3) q = Eigen::Vector3d(query[0], query[1], query[2]);
  if (!picture.empty()) p::draw_container_features(picture, r.model, q);
  if (json) {
    print_json(p::to_json(r.model, q), r);
    return 0;
  }
  const auto& m = r.model;
  const Eigen::Vector3d a = m.rim.normal, c = m.rim.centre;
  std::printf("container: rim %s of radius %.4f m (rms %.4f m, %.0f %% seen), depth %.4f m, %.1f ms\n",
              m.rim.circle ? "circle" : "superellipse", m.rim.radius(), m.rim.rms, 100 * m.rim.coverage, m.depth, r.time_ms);
  std::printf("  opening_axis    %9.5f %9.5f %9.5f\n  rim_centre      %9.5f %9.5f %9.5f\n", a.x(), a.y(), a.z(), c.x(), c.y(), c.z());
  if (q) {
    const Eigen::Vector3d e = p::edge_point(m, *q);
    std::printf("  edge_point      %9.5f %9.5f %9.5f\n", e.x(), e.y(), e.z());
  }
  if (!picture.empty()) std::printf("  picture         %s\n", picture.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tooluse: superquadric fitting and tool-use skills for unseen tools"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("tooluse ") + TOOLUSE_VERSION + " (" + TOOLUSE_BUILD_COMMIT + ")");

  auto* fit = app.add_subcommand("fit", "fit a superquadric to a point cloud (PLY, PCD or XYZ text, metres)");
  std::string cloud_path, model = "superellipsoid", surface;
  bool json = false;
  std::uint64_t seed = 0;
  fit->add_option("CLOUD", cloud_path, "point cloud file")->required();
  fit->add_option("--model", model, "model family")
      ->check(CLI::IsMember({"auto", "superellipsoid", "superparaboloid", "tapered", "bent", "closed"}))
      ->capture_default_str();
  std::string outliers = "uniform";
  fit->add_option("--outliers", outliers,
                  "uniform: stray points anywhere in the cloud's box (EMS's model); clutter: near the object, in a share estimated from the cloud (perception's)")
      ->check(CLI::IsMember({"uniform", "clutter"}))
      ->capture_default_str();
  fit->add_flag("--json", json, "print the result as JSON");
  fit->add_option("--surface", surface, "write the fitted surface as a PLY mesh");
  fit->add_option("--seed", seed, "seed of the deterministic subsampling")->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()))->capture_default_str();

  auto* run = app.add_subcommand("run", "run a skill on the simulated PR2 (without --tool/--container: the task's bundled scene)");
  RunArguments ra;
  run->add_option("--task", ra.task, "the skill")->check(CLI::IsMember({"scrape", "scoop", "cut"}))->capture_default_str();
  run->add_option("--tool", ra.tool, "tool mesh (STL, OBJ, PLY, DAE; metres) or a bundled tool's name");
  run->add_option("--container", ra.container, "container mesh or a bundled container's name");
  run->add_option("--tool-cloud", ra.tool_cloud, "the tool's point cloud, in the mesh's frame (default: scanned)");
  run->add_option("--container-cloud", ra.container_cloud, "the container's point cloud, in the mesh's frame (default: scanned)");
  run->add_option("--seed", ra.seed, "seed of the scanner's noise")->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()))->capture_default_str();
  run->add_flag("--json", ra.json, "print the result as JSON");
  run->add_option("--out", ra.out_dir, "write result.json, trajectory.csv and the pictures here");
  run->add_flag("!--no-pictures", ra.pictures, "with --out: no scene pictures and no goal-distance plot");
  run->add_option("--replay", ra.replay, "play this trajectory CSV (as written by --out) instead of the skill");
  run->add_option("--set", ra.settings, "NAME=VALUE: change one of the episode's options (tooluse settings lists them)");

  auto* trials = app.add_subcommand("trials", "run a sweep of episodes: every tool with every container and seed, one JSON line each");
  TrialsArguments ta;
  trials->add_option("--task", ta.task, "the skill")->check(CLI::IsMember({"scrape", "scoop", "cut"}))->required();
  trials->add_option("--tools", ta.tools, "comma-separated mesh files, folders of them, bundled names, or 'kitchen'")->required();
  trials->add_option("--containers", ta.containers, "the same for containers (default: kitchen; cut needs none)");
  trials->add_option("--seeds", ta.seeds, "seeds 0..K-1 per pair")->check(whole_number(1, 1000000))->capture_default_str();
  trials->add_option("--shard", ta.shard, "I/N: run only trials I, I+N, I+2N, ... (0 <= I < N), for parallel jobs");
  trials->add_option("--out", ta.out, "results file, one JSON line per trial (default: standard output)");
  trials->add_option("--set", ta.settings, "NAME=VALUE: change one of every episode's options (tooluse settings lists them)");
  trials->add_flag("--resume", ta.resume, "keep the trials already in --out (a sweep cut short) and run only the others");

  auto* eval = app.add_subcommand("eval-perception", "scan objects of known truth as an episode does (containers from the head, tools from around); the error distribution");
  PerceptionEvalArguments ea;
  eval->add_option("--containers", ea.containers, "bundled names or generated ones (gen:KIND:A-B, gen:all:A-B); gen:all:0-33 when neither list is given");
  eval->add_option("--tools", ea.tools, "bundled tool names or generated ones: segmentation, grasp, tip and fitness for every task against the truth");
  eval->add_option("--seeds", ea.seeds, "scan seeds 0..K-1 per object")->check(whole_number(1, 1000000))->capture_default_str();
  eval->add_option("--out", ea.out, "also write one JSON line per scan here");
  eval->add_option("--jobs", ea.jobs, "scans at once")->check(whole_number(1, 1024))->capture_default_str();
  eval->add_option("--set", ea.settings, "NAME=VALUE: change one of the episode's options (tooluse settings lists them)");

  auto* corpus = app.add_subcommand("corpus", "write generated objects as meshes (clean and as scanned) with their truth");
  CorpusArguments ca;
  corpus->add_option("--tools", ca.tools, "generated tools: gen:KIND:INDEX, gen:KIND:A-B, gen:all:A-B");
  corpus->add_option("--containers", ca.containers, "generated containers, the same way");
  corpus->add_option("--out", ca.out, "the folder to write into")->required();

  auto* settings = app.add_subcommand("settings", "the options --set can change: name, default value, unit, range, meaning");
  std::string settings_task;
  bool settings_markdown = false;
  settings->add_flag("--markdown", settings_markdown, "a Markdown table (docs/settings.md is made with it)");
  settings->add_option("--task", settings_task, "only this skill's options and the shared ones")
      ->check(CLI::IsMember({"scrape", "scoop", "cut"}));

  auto* report = app.add_subcommand("report", "success tables (Markdown) and heat maps (PNG) from trial results");
  ReportArguments rep;
  report->add_option("RESULTS", rep.inputs, "JSON-lines files written by tooluse trials")->required()->check(CLI::ExistingFile);
  report->add_option("--picture", rep.picture, "heat map file (default: the first input's name with .png)");
  report->add_flag("--reasons", rep.reasons, "also list every trial that did not succeed, with its reason");

  auto* features = app.add_subcommand("features", "perceive a tool's or a container's features from its cloud");
  features->require_subcommand(1);
  auto* tool = features->add_subcommand("tool", "grasp, tip, heel, action centre, blade and orientation for a task");
  std::string task = "scrape", picture;
  bool complete = false;
  tool->add_option("CLOUD", cloud_path, "point cloud file (metres), kitchen:NAME or gen:KIND:INDEX")->required();
  tool->add_option("--task", task, "the task")->check(CLI::IsMember({"scrape", "scoop", "cut"}))->capture_default_str();
  tool->add_flag("--json", json, "print the features as JSON");
  tool->add_option("--picture", picture, "draw the cloud, the parts and the features (PNG)");
  tool->add_flag("--complete", complete, "a bundled or generated object sampled whole instead of scanned");
  auto* container = features->add_subcommand("container", "opening axis, rim, aperture centre, depth, edge point");
  std::vector<double> query;
  container->add_option("CLOUD", cloud_path, "point cloud file (metres), kitchen:NAME or gen:KIND:INDEX")->required();
  container->add_option("--query", query, "X Y Z: also give the rim point nearest this point")
      ->expected(3)
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double value = 0;
            const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
            return ec == std::errc() && end == text.data() + text.size() && std::isfinite(value) ? "" : "takes finite numbers, got '" + text + "'";
          },
          "X Y Z"));
  container->add_flag("--json", json, "print the features as JSON");
  container->add_option("--picture", picture, "draw the cloud and the features (PNG)");
  container->add_flag("--complete", complete, "a bundled or generated object sampled whole instead of scanned");

  CLI11_PARSE(app, argc, argv);
  try {
    if (run->parsed()) return run_episode_command(ra);
    if (trials->parsed()) return run_trials_command(ta);
    if (eval->parsed()) return run_perception_eval_command(ea);
    if (corpus->parsed()) return run_corpus_command(ca);
    if (report->parsed()) return run_report_command(rep);
    if (settings->parsed()) return run_settings_command(settings_task, settings_markdown);
    if (fit->parsed()) return run_fit(cloud_path, model, outliers, json, surface, seed);
    if (tool->parsed()) return run_tool_features(cloud_path, task, json, picture, complete);
    if (container->parsed()) return run_container_features(cloud_path, query, json, picture, complete);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

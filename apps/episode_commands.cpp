// tooluse run / trials / report: episodes on the simulated PR2, sweeps of them, and their tables.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include "commands.hpp"
#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/mesh_io.hpp"
#include "tooluse/episode/episode.hpp"
#include "tooluse/episode/json.hpp"
#include "tooluse/episode/picture.hpp"
#include "tooluse/io/plot.hpp"
#include "tooluse/perception/cloud_io.hpp"
#include "tooluse/episode/settings.hpp"

namespace ep = tooluse::episode;
namespace fs = std::filesystem;

namespace {

bool is_mesh_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".stl" || ext == ".obj" || ext == ".ply" || ext == ".dae";
}

/// A readable name for a mesh file: its stem, or for scans stored as .../033_spatula/google_16k/
/// textured.obj (YCB's layout) the object's folder.
std::string object_name(const fs::path& path) {
  static const std::set<std::string> generic_stems{"textured", "nontextured", "model", "mesh", "textured_vhacd"};
  static const std::set<std::string> generic_folders{"google_16k", "google_64k", "google_512k", "tsdf", "poisson", "meshes", "mesh"};
  if (!generic_stems.count(path.stem().string())) return path.stem().string();
  for (fs::path p = path.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path())
    if (!generic_folders.count(p.filename().string())) return p.filename().string();
  return path.stem().string();
}

std::string bundled_names(bool tool) {
  std::string s;
  for (const auto& n : tool ? tooluse::kitchen_tool_names() : tooluse::kitchen_container_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// A bundled procedural object by name, or a mesh file (STL, OBJ, PLY, DAE; metres).
ep::EpisodeObject episode_object(const std::string& source, bool tool, const std::string& cloud) {
  ep::EpisodeObject o;
  const std::vector<std::string> names = tool ? tooluse::kitchen_tool_names() : tooluse::kitchen_container_names();
  if (std::find(names.begin(), names.end(), source) != names.end()) {
    o = tool ? ep::kitchen_tool_object(source) : ep::kitchen_container_object(source);
  } else {
    if (!fs::exists(source))
      throw tooluse::Error(std::string(tool ? "tool" : "container") + " '" + source + "' is neither a file nor a bundled " +
                           (tool ? "tool" : "container") + " (" + bundled_names(tool) + ")");
    o.name = object_name(source);
    o.mesh = tooluse::load_mesh(source);
  }
  if (!cloud.empty()) o.cloud = tooluse::load_point_cloud(cloud);
  return o;
}

/// "a,b,c": each item a mesh file, a folder of mesh files (sorted), a bundled name, or `kitchen`
/// for every bundled object of the kind.
std::vector<std::string> expand_sources(const std::string& list, bool tool) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) continue;
    if (item == "kitchen") {
      const auto names = tool ? tooluse::kitchen_tool_names() : tooluse::kitchen_container_names();
      out.insert(out.end(), names.begin(), names.end());
    } else if (fs::is_directory(item)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(item))
        if (e.is_regular_file() && is_mesh_file(e.path())) files.push_back(e.path().string());
      if (files.empty()) throw tooluse::Error("folder '" + item + "' holds no mesh files (STL, OBJ, PLY, DAE)");
      std::sort(files.begin(), files.end());
      out.insert(out.end(), files.begin(), files.end());
    } else {
      out.push_back(item);
    }
  }
  if (out.empty()) throw tooluse::Error(std::string("no ") + (tool ? "tools" : "containers") + " given");
  return out;
}

void progress(int done, int total, const std::string& last) {
  if (!isatty(fileno(stderr))) return;
  const int width = 30, filled = total > 0 ? width * done / total : width;
  std::fprintf(stderr, "\r[%s%s] %d/%d %-40.40s", std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total, last.c_str());
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

/// The options with the command line's settings applied, and those settings as JSON (recorded
/// with every result, so that a results file says what it was made with).
std::pair<ep::EpisodeOptions, nlohmann::json> episode_options(const std::vector<std::string>& settings) {
  ep::EpisodeOptions options;
  nlohmann::json applied = nlohmann::json::object();
  for (const auto& s : settings) {
    ep::set_episode_option(options, s);
    const std::string name = s.substr(0, s.find('='));
    for (const auto& known : ep::episode_settings())
      if (known.name == name) applied[name] = known.get(options);
  }
  return {options, applied};
}

}  // namespace

int run_settings_command(const std::string& task, bool markdown) {
  const ep::EpisodeOptions defaults;
  auto range = [](const ep::EpisodeSetting& s) {
    char text[64];
    std::snprintf(text, sizeof text, "%g to %g", s.min_value, s.max_value);
    return std::string(s.min_value == -HUGE_VAL && s.max_value == HUGE_VAL ? "any" : text);
  };
  if (markdown) std::printf("| name | default | unit | range | meaning |\n|---|---|---|---|---|\n");
  else std::printf("%-40s %12s  %-10s %-16s %s\n", "name", "default", "unit", "range", "meaning");
  for (const auto& s : ep::episode_settings()) {
    const std::string group = s.name.substr(0, s.name.find('.'));
    const bool shared = group == "episode" || group == "perception";
    const bool of_task = group == task || (task == "scoop" && group == "grains") || (task == "cut" && group == "block");
    if (!task.empty() && !shared && !of_task) continue;
    if (markdown)
      std::printf("| `%s` | %g | %s | %s | %s |\n", s.name.c_str(), s.get(defaults), s.unit.c_str(), range(s).c_str(), s.description.c_str());
    else
      std::printf("%-40s %12g  %-10s %-16s %s\n", s.name.c_str(), s.get(defaults), s.unit.c_str(), range(s).c_str(), s.description.c_str());
  }
  return 0;
}

int run_episode_command(const RunArguments& a) {
  const tooluse::Task task = tooluse::parse_task(a.task);
  const auto scene = ep::default_scene(task);
  const std::string tool = a.tool.empty() ? scene.tool : a.tool;
  const std::string container = a.container.empty() && task != tooluse::Task::cut ? scene.container : a.container;
  auto [options, settings] = episode_options(a.settings);
  options.seed = a.seed;
  if (!a.replay.empty()) options.replay = tooluse::episode::read_trajectory_csv(a.replay);
  const auto wall_start = std::chrono::steady_clock::now();
  if (isatty(fileno(stderr)))  // a long trial says where it is
    options.on_progress = [&](const std::string& phase, double sim_seconds) {
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      std::fprintf(stderr, "\r  %-12.12s %6.1f s simulated, %6.1f s wall", phase.c_str(), sim_seconds, wall);
      std::fflush(stderr);
    };
  std::optional<ep::EpisodeObject> c;
  if (task != tooluse::Task::cut) c = episode_object(container, false, a.container_cloud);
  const ep::EpisodeObject t = episode_object(tool, true, a.tool_cloud);
  const ep::EpisodeResult r = ep::run_episode(task, t, c, options);
  if (options.on_progress) std::fprintf(stderr, "\r%60s\r", "");
  nlohmann::json j = r;
  if (!settings.empty()) j["settings"] = settings;
  std::vector<std::string> pictures;
  if (!a.out_dir.empty()) {
    fs::create_directories(a.out_dir);
    std::ofstream(fs::path(a.out_dir) / "result.json") << j.dump(2) << '\n';
    tooluse::episode::write_trajectory_csv((fs::path(a.out_dir) / "trajectory.csv").string(), r);
    if (a.pictures) {
      pictures = tooluse::episode::save_phase_pictures(a.out_dir, r, t.mesh, c ? &c->mesh : nullptr);
      if (!r.error_times.empty()) {
        pictures.push_back((fs::path(a.out_dir) / "goal_distance.png").string());
        tooluse::episode::save_error_plot(pictures.back(), r);
      }
    }
  }
  if (a.json) {
    std::cout << j.dump(2) << '\n';
  } else {
    std::printf("%s with %s%s%s: %s%s\n  %s\n", a.task.c_str(), r.tool.c_str(), task == tooluse::Task::cut ? "" : " in ",
                task == tooluse::Task::cut ? "" : r.container.c_str(), r.success ? "SUCCESS" : "FAILURE", r.replayed ? " (replayed)" : "",
                r.reason.c_str());
    for (const auto& p : r.phases)
      std::printf("  phase %-13s %6.2f s to %6.2f s  %s (goal %.1f mm away)\n", p.name.c_str(), p.start_time, p.end_time, p.reason.c_str(),
                  1e3 * p.final_distance);
    std::printf("  %.1f s simulated in %.1f s (perception %.0f ms, rehearsal %.0f ms, physics %.0f ms)\n", r.sim_time_s, r.wall_time_s,
                r.perception_ms, r.rehearsal_ms, r.physics_ms);
    if (!a.out_dir.empty()) std::printf("  wrote %s/result.json and %s/trajectory.csv\n", a.out_dir.c_str(), a.out_dir.c_str());
    for (const auto& p : pictures) std::printf("  picture %s\n", p.c_str());
  }
  return r.success ? 0 : 3;
}

namespace {
std::string trial_key(const std::string& tool, const std::string& container, int seed) {
  return tool + '\n' + container + '\n' + std::to_string(seed);
}

/// The trials a results file already holds, for `trials --resume`: the key of each (tool file,
/// container file, seed). A last line cut short (a sweep stopped mid-write) is dropped and the file
/// rewritten without it; any other line that is not a trial of this task with these settings stops
/// the sweep, since the file would then mix two sweeps.
std::set<std::string> trials_done(const std::string& path, const std::string& task, const nlohmann::json& settings) {
  std::set<std::string> done;
  std::ifstream in(path);
  if (!in) return done;  // nothing yet: the whole sweep runs
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  in.close();
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto j = nlohmann::json::parse(lines[i], nullptr, false);
    const std::string where = path + " line " + std::to_string(i + 1);
    if (j.is_discarded() || !j.is_object()) {
      if (i + 1 == lines.size()) {
        std::fprintf(stderr, "tooluse trials: %s is cut short; it is run again\n", where.c_str());
        break;
      }
      throw tooluse::Error(where + " is not JSON: --resume needs the file a sweep wrote");
    }
    if (j.value("task", "") != task) throw tooluse::Error(where + " is a trial of '" + j.value("task", "") + "', not of '" + task + "'");
    if (j.value("settings", nlohmann::json::object()) != (settings.empty() ? nlohmann::json::object() : settings))
      throw tooluse::Error(where + " was run with other settings (" + j.value("settings", nlohmann::json::object()).dump() + ")");
    if (!j.contains("tool_source") || !j.contains("seed")) throw tooluse::Error(where + " has no tool_source or seed");
    done.insert(trial_key(j["tool_source"].get<std::string>(), j.value("container_source", ""), j["seed"].get<int>()));
    kept.push_back(lines[i]);
  }
  if (kept.size() != lines.size()) {
    std::ofstream out(path, std::ios::trunc);
    for (const auto& line : kept) out << line << '\n';
  }
  return done;
}
}  // namespace

int run_trials_command(const TrialsArguments& a) {
  const tooluse::Task task = tooluse::parse_task(a.task);
  int shard = 0, shards = 1;
  if (!a.shard.empty()) {
    if (std::sscanf(a.shard.c_str(), "%d/%d", &shard, &shards) != 2 || shards < 1 || shard < 0 || shard >= shards)
      throw tooluse::Error("--shard must be I/N with 0 <= I < N, got '" + a.shard + "'");
  }
  if (a.seeds < 1) throw tooluse::Error("--seeds must be at least 1");
  const auto [base_options, settings] = episode_options(a.settings);  // a bad setting stops the sweep before it starts
  const auto tools = expand_sources(a.tools, true);
  const std::vector<std::string> containers =
      task == tooluse::Task::cut ? std::vector<std::string>{""} : expand_sources(a.containers.empty() ? "kitchen" : a.containers, false);
  struct Trial {
    std::string tool, container;
    int seed;
  };
  if (a.resume && a.out.empty()) throw tooluse::Error("--resume needs --out: the file whose trials are kept");
  const std::set<std::string> done_before = a.resume ? trials_done(a.out, a.task, settings) : std::set<std::string>{};
  std::vector<Trial> trials;
  int index = 0, kept = 0;
  for (const auto& t : tools)
    for (const auto& c : containers)
      for (int s = 0; s < a.seeds; ++s, ++index) {
        if (index % shards != shard) continue;
        if (done_before.count(trial_key(t, c, s))) {
          ++kept;
          continue;
        }
        trials.push_back({t, c, s});
      }
  if (a.resume) std::fprintf(stderr, "tooluse trials: %d trials already in %s, %zu to run\n", kept, a.out.c_str(), trials.size());
  if (!a.out.empty() && fs::path(a.out).has_parent_path()) fs::create_directories(fs::path(a.out).parent_path());
  std::ofstream file;
  if (!a.out.empty()) {
    file.open(a.out, a.resume ? std::ios::app : std::ios::trunc);
    if (!file) throw tooluse::Error("cannot write '" + a.out + "'");
  }
  std::ostream& out = a.out.empty() ? std::cout : file;
  int done = 0, successes = 0;
  progress(0, static_cast<int>(trials.size()), "");
  for (const auto& trial : trials) {
    nlohmann::json line;
    try {
      std::optional<ep::EpisodeObject> c;
      if (task != tooluse::Task::cut) c = episode_object(trial.container, false, "");
      ep::EpisodeOptions options = base_options;
      options.seed = static_cast<std::uint64_t>(trial.seed);
      line = ep::run_episode(task, episode_object(trial.tool, true, ""), c, options);
    } catch (const std::exception& e) {  // a file that does not load is a failed trial, not a failed sweep
      line = {{"task", a.task}, {"tool", object_name(trial.tool)}, {"container", trial.container.empty() ? "block" : object_name(trial.container)},
              {"success", false}, {"reason", e.what()}};
    }
    line["seed"] = trial.seed;
    if (!settings.empty()) line["settings"] = settings;
    line["tool_source"] = trial.tool;
    if (!trial.container.empty()) line["container_source"] = trial.container;
    out << line.dump() << '\n' << std::flush;
    successes += line["success"].get<bool>();
    progress(++done, static_cast<int>(trials.size()),
             line["tool"].get<std::string>() + " / " + line["container"].get<std::string>() + (line["success"].get<bool>() ? " ok" : " failed"));
  }
  std::fprintf(stderr, "%d of %d trials succeeded%s%s\n", successes, done, a.out.empty() ? "" : "; results in ", a.out.c_str());
  return 0;
}

int run_report_command(const ReportArguments& a) {
  // task → tool → container → (successes, trials)
  std::map<std::string, std::map<std::string, std::map<std::string, std::pair<int, int>>>> table;
  std::map<std::string, std::vector<std::string>> tool_order, container_order;
  std::map<std::string, std::vector<std::string>> failures;  // task → "tool / container / seed: reason"
  for (const auto& path : a.inputs) {
    std::ifstream in(path);
    if (!in) throw tooluse::Error("cannot read '" + path + "'");
    std::string text;
    for (int number = 1; std::getline(in, text); ++number) {
      if (text.empty()) continue;
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(text);
      } catch (const std::exception& e) {
        throw tooluse::Error("'" + path + "' line " + std::to_string(number) + " is not JSON: " + e.what());
      }
      ep::EpisodeResult r;
      try {
        r = j.get<ep::EpisodeResult>();
      } catch (const std::exception& e) {
        throw tooluse::Error("'" + path + "' line " + std::to_string(number) + ": " + e.what());
      }
      const std::string &task = r.task, &tool = r.tool, &container = r.container;
      auto remember = [](std::vector<std::string>& v, const std::string& s) {
        if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
      };
      remember(tool_order[task], tool);
      remember(container_order[task], container);
      auto& cell = table[task][tool][container];
      cell.first += r.success;
      cell.second += 1;
      if (!r.success) {
        const std::string seed = j.contains("seed") ? " (seed " + std::to_string(j["seed"].get<int>()) + ")" : "";
        failures[task].push_back(tool + " / " + container + seed + ": " + (r.reason.empty() ? std::string("no reason given") : r.reason));
      }
    }
  }
  if (table.empty()) throw tooluse::Error("no trials in the input");
  std::string picture_base = a.picture;
  if (picture_base.empty()) picture_base = (fs::path(a.inputs.front()).replace_extension("")).string();
  else if (fs::path(picture_base).extension() == ".png") picture_base = fs::path(picture_base).replace_extension("").string();
  for (const auto& [task, tools] : table) {
    const auto& cols = container_order[task];
    int all_s = 0, all_n = 0;
    std::printf("### %s\n\n| tool |", task.c_str());
    for (const auto& c : cols) std::printf(" %s |", c.c_str());
    std::printf(" all |\n|---|");
    for (std::size_t k = 0; k <= cols.size(); ++k) std::printf("---|");
    std::printf("\n");
    tooluse::io::HeatMap map;
    map.title = task + ": success rate over " + std::to_string(a.inputs.size()) + " file(s)";
    map.columns = cols;
    for (const auto& tool : tool_order[task]) {
      int row_s = 0, row_n = 0;
      std::printf("| %s |", tool.c_str());
      std::vector<double> values;
      std::vector<std::string> text;
      for (const auto& c : cols) {
        const auto it = tools.at(tool).find(c);
        if (it == tools.at(tool).end()) {
          std::printf(" - |");
          values.push_back(std::numeric_limits<double>::quiet_NaN());
          text.emplace_back();
          continue;
        }
        const auto [s, n] = it->second;
        row_s += s, row_n += n;
        std::printf(" %d/%d |", s, n);
        values.push_back(static_cast<double>(s) / n);
        text.push_back(std::to_string(s) + "/" + std::to_string(n));
      }
      all_s += row_s, all_n += row_n;
      std::printf(" %d/%d |\n", row_s, row_n);
      map.rows.push_back(tool);
      map.values.push_back(values);
      map.text.push_back(text);
    }
    std::printf("\n%s: %d of %d trials succeeded (%.0f %%)\n\n", task.c_str(), all_s, all_n, all_n ? 100.0 * all_s / all_n : 0.0);
    const std::string png = table.size() == 1 ? picture_base + ".png" : picture_base + "_" + task + ".png";
    tooluse::io::save_png(map, png);
    std::printf("heat map: %s\n\n", png.c_str());
    if (a.reasons && !failures[task].empty()) {
      std::printf("Trials that did not succeed:\n\n");
      for (const auto& f : failures[task]) std::printf("- %s\n", f.c_str());
      std::printf("\n");
    }
  }
  return 0;
}

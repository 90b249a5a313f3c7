// tooluse run / trials / report: episodes on the simulated PR2, sweeps of them, and their tables.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <atomic>
#include <thread>

#include "commands.hpp"
#include "tooluse/core/statistics.hpp"
#include "tooluse/geometry/corpus.hpp"
#include "tooluse/geometry/kitchen.hpp"
#include "tooluse/geometry/mesh_io.hpp"
#include "tooluse/episode/episode.hpp"
#include "tooluse/episode/json.hpp"
#include "tooluse/episode/perception_check.hpp"
#include "tooluse/episode/picture.hpp"
#include "tooluse/episode/tool_perception_check.hpp"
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

/// A bundled procedural object by name, a generated one (gen:KIND:INDEX), or a mesh file (STL,
/// OBJ, PLY, DAE; metres).
ep::EpisodeObject episode_object(const std::string& source, bool tool, const std::string& cloud) {
  ep::EpisodeObject o;
  const std::vector<std::string> names = tool ? tooluse::kitchen_tool_names() : tooluse::kitchen_container_names();
  if (std::find(names.begin(), names.end(), source) != names.end() || tooluse::parse_corpus_name(source)) {
    o = tool ? ep::kitchen_tool_object(source) : ep::kitchen_container_object(source);
  } else {
    if (!fs::exists(source))
      throw tooluse::Error(std::string(tool ? "tool" : "container") + " '" + source + "' is neither a file nor a bundled " +
                           (tool ? "tool" : "container") + " (" + bundled_names(tool) + ") nor a generated one (gen:KIND:INDEX)");
    o.name = object_name(source);
    o.mesh = tooluse::load_mesh(source);
  }
  if (!cloud.empty()) o.cloud = tooluse::load_point_cloud(cloud);
  return o;
}

/// "a,b,c": each item a mesh file, a folder of mesh files (sorted), a bundled name, `kitchen` for
/// every bundled object of the kind, or generated objects (gen:KIND:INDEX, gen:KIND:A-B, gen:all:A-B).
std::vector<std::string> expand_sources(const std::string& list, bool tool) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) continue;
    if (item.rfind("gen:", 0) == 0) {
      const auto names = tooluse::expand_corpus_names(item, tool ? tooluse::corpus_tool_kinds() : tooluse::corpus_container_kinds());
      out.insert(out.end(), names.begin(), names.end());
    } else if (item == "kitchen") {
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
    done.insert(trial_key(j["tool_source"].get<std::string>(), j.value("container_source", ""), ep::record_int(j["seed"], "seed")));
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
    const auto slash = a.shard.find('/');
    const char* text = a.shard.data();
    const auto [i_end, i_ec] = std::from_chars(text, text + (slash == std::string::npos ? a.shard.size() : slash), shard);
    const auto [n_end, n_ec] = slash == std::string::npos ? std::from_chars_result{text, std::errc::invalid_argument}
                                                           : std::from_chars(text + slash + 1, text + a.shard.size(), shards);
    if (slash == std::string::npos || i_ec != std::errc() || n_ec != std::errc() || i_end != text + slash || n_end != text + a.shard.size() ||
        shards < 1 || shard < 0 || shard >= shards)
      throw tooluse::Error("--shard takes I/N, whole numbers with 0 <= I < N, got '" + a.shard + "'");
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

namespace {

/// One line of a results file, as the report needs it.
struct TrialRecord {
  ep::EpisodeResult result;
  std::string tool_source, container_source;  ///< what the sweep was given (a gen: name, a file); the names when absent
  std::optional<int> seed;
};

std::vector<TrialRecord> read_trials(const std::vector<std::string>& inputs) {
  std::vector<TrialRecord> trials;
  for (const auto& path : inputs) {
    std::ifstream in(path);
    if (!in) throw tooluse::Error("cannot read '" + path + "'");
    std::string text;
    for (int number = 1; std::getline(in, text); ++number) {
      if (text.empty()) continue;
      const std::string where = "'" + path + "' line " + std::to_string(number);
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(text);
      } catch (const std::exception& e) {
        throw tooluse::Error(where + " is not JSON: " + e.what());
      }
      TrialRecord t;
      try {
        t.result = j.get<ep::EpisodeResult>();
      } catch (const std::exception& e) {
        throw tooluse::Error(where + ": " + e.what());
      }
      t.tool_source = j.value("tool_source", t.result.tool);
      t.container_source = j.value("container_source", t.result.container);
      if (j.contains("seed")) t.seed = ep::record_int(j["seed"], "seed");
      trials.push_back(std::move(t));
    }
  }
  if (trials.empty()) throw tooluse::Error("no trials in the input");
  return trials;
}

/// Whether the objects' truth says the task can be done, for bundled and generated objects;
/// nothing for a mesh file, whose truth is not known.
std::optional<bool> truth_says_possible(tooluse::Task task, const std::string& tool, const std::string& container) {
  static std::map<std::string, std::optional<tooluse::ProceduralTool>> tools;
  static std::map<std::string, std::optional<tooluse::ContainerTruth>> containers;
  if (!tools.count(tool)) {
    const auto names = tooluse::kitchen_tool_names();
    tools[tool] = std::nullopt;
    try {  // a generated kind this build does not know has no truth here
      if (const auto gen = tooluse::parse_corpus_name(tool)) tools[tool] = tooluse::corpus_tool(*gen).shape;
      else if (std::find(names.begin(), names.end(), tool) != names.end()) tools[tool] = tooluse::kitchen_tool(tool);
    } catch (const tooluse::Error&) {
    }
  }
  if (!tools[tool]) return std::nullopt;
  if (task == tooluse::Task::cut) return tooluse::task_possible(task, *tools[tool], nullptr);
  if (!containers.count(container)) {
    const auto names = tooluse::kitchen_container_names();
    containers[container] = std::nullopt;
    try {
      if (const auto gen = tooluse::parse_corpus_name(container)) containers[container] = tooluse::corpus_container(*gen).shape.truth;
      else if (std::find(names.begin(), names.end(), container) != names.end()) containers[container] = tooluse::kitchen_container(container).truth;
    } catch (const tooluse::Error&) {
    }
  }
  if (!containers[container]) return std::nullopt;
  return tooluse::task_possible(task, *tools[tool], &*containers[container]);
}

/// Refused before the skill moved the arm: no phase ran.
bool refused(const ep::EpisodeResult& r) { return r.phases.empty() && !r.replayed; }

std::string percent(int part, int whole) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", whole ? 100.0 * part / whole : 0.0);
  return b;
}

/// The tool × container success table of one task, in Markdown, and its heat map.
void print_success_table(const std::string& task, const std::vector<const TrialRecord*>& trials, int files, const std::string& png) {
  std::vector<std::string> rows, cols;
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> cells;
  auto remember = [](std::vector<std::string>& v, const std::string& s) {
    if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
  };
  for (const auto* t : trials) {
    remember(rows, t->result.tool);
    remember(cols, t->result.container);
    auto& cell = cells[{t->result.tool, t->result.container}];
    cell.first += t->result.success;
    cell.second += 1;
  }
  int all_s = 0, all_n = 0;
  std::printf("### %s\n\n| tool |", task.c_str());
  for (const auto& c : cols) std::printf(" %s |", c.c_str());
  std::printf(" all |\n|---|");
  for (std::size_t k = 0; k <= cols.size(); ++k) std::printf("---|");
  std::printf("\n");
  tooluse::io::HeatMap map;
  map.title = task + ": success rate over " + std::to_string(files) + " file(s)";
  map.columns = cols;
  for (const auto& tool : rows) {
    int row_s = 0, row_n = 0;
    std::printf("| %s |", tool.c_str());
    std::vector<double> values;
    std::vector<std::string> text;
    for (const auto& c : cols) {
      const auto it = cells.find({tool, c});
      if (it == cells.end()) {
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
  tooluse::io::save_png(map, png);
  std::printf("heat map: %s\n\n", png.c_str());
}

/// Successes per seed, and the pairs whose outcome is not the same on every seed.
void print_seed_agreement(const std::vector<const TrialRecord*>& trials, bool reasons) {
  std::map<int, std::pair<int, int>> per_seed;
  std::map<std::pair<std::string, std::string>, std::vector<const TrialRecord*>> pairs;
  for (const auto* t : trials) {
    if (!t->seed) continue;
    auto& s = per_seed[*t->seed];
    s.first += t->result.success;
    s.second += 1;
    pairs[{t->result.tool, t->result.container}].push_back(t);
  }
  if (per_seed.size() < 2) return;
  std::printf("Per seed:");
  for (const auto& [seed, sn] : per_seed) std::printf(" seed %d %d/%d;", seed, sn.first, sn.second);
  std::vector<std::string> flips;
  for (auto& [pair, runs] : pairs) {
    std::stable_sort(runs.begin(), runs.end(), [](const TrialRecord* a, const TrialRecord* b) { return *a->seed < *b->seed; });
    const bool first = runs.front()->result.success;
    const bool all_same = std::all_of(runs.begin(), runs.end(), [first](const TrialRecord* r) { return r->result.success == first; });
    if (all_same) continue;
    std::string line = pair.first + " / " + pair.second + ":";
    for (const auto* r : runs)
      line += " seed " + std::to_string(*r->seed) + (r->result.success ? " succeeded;" : " failed (" + r->result.reason + ");");
    flips.push_back(line);
  }
  std::printf(" pairs whose outcome differs between seeds: %zu of %zu\n\n", flips.size(), pairs.size());
  if (reasons && !flips.empty()) {
    for (const auto& f : flips) std::printf("- %s\n", f.c_str());
    std::printf("\n");
  }
}

/// Outcomes against what the objects' truth says can be done (bundled and generated objects).
void print_against_truth(tooluse::Task task, const std::vector<const TrialRecord*>& trials) {
  int possible = 0, done = 0, refused_possible = 0, impossible = 0, declined = 0, refused_impossible = 0;
  for (const auto* t : trials) {
    const auto says = truth_says_possible(task, t->tool_source, t->container_source);
    if (!says) continue;
    if (*says) {
      ++possible;
      done += t->result.success;
      refused_possible += refused(t->result);
    } else {
      ++impossible;
      declined += !t->result.success;
      refused_impossible += refused(t->result);
    }
  }
  if (possible + impossible == 0) return;
  std::printf("Against the objects' truth:");
  if (possible)
    std::printf(" where the task is possible, %d of %d succeeded (%s; %d refused before the skill ran)%s", done, possible,
                percent(done, possible).c_str(), refused_possible, impossible ? ";" : "");
  if (impossible) std::printf(" where it is not, %d of %d did not succeed (%d refused)", declined, impossible, refused_impossible);
  std::printf("\n\n");
}

}  // namespace

int run_report_command(const ReportArguments& a) {
  const std::vector<TrialRecord> trials = read_trials(a.inputs);
  std::map<std::string, std::vector<const TrialRecord*>> by_task;
  for (const auto& t : trials) by_task[t.result.task].push_back(&t);
  std::string picture_base = a.picture;
  if (picture_base.empty()) picture_base = (fs::path(a.inputs.front()).replace_extension("")).string();
  else if (fs::path(picture_base).extension() == ".png") picture_base = fs::path(picture_base).replace_extension("").string();
  for (const auto& [task, records] : by_task) {
    const std::string png = by_task.size() == 1 ? picture_base + ".png" : picture_base + "_" + task + ".png";
    print_success_table(task, records, static_cast<int>(a.inputs.size()), png);
    print_seed_agreement(records, a.reasons);
    const bool known_task = std::any_of(std::begin(tooluse::kAllTasks), std::end(tooluse::kAllTasks),
                                        [name = task](tooluse::Task t) { return tooluse::to_string(t) == name; });
    if (known_task) print_against_truth(tooluse::parse_task(task), records);  // a task of the user's own has no truth here
    if (!a.reasons) continue;
    std::vector<std::string> failures;
    for (const auto* t : records)
      if (!t->result.success)
        failures.push_back(t->result.tool + " / " + t->result.container + (t->seed ? " (seed " + std::to_string(*t->seed) + ")" : "") + ": " +
                           (t->result.reason.empty() ? std::string("no reason given") : t->result.reason));
    if (failures.empty()) continue;
    std::printf("Trials that did not succeed:\n\n");
    for (const auto& f : failures) std::printf("- %s\n", f.c_str());
    std::printf("\n");
  }
  return 0;
}

namespace {

/// A container whose truth is known: a bundled or a generated one.
std::pair<ep::EpisodeObject, tooluse::ContainerTruth> container_with_truth(const std::string& name) {
  if (const auto gen = tooluse::parse_corpus_name(name)) {
    tooluse::GeneratedContainer g = tooluse::corpus_container(*gen);
    return {{name, g.shape.object.mesh(), std::nullopt, std::move(g.scanned)}, g.shape.truth};
  }
  const std::vector<std::string> names = tooluse::kitchen_container_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw tooluse::Error("'" + name + "' has no known truth: eval-perception takes bundled containers and generated ones (gen:KIND:A-B)");
  return {ep::kitchen_container_object(name), tooluse::kitchen_container(name).truth};
}

nlohmann::json check_json(const ep::ContainerPerceptionCheck& c) {
  nlohmann::json j{{"container", c.container}, {"seed", c.seed}, {"perceived", c.perceived}, {"within", c.within()}};
  if (!c.perceived) {
    j["error"] = c.error;
    return j;
  }
  j["opening_error_deg"] = c.opening_error_deg;
  j["rim_centre_error"] = c.rim_centre_error;
  j["rim_radius_error"] = c.rim_radius_error;
  j["depth_error"] = c.depth_error;
  j["true_depth"] = c.true_depth;
  j["bottom_seen"] = c.bottom_seen;
  if (!c.bottom_seen) j["depth_bound"] = c.depth_bound;
  j["warnings"] = c.warnings;
  return j;
}

std::string kind_of(const std::string& name) {
  const auto gen = tooluse::parse_corpus_name(name);
  return gen ? gen->kind : "bundled";
}

/// One Markdown row: the share within tolerance and the error distribution of `checks`.
std::string summary_row(const std::string& label, const std::vector<const ep::ContainerPerceptionCheck*>& checks) {
  std::vector<double> opening, centre, depth;
  int perceived = 0, within = 0, hidden = 0, bounded = 0;
  for (const auto* c : checks) {
    if (!c->perceived) continue;
    ++perceived;
    within += c->within();
    opening.push_back(c->opening_error_deg);
    centre.push_back(1000 * c->rim_centre_error);
    if (c->bottom_seen) depth.push_back(100 * std::abs(c->depth_error) / c->true_depth);
    else {
      ++hidden;
      bounded += c->depth_holds();
    }
  }
  const double n = static_cast<double>(checks.size());
  char row[400];
  auto q = [](const std::vector<double>& v, double f) { return v.empty() ? NAN : tooluse::percentile(v, f); };
  std::snprintf(row, sizeof row, "| %s | %zu | %.0f %% | **%.1f %%** | %.1f / %.1f | %.1f / %.1f | %.0f / %.0f %% | %d: %d |", label.c_str(), checks.size(),
                100 * perceived / n, 100 * within / n, q(opening, 0.5), q(opening, 0.95), q(centre, 0.5), q(centre, 0.95), q(depth, 0.5), q(depth, 0.95),
                hidden, bounded);
  return row;
}

/// Runs `work` on `jobs` threads, this one among them; `work` takes its items from a shared counter.
template <class Work>
void run_in_parallel(Work& work, int jobs) {
  std::vector<std::thread> workers;
  for (int j = 1; j < jobs; ++j) workers.emplace_back(work);
  work();
  for (auto& w : workers) w.join();
}

/// One JSON line per entry, each with the settings that changed the options.
void write_lines(const std::string& path, const std::vector<nlohmann::json>& lines, const nlohmann::json& settings) {
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
  std::ofstream file(path);
  if (!file) throw tooluse::Error("cannot write '" + path + "'");
  for (nlohmann::json j : lines) {
    if (!settings.empty()) j["settings"] = settings;
    file << j.dump() << '\n';
  }
}

nlohmann::json check_json(const ep::ToolPerceptionCheck& c);

/// Every name × seed checked by `check(name, options)` on `jobs` threads, then written as JSON
/// lines to `out` when given; in name-major order.
template <class Check, class CheckOne>
std::vector<Check> run_checks(const std::vector<std::string>& names, const PerceptionEvalArguments& a, const ep::EpisodeOptions& base_options,
                              const nlohmann::json& settings, CheckOne check) {
  std::vector<Check> checks(names.size() * static_cast<std::size_t>(a.seeds));
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next++) < checks.size();) {
      ep::EpisodeOptions options = base_options;
      options.seed = k % static_cast<std::size_t>(a.seeds);
      checks[k] = check(names[k / static_cast<std::size_t>(a.seeds)], options);
    }
  };
  run_in_parallel(work, a.jobs);
  if (!a.out.empty()) {
    std::vector<nlohmann::json> lines;
    for (const auto& c : checks) lines.push_back(check_json(c));
    write_lines(a.out, lines, settings);
  }
  return checks;
}

/// Pointers to the checks by the objects' kind (`kind_of` of `name(check)`).
template <class Check, class Name>
std::map<std::string, std::vector<const Check*>> by_kind(const std::vector<Check>& checks, Name name) {
  std::map<std::string, std::vector<const Check*>> out;
  for (const auto& c : checks) out[kind_of(name(c))].push_back(&c);
  return out;
}

void eval_containers(const std::string& list, const PerceptionEvalArguments& a, const ep::EpisodeOptions& base_options, const nlohmann::json& settings) {
  const std::vector<std::string> names = expand_sources(list, false);
  const ep::RobotSetup& robot = ep::bundled_pr2();
  const auto checks = run_checks<ep::ContainerPerceptionCheck>(names, a, base_options, settings, [&](const std::string& name, const ep::EpisodeOptions& options) {
    const auto [object, truth] = container_with_truth(name);
    return ep::check_container_perception(object, truth, robot, options);
  });
  std::vector<const ep::ContainerPerceptionCheck*> all;
  for (const auto& c : checks) all.push_back(&c);
  std::printf("| kind | scans | perceived | within bounds | opening ° p50 / p95 | rim centre mm p50 / p95 | depth error p50 / p95 (bottom seen) | bottom hidden: bounds hold |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const auto& [kind, group] : by_kind(checks, [](const auto& c) { return c.container; })) std::printf("%s\n", summary_row(kind, group).c_str());
  std::printf("%s\n", summary_row("all", all).c_str());
  const ep::PerceptionTolerance bounds;
  std::printf("\nWithin bounds: opening <= %.0f°, rim centre <= %.0f mm, depth within %.0f %% (a hidden bottom: the truth between the lower bound and the "
              "bound from the outside, give or take as much); %d seeds per container.\n",
              bounds.opening_deg, 1000 * bounds.rim_centre, 100 * bounds.depth_fraction, a.seeds);
  int listed = 0;
  for (const auto& c : checks) {
    if (c.within()) continue;
    if (listed++ == 0) std::printf("\nOut of bounds:\n");
    if (!c.perceived) std::printf("- %s seed %llu: %s\n", c.container.c_str(), static_cast<unsigned long long>(c.seed), c.error.c_str());
    else
      std::printf("- %s seed %llu: opening %.1f°, rim centre %.1f mm, depth %+.1f mm of %.1f%s\n", c.container.c_str(), static_cast<unsigned long long>(c.seed),
                  c.opening_error_deg, 1000 * c.rim_centre_error, 1000 * c.depth_error, 1000 * c.true_depth,
                  c.bottom_seen ? "" : (" (bottom hidden, bound " + std::to_string(std::lround(1000 * c.depth_bound)) + " mm)").c_str());
  }
}

/// A tool whose truth is known: a bundled or a generated one.
std::pair<ep::EpisodeObject, tooluse::ProceduralTool> tool_with_truth(const std::string& name) {
  if (const auto gen = tooluse::parse_corpus_name(name)) {
    tooluse::GeneratedTool g = tooluse::corpus_tool(*gen);
    return {{name, g.shape.object.mesh(), std::nullopt, std::move(g.scanned)}, std::move(g.shape)};
  }
  const std::vector<std::string> names = tooluse::kitchen_tool_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw tooluse::Error("'" + name + "' has no known truth: eval-perception takes bundled tools and generated ones (gen:KIND:A-B)");
  return {ep::kitchen_tool_object(name), tooluse::kitchen_tool(name)};
}

nlohmann::json check_json(const ep::ToolPerceptionCheck& c) {
  nlohmann::json j{{"tool", c.tool}, {"seed", c.seed}, {"perceived", c.perceived}};
  if (!c.perceived) {
    j["error"] = c.error;
    return j;
  }
  j["parts"] = c.parts;
  j["rand_index"] = c.rand_index;
  j["segmentation"] = c.segmentation;
  for (const auto& t : c.tasks) {
    nlohmann::json k{{"fit", t.fit}, {"usable", t.usable}, {"score", t.score}, {"head_found", t.head_found}};
    if (!t.usable) k["reason"] = t.reason;
    if (t.usable) {
      k["grasp_error"] = t.grasp_error;
      k["tip_error"] = t.tip_error;
    }
    j[std::string(tooluse::to_string(t.task))] = k;
  }
  return j;
}

/// One Markdown row: segmentation, features of the fit tasks found usable, and for every task
/// how many scans perception judged as the truth does.
std::string summary_row(const std::string& label, const std::vector<const ep::ToolPerceptionCheck*>& checks) {
  std::vector<double> ari, parts, grasp, tip;
  int perceived = 0, heads = 0, fit_usable = 0;
  std::array<int, 3> right{};
  for (const auto* c : checks) {
    if (!c->perceived) continue;
    ++perceived;
    ari.push_back(c->rand_index);
    parts.push_back(c->parts);
    for (std::size_t t = 0; t < c->tasks.size(); ++t) {
      const auto& k = c->tasks[t];
      right[t] += k.right();
      if (!k.fit || !k.usable) continue;
      ++fit_usable;
      heads += k.head_found;
      grasp.push_back(1000 * k.grasp_error);
      tip.push_back(1000 * k.tip_error);
    }
  }
  auto q = [](const std::vector<double>& v, double f) { return v.empty() ? NAN : tooluse::percentile(v, f); };
  const double n = static_cast<double>(checks.size());
  char row[400];
  std::snprintf(row, sizeof row, "| %s | %zu | %.0f %% | %.0f | %.2f / %.2f | %d / %d | %.1f / %.1f | %.1f / %.1f | %.0f %% | %.0f %% | %.0f %% |", label.c_str(),
                checks.size(), 100 * perceived / n, q(parts, 0.5), q(ari, 0.5), q(ari, 0.1), heads, fit_usable, q(grasp, 0.5), q(grasp, 0.95), q(tip, 0.5),
                q(tip, 0.95), 100 * right[0] / n, 100 * right[1] / n, 100 * right[2] / n);
  return row;
}

void eval_tools(const std::string& list, const PerceptionEvalArguments& a, const ep::EpisodeOptions& base_options, const nlohmann::json& settings) {
  const std::vector<std::string> names = expand_sources(list, true);
  const auto checks = run_checks<ep::ToolPerceptionCheck>(names, a, base_options, settings, [](const std::string& name, const ep::EpisodeOptions& options) {
    const auto [object, truth] = tool_with_truth(name);
    return ep::check_tool_perception(object, truth, options);
  });
  std::vector<const ep::ToolPerceptionCheck*> all;
  for (const auto& c : checks) all.push_back(&c);
  std::printf("| kind | scans | perceived | parts p50 | ARI p50 / p10 | head found | grasp mm p50 / p95 | tip mm p50 / p95 | scrape right | scoop right | cut right |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [kind, group] : by_kind(checks, [](const auto& c) { return c.tool; })) std::printf("%s\n", summary_row(kind, group).c_str());
  std::printf("%s\n", summary_row("all", all).c_str());
  std::printf("\n| task | fit, usable | fit, refused | unfit, refused | unfit, usable |\n|---|---|---|---|---|\n");
  for (std::size_t t = 0; t < tooluse::kAllTasks.size(); ++t) {
    std::array<int, 4> cells{};
    for (const auto* c : all)
      if (c->perceived) ++cells[static_cast<std::size_t>(c->tasks[t].fit ? (c->tasks[t].usable ? 0 : 1) : (c->tasks[t].usable ? 3 : 2))];
    std::printf("| %s | %d | %d | %d | %d |\n", std::string(tooluse::to_string(tooluse::kAllTasks[t])).c_str(), cells[0], cells[1], cells[2], cells[3]);
  }
  std::printf("\nARI: the adjusted Rand index of the parts found against the generator's; head found, grasp and tip: over the tasks the truth calls fit "
              "and perception found usable; right: perception's usable or not agrees with the truth; %d seeds per tool.\n", a.seeds);
  int listed = 0;
  for (const auto& c : checks) {
    const bool wrong = !c.perceived || std::any_of(c.tasks.begin(), c.tasks.end(), [](const auto& k) { return !k.right(); });
    if (!wrong) continue;
    if (listed++ == 0) std::printf("\nJudged unlike the truth:\n");
    if (!c.perceived) {
      std::printf("- %s seed %llu: %s\n", c.tool.c_str(), static_cast<unsigned long long>(c.seed), c.error.c_str());
      continue;
    }
    for (const auto& k : c.tasks)
      if (!k.right())
        std::printf("- %s seed %llu, %s: %s (score %.2f, %d parts)%s%s\n", c.tool.c_str(), static_cast<unsigned long long>(c.seed),
                    std::string(tooluse::to_string(k.task)).c_str(), k.fit ? "refused, the truth says fit" : "usable, the truth says unfit", k.score, c.parts,
                    k.usable ? "" : ": ", k.usable ? "" : k.reason.c_str());
  }
}

}  // namespace

int run_perception_eval_command(const PerceptionEvalArguments& a) {
  if (a.seeds < 1) throw tooluse::Error("--seeds must be at least 1");
  if (a.jobs < 1 || a.jobs > 64) throw tooluse::Error("--jobs must be 1 to 64");
  if (!a.tools.empty() && !a.containers.empty() && !a.out.empty()) throw tooluse::Error("--out takes one of --tools and --containers at a time");
  const auto [options_set, settings] = episode_options(a.settings);
  const ep::EpisodeOptions base_options = options_set;
  if (!a.containers.empty() || a.tools.empty()) eval_containers(a.containers.empty() ? "gen:all:0-33" : a.containers, a, base_options, settings);
  if (!a.tools.empty()) {
    if (!a.containers.empty()) std::printf("\n");
    eval_tools(a.tools, a, base_options, settings);
  }
  return 0;
}

namespace {

nlohmann::json vector_json(const tooluse::Vector3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json defects_json(const tooluse::ScanDefects& d) {
  return {{"single_layer", d.single_layer}, {"holes", d.holes},           {"hole_radius", d.hole_radius}, {"underside_missing", d.underside_missing},
          {"rim_raggedness", d.rim_raggedness}, {"noise", d.noise}, {"flaps", d.flaps}};
}

nlohmann::json truth_json(const tooluse::ContainerTruth& t) {
  return {{"opening_axis", vector_json(t.opening_axis)}, {"rim_centre", vector_json(t.rim_centre)}, {"rim_radius", t.rim_radius},
          {"mouth_radius", t.mouth_radius},             {"depth", t.depth}};
}

nlohmann::json truth_json(const tooluse::ProceduralTool& tool) {
  const tooluse::ToolTruth& t = tool.truth;
  nlohmann::json j{{"grasp_point", vector_json(t.grasp_point)}, {"handle_axis", vector_json(t.handle_axis)}, {"tip", vector_json(t.tip)},
                   {"heel", vector_json(t.heel)},               {"action_centre", vector_json(t.action_centre)},
                   {"head_width", tooluse::head_width(tool)},   {"scrape", t.scrape}, {"scoop", t.scoop}, {"cut", t.cut}};
  if (t.face_normal) j["face_normal"] = vector_json(*t.face_normal);
  if (t.scoop_up) j["scoop_up"] = vector_json(*t.scoop_up);
  if (t.blade_point) j["blade_point"] = vector_json(*t.blade_point);
  if (t.blade_direction) j["blade_direction"] = vector_json(*t.blade_direction);
  if (t.edge_down) j["edge_down"] = vector_json(*t.edge_down);
  return j;
}

/// gen:bowl:17 → gen_bowl_17, a file name on every system.
std::string file_stem(std::string name) {
  std::replace(name.begin(), name.end(), ':', '_');
  return name;
}

template <class Generated>
void write_generated(const fs::path& dir, const std::string& name, const Generated& g, nlohmann::json truth) {
  const std::string stem = file_stem(name);
  tooluse::write_ply((dir / (stem + ".ply")).string(), g.shape.object.mesh());
  tooluse::write_ply((dir / (stem + ".scan.ply")).string(), g.scanned);
  nlohmann::json j{{"name", name}, {"mesh", stem + ".ply"}, {"scan", stem + ".scan.ply"}, {"truth", std::move(truth)}, {"defects", defects_json(g.defects)}};
  std::ofstream((dir / (stem + ".json")).string()) << j.dump(2) << '\n';
}

}  // namespace

int run_corpus_command(const CorpusArguments& a) {
  if (a.tools.empty() && a.containers.empty()) throw tooluse::Error("corpus: give --tools or --containers (gen:KIND:A-B, gen:all:A-B)");
  const fs::path dir(a.out);
  fs::create_directories(dir);
  int written = 0;
  for (const auto& [list, tool] : {std::pair{a.tools, true}, std::pair{a.containers, false}}) {
    if (list.empty()) continue;
    for (const auto& name : expand_sources(list, tool)) {
      const auto gen = tooluse::parse_corpus_name(name);
      if (!gen) throw tooluse::Error("corpus: '" + name + "' is not a generated object (gen:KIND:INDEX)");
      if (tool) {
        const tooluse::GeneratedTool g = tooluse::corpus_tool(*gen);
        write_generated(dir, name, g, truth_json(g.shape));
      } else {
        const tooluse::GeneratedContainer g = tooluse::corpus_container(*gen);
        write_generated(dir, name, g, truth_json(g.shape.truth));
      }
      ++written;
    }
  }
  std::printf("wrote %d objects to %s: NAME.ply (the body the simulation holds), NAME.scan.ply (what the camera sees), NAME.json (truth, defects)\n",
              written, dir.string().c_str());
  return 0;
}

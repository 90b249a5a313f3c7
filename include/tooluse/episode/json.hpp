#pragma once
// An episode's result as JSON, and its joint trajectory as CSV (a header of joint names, a time
// column, one row per recorded frame: enough to replay it on a robot).
#include <array>
#include <charconv>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <nlohmann/json.hpp>

#include "tooluse/core/error.hpp"
#include "tooluse/episode/scene.hpp"

namespace tooluse::sim {
inline void to_json(nlohmann::json& j, const Metric& m) {
  j = {{"name", m.name}, {"value", m.value}, {"threshold", m.threshold}, {"success", m.success}, {"at_most", m.at_most}};
}
inline void from_json(const nlohmann::json& j, Metric& m) {
  j.at("name").get_to(m.name);
  j.at("value").get_to(m.value);
  j.at("threshold").get_to(m.threshold);
  j.at("success").get_to(m.success);
  m.at_most = j.value("at_most", false);
}
}  // namespace tooluse::sim

namespace tooluse::episode {

/// A JSON value as an int: a whole number within int's range, else a tooluse::Error naming `key`
/// (nlohmann's own conversion of 1e300 to int is undefined behaviour).
inline int record_int(const nlohmann::json& value, const std::string& key) {
  if (value.is_number_integer()) {
    if (value.is_number_unsigned() ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                                   : value.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                         value.get<std::int64_t>() <= std::numeric_limits<int>::max())
      return static_cast<int>(value.get<std::int64_t>());
  }
  throw Error("episode record: '" + key + "' is not a whole number within int's range");
}

inline void to_json(nlohmann::json& j, const PhaseReport& p) {
  j = {{"name", p.name},       {"start", p.start_time},           {"end", p.end_time}, {"reason", p.reason},
       {"reached", p.reached}, {"final_distance", p.final_distance}, {"ticks", p.ticks}, {"arm_contact_s", p.arm_contact_seconds}};
}
inline void from_json(const nlohmann::json& j, PhaseReport& p) {
  j.at("name").get_to(p.name);
  j.at("start").get_to(p.start_time);
  j.at("end").get_to(p.end_time);
  j.at("reason").get_to(p.reason);
  j.at("reached").get_to(p.reached);
  j.at("final_distance").get_to(p.final_distance);
  p.ticks = record_int(j.at("ticks"), "ticks");
  j.at("arm_contact_s").get_to(p.arm_contact_seconds);
}

/// The episode's record, one JSON object (a line of `tooluse trials`, `result.json` of `tooluse
/// run`): the verdict, the metric, the phases, the goals' targets, the times and counts. The
/// trajectory goes to CSV (write_trajectory_csv); snapshots and perceived models stay in memory.
inline void to_json(nlohmann::json& j, const EpisodeResult& r) {
  j = nlohmann::json::object();
  j["task"] = r.task;
  j["tool"] = r.tool;
  j["container"] = r.container;
  j["success"] = r.success;
  j["reason"] = r.reason;
  j["metric"] = r.metric;
  j["phases"] = r.phases;
  j["goals"] = nlohmann::json::array();
  for (const auto& g : r.goals) j["goals"].push_back({{"phase", g.phase}, {"target", {g.target.x(), g.target.y(), g.target.z()}}});
  j["sim_time_s"] = r.sim_time_s;
  if (r.grains_poured > 0) {
    j["grains_poured"] = r.grains_poured;
    j["grains_settled_in"] = r.grains_settled_in;
    if (r.grains_bed > 0) {
      j["grains_bed"] = r.grains_bed;
      j["grains_bed_depth"] = r.grains_bed_depth;
    }
  }
  j["wall_time_s"] = r.wall_time_s;
  j["perception_ms"] = r.perception_ms;
  j["rehearsal_ms"] = r.rehearsal_ms;
  j["physics_ms"] = r.physics_ms;
  j["warnings"] = r.warnings;
  j["replayed"] = r.replayed;
  if (r.base_advance > 0) j["base_advance_m"] = r.base_advance;
  if (r.out_of_reach) j["out_of_reach"] = true;
}

namespace detail {
/// nlohmann's message without its "[json.exception.type_error.302] " tag.
inline std::string json_message(const nlohmann::json::exception& e) {
  const std::string what = e.what();
  const auto tag_end = what.find("] ");
  return what.rfind("[json.exception.", 0) == 0 && tag_end != std::string::npos ? what.substr(tag_end + 2) : what;
}

/// Reads `key` into `out` when the record has it; a value of the wrong shape is an Error naming
/// the key.
template <class T>
void read_record_field(const nlohmann::json& j, const char* key, T& out) {
  const auto it = j.find(key);
  if (it == j.end()) return;
  try {
    if constexpr (std::is_same_v<T, int>) out = record_int(*it, key);
    else it->get_to(out);
  } catch (const nlohmann::json::exception& e) {
    throw Error(std::string("episode record: '") + key + "': " + json_message(e));
  }
}
}  // namespace detail

/// Reads a record back: "task", "tool", "container" and "success" are required (a trial that
/// failed before its episode ran has only those and a reason); what else is there is read. The
/// goals come back with their targets only. A missing key or a value of the wrong type is a
/// tooluse::Error naming the key.
inline void from_json(const nlohmann::json& j, EpisodeResult& r) {
  if (!j.is_object()) throw Error(std::string("episode record is a JSON ") + j.type_name() + ", not an object");
  for (const char* key : {"task", "tool", "container", "success"})
    if (!j.contains(key)) throw Error(std::string("episode record has no '") + key + "'");
  r = EpisodeResult{};
  detail::read_record_field(j, "task", r.task);
  detail::read_record_field(j, "tool", r.tool);
  detail::read_record_field(j, "container", r.container);
  detail::read_record_field(j, "success", r.success);
  detail::read_record_field(j, "reason", r.reason);
  detail::read_record_field(j, "metric", r.metric);
  detail::read_record_field(j, "phases", r.phases);
  std::vector<std::pair<std::string, std::array<double, 3>>> goals;
  if (const auto it = j.find("goals"); it != j.end()) {
    if (!it->is_array()) throw Error(std::string("episode record: 'goals' is a JSON ") + it->type_name() + ", not an array");
    for (const auto& g : *it) {
      std::pair<std::string, std::array<double, 3>> goal;
      if (!g.is_object() || !g.contains("phase") || !g.contains("target"))
        throw Error("episode record: each of 'goals' is an object with a 'phase' and a 'target'");
      detail::read_record_field(g, "phase", goal.first);
      detail::read_record_field(g, "target", goal.second);
      goals.push_back(goal);
    }
  }
  for (const auto& [phase, target] : goals) r.goals.push_back({phase, Vector3d(target[0], target[1], target[2])});
  detail::read_record_field(j, "sim_time_s", r.sim_time_s);
  detail::read_record_field(j, "grains_poured", r.grains_poured);
  detail::read_record_field(j, "grains_settled_in", r.grains_settled_in);
  detail::read_record_field(j, "grains_bed", r.grains_bed);
  detail::read_record_field(j, "grains_bed_depth", r.grains_bed_depth);
  detail::read_record_field(j, "wall_time_s", r.wall_time_s);
  detail::read_record_field(j, "perception_ms", r.perception_ms);
  detail::read_record_field(j, "rehearsal_ms", r.rehearsal_ms);
  detail::read_record_field(j, "physics_ms", r.physics_ms);
  detail::read_record_field(j, "warnings", r.warnings);
  detail::read_record_field(j, "replayed", r.replayed);
  detail::read_record_field(j, "base_advance_m", r.base_advance);
  detail::read_record_field(j, "out_of_reach", r.out_of_reach);
}

/// time, then one column per joint (radians or metres), named in the header.
inline void write_trajectory_csv(const std::string& path, const EpisodeResult& r) {
  std::ofstream out(path);
  if (!out) throw Error("cannot write trajectory '" + path + "'");
  out << "time";
  for (const auto& n : r.joint_names) out << ',' << n;
  out << '\n' << std::setprecision(17);
  for (const auto& f : r.trajectory) {
    out << f.time;
    for (Eigen::Index i = 0; i < f.q.size(); ++i) out << ',' << f.q[i];
    out << '\n';
  }
  if (!out) throw Error("writing trajectory '" + path + "' failed");
}

/// The largest trajectory file read, in bytes (a 20 s episode's is about 1 MB).
inline constexpr std::uintmax_t max_trajectory_file_bytes = 256ull << 20;

/// Reads what write_trajectory_csv wrote (or any CSV with a `time` column first and one column per
/// joint, named in the header). Errors name the file, the line and what is wrong.
inline JointTrajectory read_trajectory_csv(const std::string& path) {
  std::error_code size_error;
  const std::uintmax_t bytes = std::filesystem::file_size(path, size_error);
  if (!size_error && bytes > max_trajectory_file_bytes)
    throw Error("trajectory '" + path + "' is " + std::to_string(bytes) + " bytes, more than the " + std::to_string(max_trajectory_file_bytes) + " read");
  std::ifstream in(path);
  if (!in) throw Error("cannot read trajectory '" + path + "'");
  JointTrajectory t;
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> cells;
    std::stringstream ss(s);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!s.empty() && s.back() == ',') cells.emplace_back();
    return cells;
  };
  if (!std::getline(in, line)) throw Error("trajectory '" + path + "' is empty");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  auto header = split(line);
  if (header.size() < 2 || header.front() != "time")
    throw Error("trajectory '" + path + "': the header must start with 'time' and name at least one joint");
  t.joint_names.assign(header.begin() + 1, header.end());
  for (int number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != header.size())
      throw Error("trajectory '" + path + "' line " + std::to_string(number) + ": " + std::to_string(cells.size()) + " values, the header has " +
                  std::to_string(header.size()));
    Eigen::VectorXd row(static_cast<Eigen::Index>(cells.size()));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      double v = 0;
      const char* b = cells[c].data();
      const auto [end, ec] = std::from_chars(b, b + cells[c].size(), v);
      if (ec != std::errc() || end != b + cells[c].size() || !std::isfinite(v))
        throw Error("trajectory '" + path + "' line " + std::to_string(number) + ": '" + cells[c] + "' in column '" + header[c] +
                    "' is not a finite number");
      row[static_cast<Eigen::Index>(c)] = v;
    }
    if (!t.times.empty() && !(row[0] > t.times.back()))
      throw Error("trajectory '" + path + "' line " + std::to_string(number) + ": time does not increase");
    t.times.push_back(row[0]);
    t.positions.push_back(row.tail(row.size() - 1));
  }
  if (t.times.empty()) throw Error("trajectory '" + path + "' has a header but no rows");
  return t;
}

}  // namespace tooluse::episode

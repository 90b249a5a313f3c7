#pragma once
// An episode's result as JSON, and its joint trajectory as CSV (a header of joint names, a time
// column, one row per recorded frame: enough to replay it on a robot).
#include <array>
#include <charconv>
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
  j.at("ticks").get_to(p.ticks);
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

/// Reads a record back: "task", "tool", "container" and "success" are required (a trial that
/// failed before its episode ran has only those and a reason); what else is there is read. The
/// goals come back with their targets only.
inline void from_json(const nlohmann::json& j, EpisodeResult& r) {
  for (const char* key : {"task", "tool", "container", "success"})
    if (!j.contains(key)) throw Error(std::string("episode record has no '") + key + "'");
  j.at("task").get_to(r.task);
  j.at("tool").get_to(r.tool);
  j.at("container").get_to(r.container);
  j.at("success").get_to(r.success);
  r.reason = j.value("reason", std::string());
  if (j.contains("metric")) j.at("metric").get_to(r.metric);
  if (j.contains("phases")) j.at("phases").get_to(r.phases);
  r.goals.clear();
  for (const auto& g : j.value("goals", nlohmann::json::array())) {
    const auto target = g.at("target").get<std::array<double, 3>>();
    r.goals.push_back({g.at("phase").get<std::string>(), Vector3d(target[0], target[1], target[2])});
  }
  r.sim_time_s = j.value("sim_time_s", 0.0);
  r.grains_poured = j.value("grains_poured", 0);
  r.grains_settled_in = j.value("grains_settled_in", 0);
  r.grains_bed = j.value("grains_bed", 0);
  r.grains_bed_depth = j.value("grains_bed_depth", 0.0);
  r.wall_time_s = j.value("wall_time_s", 0.0);
  r.perception_ms = j.value("perception_ms", 0.0);
  r.rehearsal_ms = j.value("rehearsal_ms", 0.0);
  r.physics_ms = j.value("physics_ms", 0.0);
  r.warnings = j.value("warnings", std::vector<std::string>());
  r.replayed = j.value("replayed", false);
  r.base_advance = j.value("base_advance_m", 0.0);
  r.out_of_reach = j.value("out_of_reach", false);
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

/// Reads what write_trajectory_csv wrote (or any CSV with a `time` column first and one column per
/// joint, named in the header). Errors name the file, the line and what is wrong.
inline JointTrajectory read_trajectory_csv(const std::string& path) {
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

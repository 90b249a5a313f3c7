#pragma once
// An episode's result as JSON, and its joint trajectory as CSV (a header of joint names, a time
// column, one row per recorded frame: enough to replay it on a robot).
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "tooluse/core/error.hpp"
#include "tooluse/skills/episode.hpp"

namespace tooluse::io {

inline nlohmann::json to_json(const skills::EpisodeResult& r) {
  nlohmann::json j;
  j["task"] = std::string(to_string(r.task));
  j["tool"] = r.tool;
  j["container"] = r.container;
  j["success"] = r.success;
  j["reason"] = r.reason;
  j["metric"] = {{"name", r.metric.name}, {"value", r.metric.value}, {"threshold", r.metric.threshold}, {"success", r.metric.success}};
  j["phases"] = nlohmann::json::array();
  for (const auto& p : r.phases)
    j["phases"].push_back({{"name", p.name}, {"start", p.start_time}, {"end", p.end_time}, {"reason", p.reason},
                           {"reached", p.reached}, {"final_distance", p.final_distance}, {"ticks", p.ticks}});
  j["goals"] = nlohmann::json::array();
  for (const auto& g : r.goals) j["goals"].push_back({{"phase", g.phase}, {"target", {g.target.x(), g.target.y(), g.target.z()}}});
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["perception_ms"] = r.perception_ms;
  j["warnings"] = r.warnings;
  return j;
}

/// time, then one column per joint (radians or metres), named in the header.
inline void write_trajectory_csv(const std::string& path, const skills::EpisodeResult& r) {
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

}  // namespace tooluse::io

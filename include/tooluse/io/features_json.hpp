#pragma once
// JSON for tool and container features (what `tooluse features ... --json` prints): points and
// directions as [x, y, z] in the cloud's frame (metres), frames as 16 numbers row-major, every
// feature with its confidence and the part it came from.
#include <nlohmann/json.hpp>

#include <optional>

#include "tooluse/io/fit_json.hpp"
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/perception/types.hpp"

namespace tooluse::perception {

inline nlohmann::json to_json(const Vector3& v) { return {v.x(), v.y(), v.z()}; }
inline nlohmann::json to_json(const Eigen::Isometry3d& T) {
  nlohmann::json out = nlohmann::json::array();
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.push_back(M(r, c));
  return out;
}
template <class T>
nlohmann::json to_json(const Feature<T>& f) {
  return {{"value", to_json(f.value)}, {"confidence", f.confidence}, {"part", f.part}};
}

inline nlohmann::json to_json(const ToolModel& model, const ToolFeatures& f) {
  nlohmann::json parts = nlohmann::json::array();
  for (std::size_t k = 0; k < model.parts.size(); ++k) {
    const ToolPart& p = model.parts[k];
    parts.push_back({{"points", p.points.size()},
                     {"extent", to_json(p.extent)},
                     {"shape", p.shape},
                     {"scores", {{"handle", p.handle_score}, {"scrape", p.scrape_score}, {"scoop", p.scoop_score}, {"cut", p.cut_score}}}});
  }
  nlohmann::json out = {{"task", std::string(to_string(f.task))},
                        {"usable", f.usable},
                        {"task_score", f.task_score},
                        {"handle_part", f.handle_part},
                        {"action_part", f.action_part},
                        {"grasp_point", to_json(f.grasp_point)},
                        {"grasp_frame", to_json(f.grasp_frame)},
                        {"tip", to_json(f.tip)},
                        {"heel", to_json(f.heel)},
                        {"action_centre", to_json(f.action_centre)},
                        {"major_axis", to_json(f.major_axis)},
                        {"tool_T_task", to_json(f.tool_T_task)},
                        {"segmentation", model.segmentation},
                        {"end_teeth", model.end_teeth},
                        {"parts", parts}};
  if (!f.usable) out["reason"] = f.reason;
  if (f.task == Task::cut) {
    out["blade_point"] = to_json(f.blade_point);
    out["blade_direction"] = to_json(f.blade_direction);
    out["edge_down"] = to_json(f.edge_down);
    out["full_edge_end"] = to_json(f.full_edge_end);
  }
  if (f.task == Task::scrape) out["face_normal"] = to_json(f.face_normal);
  if (f.task == Task::scoop) out["scoop_up"] = to_json(f.scoop_up);
  return out;
}

inline nlohmann::json to_json(const ContainerModel& m, const std::optional<Vector3>& query = std::nullopt) {
  const Rim& r = m.rim;
  nlohmann::json out = {{"opening_axis", to_json(r.normal)},
                        {"rim_centre", to_json(r.centre)},
                        {"rim_radius", r.radius()},
                        {"rim", {{"a", r.a}, {"b", r.b}, {"exponent", r.exponent}, {"major_direction", to_json(r.major_direction)},
                                 {"circle", r.circle}, {"rms", r.rms}, {"points", r.points}, {"coverage", r.coverage}}},
                        {"depth", m.depth},
                        {"depth_confidence", m.depth_confidence},
                        {"bottom", to_json(m.bottom)},
                        {"volume", m.cavity.volume}};
  if (m.shape) out["shape"] = m.shape->model;
  if (query) {
    out["query"] = to_json(*query);
    out["edge_point"] = to_json(edge_point(m, *query));
  }
  return out;
}

}  // namespace tooluse::perception

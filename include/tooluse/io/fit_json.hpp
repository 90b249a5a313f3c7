#pragma once
// JSON for superquadric fits (the format `tooluse fit --json` prints).
#include <nlohmann/json.hpp>

#include "tooluse/superquadric/model.hpp"

namespace tooluse::superquadric {

/// {"model", "scale", "exponents", "taper", "bend", "world_T_shape" (16, row-major)}; absent
/// deformations are zeros.
inline nlohmann::json to_json(const SuperquadricModel& m) {
  nlohmann::json pose = nlohmann::json::array();
  const Eigen::Matrix4d T = m.world_T_shape.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) pose.push_back(T(r, c));
  return {{"model", std::string(to_string(m.kind))},
          {"scale", {m.scale.x(), m.scale.y(), m.scale.z()}},
          {"exponents", {m.e1, m.e2}},
          {"taper", {m.taper_x, m.taper_y}},
          {"bend", {m.bend_curvature, m.bend_angle}},
          {"world_T_shape", pose}};
}

}  // namespace tooluse::superquadric

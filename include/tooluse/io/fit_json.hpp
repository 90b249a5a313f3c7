#pragma once
// JSON for superquadric models and fits (the format `tooluse fit --json` prints), through
// nlohmann's to_json / from_json: `nlohmann::json j = model;` and `j.get<SuperquadricModel>()`.
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <string>

#include "tooluse/core/error.hpp"
#include "tooluse/superquadric/fit_options.hpp"
#include "tooluse/superquadric/model.hpp"

namespace tooluse::superquadric {

/// {"model", "scale", "exponents", "taper", "bend", "world_T_shape" (16, row-major)}; absent
/// deformations are zeros.
inline void to_json(nlohmann::json& j, const SuperquadricModel& m) {
  nlohmann::json pose = nlohmann::json::array();
  const Eigen::Matrix4d T = m.world_T_shape.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) pose.push_back(T(r, c));
  j = {{"model", std::string(to_string(m.kind))},
       {"scale", {m.scale.x(), m.scale.y(), m.scale.z()}},
       {"exponents", {m.e1, m.e2}},
       {"taper", {m.taper_x, m.taper_y}},
       {"bend", {m.bend_curvature, m.bend_angle}},
       {"world_T_shape", pose}};
}

namespace detail {
/// The `count` finite numbers under `key`, or an error naming the key.
template <std::size_t count>
std::array<double, count> json_numbers(const nlohmann::json& j, const char* key) {
  if (!j.contains(key)) throw Error(std::string("superquadric JSON has no '") + key + "'");
  const nlohmann::json& v = j.at(key);
  if (!v.is_array() || v.size() != count) throw Error(std::string("superquadric JSON '") + key + "' must be " + std::to_string(count) + " numbers");
  std::array<double, count> out{};
  for (std::size_t k = 0; k < count; ++k) {
    if (!v[k].is_number()) throw Error(std::string("superquadric JSON '") + key + "' holds a value that is not a number");
    out[k] = v[k].get<double>();
    if (!std::isfinite(out[k])) throw Error(std::string("superquadric JSON '") + key + "' holds a value that is not finite");
  }
  return out;
}
}  // namespace detail

/// Reads what to_json wrote; an unknown model, a missing or malformed field, a scale that is not
/// positive, exponents outside (0, 2] or a pose that is not a rigid transform are refused by name.
inline void from_json(const nlohmann::json& j, SuperquadricModel& m) {
  if (!j.is_object()) throw Error("superquadric JSON must be an object");
  if (!j.contains("model") || !j.at("model").is_string()) throw Error("superquadric JSON has no 'model' name");
  const std::string name = j.at("model").get<std::string>();
  bool known = false;
  for (ModelKind kind : {ModelKind::superellipsoid, ModelKind::superparaboloid, ModelKind::tapered_superellipsoid, ModelKind::bent_superellipsoid})
    if (to_string(kind) == name) {
      m.kind = kind;
      known = true;
    }
  if (!known) throw Error("superquadric JSON names an unknown model '" + name + "'");
  const auto scale = detail::json_numbers<3>(j, "scale");
  const auto exponents = detail::json_numbers<2>(j, "exponents");
  const auto taper = detail::json_numbers<2>(j, "taper");
  const auto bend = detail::json_numbers<2>(j, "bend");
  const auto pose = detail::json_numbers<16>(j, "world_T_shape");
  for (double a : scale)
    if (!(a > 0)) throw Error("superquadric JSON 'scale' must be positive");
  for (double e : exponents)
    if (!(e > 0 && e <= 2)) throw Error("superquadric JSON 'exponents' must lie in (0, 2]");
  m.scale = Eigen::Vector3d(scale[0], scale[1], scale[2]);
  m.e1 = exponents[0];
  m.e2 = exponents[1];
  m.taper_x = taper[0];
  m.taper_y = taper[1];
  m.bend_curvature = bend[0];
  m.bend_angle = bend[1];
  const Eigen::Matrix4d T = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(pose.data());
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const bool rigid = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0 &&
                     T.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1));
  if (!rigid) throw Error("superquadric JSON 'world_T_shape' is not a rigid transform");
  m.world_T_shape.matrix() = T;
}

/// The model's fields and the fit's statistics: "rms_radial", "inlier_ratio", "iterations",
/// "time_ms", "status" ("converged" or "iteration_limit").
inline void to_json(nlohmann::json& j, const FitResult& r) {
  to_json(j, r.model);
  j["rms_radial"] = r.residuals.rms_radial;
  j["inlier_ratio"] = r.residuals.inlier_ratio;
  j["iterations"] = r.iterations;
  j["time_ms"] = r.time_ms;
  j["status"] = r.status == FitStatus::converged ? "converged" : "iteration_limit";
}

}  // namespace tooluse::superquadric

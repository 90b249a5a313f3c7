#pragma once
// Pictures of perceived features: the cloud coloured by part, the fitted superquadrics, and the
// features as large dots, from two views side by side (face-on and edge-on).
#include <array>
#include <string>
#include <vector>

#include "tooluse/io/picture.hpp"
#include "tooluse/perception/container_queries.hpp"
#include "tooluse/perception/types.hpp"
#include "tooluse/superquadric/sampling.hpp"

namespace tooluse::perception {

struct Marker {
  Vector3 point;
  Rgb colour;
};

namespace detail {
inline const std::array<Rgb, 6>& part_colours() {
  static const std::array<Rgb, 6> colours{{{70, 110, 200}, {230, 150, 40}, {90, 170, 90}, {190, 80, 160}, {120, 120, 120}, {200, 60, 60}}};
  return colours;
}
/// Two orthographic views side by side in one PNG: the cloud coloured by part seen along
/// `view_a`, the fitted shapes (or the cloud again, when there are none) along `view_b`; the
/// markers on top of both.
inline void two_views(const std::string& path, const Points3& points, const std::vector<int>& labels,
                      const std::vector<TriangleMesh>& shapes, const std::vector<Marker>& markers, const Vector3& view_a,
                      const Vector3& up_a, const Vector3& view_b, const Vector3& up_b) {
  const int W = 480, H = 480;
  const Vector3 lo = points.rowwise().minCoeff(), hi = points.rowwise().maxCoeff();
  std::vector<unsigned char> image(static_cast<std::size_t>(2 * W * H * 3), 255);
  const Vector3 views[2] = {view_a, view_b}, ups[2] = {up_a, up_b};
  for (int v = 0; v < 2; ++v) {
    Picture picture(W, H, views[v], ups[v], lo, hi);
    if (v == 1 && !shapes.empty()) {
      for (std::size_t k = 0; k < shapes.size(); ++k) picture.draw_mesh(shapes[k], part_colours()[k % part_colours().size()]);
    } else {
      for (Eigen::Index i = 0; i < points.cols(); ++i) {
        const int l = labels.empty() ? 0 : labels[static_cast<std::size_t>(i)];
        picture.draw_points(points.col(i), part_colours()[static_cast<std::size_t>(l) % part_colours().size()], 1);
      }
    }
    for (const auto& m : markers) {
      picture.draw_points(m.point, {0, 0, 0}, 6, true);
      picture.draw_points(m.point, m.colour, 4, true);
    }
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const Rgb px = picture.pixel(x, y);
        for (int c = 0; c < 3; ++c) image[static_cast<std::size_t>(3 * (y * 2 * W + v * W + x) + c)] = px[static_cast<std::size_t>(c)];
      }
  }
  if (stbi_write_png(path.c_str(), 2 * W, H, 3, image.data(), 3 * 2 * W) == 0) throw Error("cannot write picture '" + path + "'");
}
inline std::vector<Marker> axis_markers(const Vector3& from, const Vector3& direction, double length, Rgb colour) {
  std::vector<Marker> out;
  for (int k = 1; k <= 6; ++k) out.push_back({from + direction * (length * k / 6.0), colour});
  return out;
}
}  // namespace detail

/// Grasp (blue), tip (red), heel (orange), action centre (green), blade point (magenta), the
/// task frame's up axis (a dotted green line).
inline void draw_tool_features(const std::string& path, const ToolModel& model, const ToolFeatures& f) {
  std::vector<TriangleMesh> shapes;
  for (const auto& p : model.parts)
    superquadric::visit(p.shape, [&](const auto& posed) { shapes.push_back(superquadric::triangle_mesh(posed, 16, 32)); });
  std::vector<Marker> markers{{f.grasp_point.value, {40, 80, 230}}, {f.tip.value, {220, 30, 30}}, {f.heel.value, {250, 150, 0}},
                              {f.action_centre.value, {30, 170, 60}}};
  if (f.task == Task::cut) markers.push_back({f.blade_point.value, {200, 0, 200}});
  const auto up = detail::axis_markers(f.tool_T_task.value.translation(), f.tool_T_task.value.linear().col(2), 0.1 * model.diagonal, {30, 170, 60});
  markers.insert(markers.end(), up.begin(), up.end());
  // Face-on (along the tool's thinnest axis) for the parts, obliquely for the fitted shapes.
  const Eigen::Matrix3d& A = model.axes.axes;
  detail::two_views(path, model.points, model.labels, shapes, markers, -A.col(2), A.col(1), -(A.col(1) + A.col(2)).normalized(), A.col(2));
}

/// Rim points (the fitted superellipse, red), aperture centre (green), inner bottom (orange),
/// and an edge point (magenta) when a query is given.
inline void draw_container_features(const std::string& path, const ContainerModel& m, const std::optional<Vector3>& query = std::nullopt) {
  std::vector<Marker> markers;
  for (int k = 0; k < 48; ++k) markers.push_back({m.rim.at(2 * 3.14159265358979 * k / 48), {220, 30, 30}});
  markers.push_back({m.rim.centre, {30, 170, 60}});
  markers.push_back({m.bottom, {250, 150, 0}});
  if (query) markers.push_back({edge_point(m, *query), {200, 0, 200}});
  const Vector3 up = m.rim.normal, side = up.unitOrthogonal();
  detail::two_views(path, m.points, {}, {}, markers, -up, side, side, up);
}

}  // namespace tooluse::perception

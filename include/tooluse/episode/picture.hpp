#pragma once
// Pictures of an episode: the scene at the end of every phase (two views: from the robot's right
// and from the front, above the table) and the goal distance over time with the phases marked.
#include <filesystem>
#include <string>
#include <vector>

#include "tooluse/episode/scene.hpp"
#include "tooluse/geometry/primitives.hpp"
#include "tooluse/io/picture.hpp"
#include "tooluse/io/plot.hpp"

namespace tooluse::episode {

namespace detail {
inline std::string file_safe(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}
inline Points3 to_points(const std::vector<Vector3>& v) {
  Points3 p(3, static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) p.col(static_cast<Eigen::Index>(i)) = v[i];
  return p;
}

/// Draws one snapshot into a picture (the table, the container, the material, the tool, the arm).
inline void draw_snapshot(Picture& picture, const EpisodeResult& r, const SceneSnapshot& shot,
                          const TriangleMesh& tool_mesh, const TriangleMesh* container_mesh) {
  if (r.table_size.minCoeff() > 0) {
    const Vector3 centre = r.table_top_centre - Vector3(0, 0, 0.5 * r.table_size.z());
    picture.draw_mesh(transformed(make_box(r.table_size), Eigen::Affine3d(Eigen::Translation3d(centre))), {205, 185, 150});
  }
  if (container_mesh) picture.draw_mesh(transformed(*container_mesh, Eigen::Affine3d(r.world_T_container.matrix())), {150, 170, 200});
  const Rgb material = r.task == "scrape" ? Rgb{250, 215, 60} : r.task == "scoop" ? Rgb{200, 120, 50} : Rgb{220, 160, 110};
  if (!shot.material.empty()) picture.draw_spheres(to_points(shot.material), std::max(r.material_radius, 0.004), material);
  picture.draw_mesh(transformed(tool_mesh, Eigen::Affine3d(shot.world_T_tool.matrix())), {90, 90, 100});
  for (std::size_t k = 1; k < shot.arm.size(); ++k) picture.draw_rod(shot.arm[k - 1], shot.arm[k], 0.03, {170, 170, 175});
}
}  // namespace detail

/// One PNG per snapshot in `dir` (`NN_phase.png`); returns their paths.
inline std::vector<std::string> save_phase_pictures(const std::string& dir, const EpisodeResult& r,
                                                    const TriangleMesh& tool_mesh, const TriangleMesh* container_mesh = nullptr) {
  std::filesystem::create_directories(dir);
  // frame the work space: where the material and the tool were, over the whole episode; material
  // spilled off the table (falling past its top or beyond its edges) is drawn but not framed,
  // else one lost grain shrinks the scene to a speck
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  const bool table_known = r.table_size.minCoeff() > 0;
  const Vector3 table_lo = r.table_top_centre - 0.5 * Vector3(r.table_size.x(), r.table_size.y(), 0) - Vector3(0.1, 0.1, 0.05);
  const Vector3 table_hi = r.table_top_centre + 0.5 * Vector3(r.table_size.x(), r.table_size.y(), 0) + Vector3(0.1, 0.1, 1.0);
  for (const auto& shot : r.snapshots) {
    for (const auto& m : shot.material)
      if (!table_known || ((m - table_lo).minCoeff() >= 0 && (table_hi - m).minCoeff() >= 0)) lo = lo.cwiseMin(m), hi = hi.cwiseMax(m);
    const Vector3 t = shot.world_T_tool.translation();
    lo = lo.cwiseMin(t), hi = hi.cwiseMax(t);
  }
  if (container_mesh && container_mesh->vertices.cols() > 0) {
    const Points3 v = r.world_T_container * container_mesh->vertices;
    lo = lo.cwiseMin(v.rowwise().minCoeff()), hi = hi.cwiseMax(v.rowwise().maxCoeff());
  }
  if (!lo.allFinite()) return {};
  lo -= Vector3::Constant(0.08), hi += Vector3::Constant(0.08);
  std::vector<std::string> paths;
  const int W = 520, H = 440;
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const auto& shot = r.snapshots[k];
    io::detail::CairoCanvas canvas(2 * W, H + 36);
    const Vector3 views[2] = {Vector3(0, 1, -0.25), Vector3(-1, 0.35, -0.6)};
    for (int v = 0; v < 2; ++v) {
      Picture picture(W, H, views[v], Vector3::UnitZ(), lo, hi, {245, 245, 245});
      detail::draw_snapshot(picture, r, shot, tool_mesh, container_mesh);
      unsigned char* data = cairo_image_surface_get_data(canvas.surface.get());
      const int stride = cairo_image_surface_get_stride(canvas.surface.get());
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          const Rgb p = picture.pixel(x, y);
          unsigned char* px = data + (y + 36) * stride + 4 * (v * W + x);
          px[0] = p[2], px[1] = p[1], px[2] = p[0], px[3] = 255;  // Cairo's RGB24 is BGRx in memory
        }
      cairo_surface_mark_dirty(canvas.surface.get());
    }
    canvas.colour({0, 0, 0});
    char title[200];
    std::snprintf(title, sizeof title, "%s: %s with %s  -  end of '%s' at %.2f s", r.task.c_str(), r.tool.c_str(),
                  r.container.c_str(), shot.phase.c_str(), shot.time);
    canvas.text(10, 24, title, 15);
    canvas.text(2 * W - 10.0, 24, "left: from the right   right: from the front", 12, 1.0);
    char name[64];
    std::snprintf(name, sizeof name, "%02d_%s.png", static_cast<int>(k + 1), detail::file_safe(shot.phase).c_str());
    paths.push_back((std::filesystem::path(dir) / name).string());
    canvas.save(paths.back());
  }
  return paths;
}

/// The goal distance of the running phase at every control tick, phases marked where they start.
inline void save_error_plot(const std::string& path, const EpisodeResult& r) {
  io::LinePlot plot;
  plot.title = r.task + ": " + r.tool + " with " + r.container + " - distance to the phase's goal";
  plot.x_label = "time (s)";
  plot.y_label = "distance of the tool point to its goal (m)";
  io::Series s{"goal distance", r.error_times, r.goal_distances, {0.15, 0.35, 0.75}};
  plot.series.push_back(std::move(s));
  for (const auto& p : r.phases) plot.markers.push_back({p.start_time, p.name + (p.reached ? "" : " (" + p.reason + ")")});
  if (r.position_tolerance > 0) plot.levels.push_back({r.position_tolerance, "dead band per axis"});
  io::save_png(plot, path);
}

}  // namespace tooluse::episode

#pragma once
// Pictures without a display: a small orthographic software renderer (points as discs, meshes as
// shaded triangles with a depth buffer) that writes PNG through stb_image_write.
#include <stb/stb_image_write.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/geometry/mesh.hpp"

namespace tooluse {

using Rgb = std::array<unsigned char, 3>;

/// An orthographic view: looks along `view_direction` with `up` towards the top of the picture,
/// framing the box [low, high] given in world coordinates.
class Picture {
 public:
  Picture(int width, int height, const Eigen::Vector3d& view_direction, const Eigen::Vector3d& up,
          const Eigen::Vector3d& low, const Eigen::Vector3d& high, Rgb background = {255, 255, 255})
      : width_(width), height_(height), pixels_(static_cast<std::size_t>(3 * width * height)),
        depth_(static_cast<std::size_t>(width * height), std::numeric_limits<double>::infinity()) {
    if (width <= 0 || height <= 0) throw Error("picture size must be positive");
    for (std::size_t i = 0; i < pixels_.size(); ++i) pixels_[i] = background[i % 3];
    const Eigen::Vector3d forward = view_direction.normalized();
    const Eigen::Vector3d right = forward.cross(up).normalized();
    camera_R_world_.row(0) = right.transpose();
    camera_R_world_.row(1) = right.cross(forward).transpose();
    camera_R_world_.row(2) = forward.transpose();
    centre_ = 0.5 * (low + high);
    const double radius = std::max(0.5 * (high - low).norm(), 1e-9);
    pixels_per_metre_ = 0.95 * std::min(width, height) / (2.0 * radius);
  }

  /// Discs at the points; `on_top` draws them over everything drawn so far (markers).
  void draw_points(const Points3& points, Rgb colour, int radius_px = 2, bool on_top = false) {
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const Eigen::Vector3d c = project(points.col(i));
      const double depth = on_top ? -std::numeric_limits<double>::infinity() : c.z() - 1e-6;
      for (int dy = -radius_px; dy <= radius_px; ++dy)
        for (int dx = -radius_px; dx <= radius_px; ++dx)
          if (dx * dx + dy * dy <= radius_px * radius_px) plot(static_cast<int>(c.x()) + dx, static_cast<int>(c.y()) + dy, depth, colour, on_top);
    }
  }

  /// Shaded balls of `radius` metres, hidden where something nearer was drawn.
  void draw_spheres(const Points3& centres, double radius, Rgb colour) {
    const double r_px = std::max(radius * pixels_per_metre_, 1.0);
    const int reach = static_cast<int>(std::ceil(r_px));
    for (Eigen::Index i = 0; i < centres.cols(); ++i) {
      const Eigen::Vector3d c = project(centres.col(i));
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const double d2 = (dx * dx + dy * dy) / (r_px * r_px);
          if (d2 > 1.0) continue;
          const double h = std::sqrt(1.0 - d2), light = 0.35 + 0.65 * h;
          const Rgb shaded = {static_cast<unsigned char>(colour[0] * light), static_cast<unsigned char>(colour[1] * light),
                              static_cast<unsigned char>(colour[2] * light)};
          plot(static_cast<int>(c.x()) + dx, static_cast<int>(c.y()) + dy, c.z() - radius * h, shaded);
        }
    }
  }
  /// A rod from a to b, `radius` metres thick (a robot link in a sketch).
  void draw_rod(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, Rgb colour) {
    const int n = std::clamp(static_cast<int>(std::ceil((b - a).norm() / (0.5 * radius))), 1, 10000);
    Points3 centres(3, n + 1);
    for (int k = 0; k <= n; ++k) centres.col(k) = a + (b - a) * (double(k) / n);
    draw_spheres(centres, radius, colour);
  }
  double pixels_per_metre() const { return pixels_per_metre_; }

  /// Flat-shaded triangles lit from the viewer.
  void draw_mesh(const TriangleMesh& mesh, Rgb colour) {
    for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
      const Eigen::Vector3d a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)),
                            c = mesh.vertices.col(mesh.faces(2, f));
      const Eigen::Vector3d normal = (b - a).cross(c - a);
      if (normal.squaredNorm() == 0.0) continue;
      const double light = 0.35 + 0.65 * std::abs(normal.normalized().dot(camera_R_world_.row(2).transpose()));
      const Rgb shaded = {static_cast<unsigned char>(colour[0] * light), static_cast<unsigned char>(colour[1] * light),
                          static_cast<unsigned char>(colour[2] * light)};
      fill_triangle(project(a), project(b), project(c), shaded);
    }
  }

  void save_png(const std::string& path) const {
    if (stbi_write_png(path.c_str(), width_, height_, 3, pixels_.data(), 3 * width_) == 0) {
      throw Error("cannot write picture '" + path + "'");
    }
  }

  int width() const { return width_; }
  int height() const { return height_; }
  Rgb pixel(int x, int y) const {
    const std::size_t i = static_cast<std::size_t>(3 * (y * width_ + x));
    return {pixels_[i], pixels_[i + 1], pixels_[i + 2]};
  }

 private:
  // Pixel x, pixel y (down), depth.
  Eigen::Vector3d project(const Eigen::Vector3d& world_p) const {
    const Eigen::Vector3d c = camera_R_world_ * (world_p - centre_);
    return {0.5 * width_ + pixels_per_metre_ * c.x(), 0.5 * height_ - pixels_per_metre_ * c.y(), c.z()};
  }
  void plot(int x, int y, double depth, Rgb colour, bool always = false) {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    const std::size_t i = static_cast<std::size_t>(y * width_ + x);
    if (depth >= depth_[i] && !always) return;
    depth_[i] = depth;
    for (int k = 0; k < 3; ++k) pixels_[3 * i + static_cast<std::size_t>(k)] = colour[static_cast<std::size_t>(k)];
  }
  void fill_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, Rgb colour) {
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(area) < 1e-12) return;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((b.x() - px) * (c.y() - py) - (c.x() - px) * (b.y() - py)) / area;
        const double w1 = ((c.x() - px) * (a.y() - py) - (a.x() - px) * (c.y() - py)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        plot(x, y, w0 * a.z() + w1 * b.z() + w2 * c.z(), colour);
      }
    }
  }

  int width_, height_;
  std::vector<unsigned char> pixels_;
  std::vector<double> depth_;
  Eigen::Matrix3d camera_R_world_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  double pixels_per_metre_ = 1.0;
};

}  // namespace tooluse

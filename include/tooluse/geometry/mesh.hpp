#pragma once
// Triangle meshes: the shape exchange format for pictures, export and area-uniform sampling.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/core/random.hpp"
#include "tooluse/geometry/points.hpp"

namespace tooluse {

struct TriangleMesh {
  Points3 vertices;        ///< 3 x V
  Eigen::Matrix3Xi faces;  ///< 3 x F vertex indices, counter-clockwise seen from outside

  double area() const {
    double total = 0.0;
    for (Eigen::Index f = 0; f < faces.cols(); ++f) total += triangle_area(f);
    return total;
  }
  double triangle_area(Eigen::Index f) const {
    const Vector3 a = vertices.col(faces(0, f)), b = vertices.col(faces(1, f)), c = vertices.col(faces(2, f));
    return 0.5 * (b - a).cross(c - a).norm();
  }
};

/// `count` points uniformly distributed over the surface area (deterministic for a seed).
inline Points3 sample_surface(const TriangleMesh& mesh, Eigen::Index count, std::uint64_t seed) {
  if (mesh.faces.cols() == 0) throw Error("cannot sample a mesh without faces");
  std::vector<double> cumulative(static_cast<std::size_t>(mesh.faces.cols()));
  double total = 0.0;
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    total += mesh.triangle_area(f);
    cumulative[static_cast<std::size_t>(f)] = total;
  }
  if (!(total > 0.0)) throw Error("cannot sample a mesh of zero area");
  Rng rng(seed);
  Points3 out(3, count);
  for (Eigen::Index i = 0; i < count; ++i) {
    const double pick = rng.uniform() * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
    const Eigen::Index f = std::min<Eigen::Index>(it - cumulative.begin(), mesh.faces.cols() - 1);
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Vector3 a = mesh.vertices.col(mesh.faces(0, f));
    out.col(i) = a + u * (mesh.vertices.col(mesh.faces(1, f)) - a) + v * (mesh.vertices.col(mesh.faces(2, f)) - a);
  }
  return out;
}

/// Mass, centre of mass and inertia (about the centre, mesh axes) of a closed mesh of uniform
/// density, by signed tetrahedra from the origin (exact for closed, consistently wound meshes).
struct MassProperties {
  double volume = 0;
  double mass = 0;
  Vector3 centre = Vector3::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

inline MassProperties mass_properties(const TriangleMesh& mesh, double density) {
  if (!(density > 0) || !std::isfinite(density)) throw Error("density must be positive");
  if (mesh.faces.cols() == 0) throw Error("mass properties of a mesh without faces");
  double volume = 0;
  Vector3 first = Vector3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // ∫ x xᵀ dV
  for (Eigen::Index f = 0; f < mesh.faces.cols(); ++f) {
    const Vector3 a = mesh.vertices.col(mesh.faces(0, f)), b = mesh.vertices.col(mesh.faces(1, f)),
                  c = mesh.vertices.col(mesh.faces(2, f));
    const double v = a.dot(b.cross(c)) / 6.0;  // signed volume of (0, a, b, c)
    volume += v;
    first += v * (a + b + c) / 4.0;
    // ∫ x xᵀ over the tetrahedron (0, a, b, c) = v/20 (Σ p pᵀ + (Σ p)(Σ p)ᵀ) over its vertices
    const Vector3 s = a + b + c;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(std::abs(volume) > 1e-15)) throw Error("mesh encloses no volume (open or flat?)");
  if (volume < 0) {  // wound inside out: the same solid
    volume = -volume;
    first = -first;
    second = -second;
  }
  MassProperties m;
  m.volume = volume;
  m.mass = density * volume;
  m.centre = first / volume;
  const Eigen::Matrix3d central = density * (second - volume * m.centre * m.centre.transpose());
  m.inertia = Eigen::Matrix3d::Identity() * central.trace() - central;
  return m;
}

/// Writes an ASCII PLY with vertices and faces (faces omitted when the mesh has none).
inline void write_ply(const std::string& path, const Points3& vertices, const Eigen::Matrix3Xi& faces = {}) {
  std::ofstream out(path);
  if (!out) throw Error("cannot open '" + path + "' for writing");
  out << "ply\nformat ascii 1.0\nelement vertex " << vertices.cols()
      << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (faces.cols() > 0) out << "element face " << faces.cols() << "\nproperty list uchar int vertex_indices\n";
  out << "end_header\n";
  out.precision(9);
  for (Eigen::Index i = 0; i < vertices.cols(); ++i)
    out << vertices(0, i) << ' ' << vertices(1, i) << ' ' << vertices(2, i) << '\n';
  for (Eigen::Index f = 0; f < faces.cols(); ++f)
    out << "3 " << faces(0, f) << ' ' << faces(1, f) << ' ' << faces(2, f) << '\n';
  if (!out) throw Error("failed while writing '" + path + "'");
}

inline void write_ply(const std::string& path, const TriangleMesh& mesh) { write_ply(path, mesh.vertices, mesh.faces); }

}  // namespace tooluse

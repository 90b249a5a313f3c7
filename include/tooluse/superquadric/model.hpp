#pragma once
// A fitted superquadric as plain data (what a fit returns, what JSON holds), and the bridge back
// to the typed shapes: visit(model, f) calls f with the matching Posed<...> shape.
#include <Eigen/Geometry>

#include "tooluse/core/error.hpp"
#include "tooluse/superquadric/residuals.hpp"
#include "tooluse/superquadric/shapes.hpp"

namespace tooluse::superquadric {

struct SuperquadricModel {
  ModelKind kind = ModelKind::superellipsoid;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< a1 a2 a3 (metres)
  double e1 = 1.0;                                  ///< exponent along z
  double e2 = 1.0;                                  ///< exponent in the xy plane
  double taper_x = 0.0, taper_y = 0.0;              ///< tapered_superellipsoid only
  double bend_curvature = 0.0, bend_angle = 0.0;    ///< bent_superellipsoid only (1/m, rad)
  Eigen::Isometry3d world_T_shape = Eigen::Isometry3d::Identity();

  /// The shape-parameter block in the layout of the kind's Model (see residuals.hpp).
  Eigen::Matrix<double, 7, 1> shape_parameters() const {
    Eigen::Matrix<double, 7, 1> p;
    p << scale, e1, e2, 0.0, 0.0;
    if (kind == ModelKind::tapered_superellipsoid) p.tail<2>() << taper_x, taper_y;
    if (kind == ModelKind::bent_superellipsoid) p.tail<2>() << bend_curvature, bend_angle;
    return p;
  }
};

/// Calls f(const Posed<Shape>&) with the typed shape behind `model`.
template <class F>
decltype(auto) visit(const SuperquadricModel& model, F&& f) {
  const Eigen::Matrix<double, 7, 1> p = model.shape_parameters();
  auto posed = [&](auto shape) {
    return Posed<decltype(shape)>{shape, model.world_T_shape};
  };
  switch (model.kind) {
    case ModelKind::superparaboloid: return f(posed(SuperparaboloidModel::make(p.data())));
    case ModelKind::tapered_superellipsoid: return f(posed(TaperedSuperellipsoidModel::make(p.data())));
    case ModelKind::bent_superellipsoid: return f(posed(BentSuperellipsoidModel::make(p.data())));
    case ModelKind::superellipsoid: break;
  }
  return f(posed(SuperellipsoidModel::make(p.data())));
}

/// Signed radial distance (metres, > 0 outside) of a world point to the model's surface.
inline double radial_distance(const SuperquadricModel& model, const Eigen::Vector3d& world_p) {
  return visit(model, [&](const auto& posed) { return posed.radial_distance(world_p); });
}

}  // namespace tooluse::superquadric

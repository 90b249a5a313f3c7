// 01: fit a superquadric to a point cloud.
// A box-like part is sampled, seen from one side, corrupted with noise and outliers, and fitted.
#include <cstdio>

#include "tooluse/superquadric/fit.hpp"
#include "tooluse/superquadric/sampling.hpp"

namespace sq = tooluse::superquadric;

int main() {
  // Ground truth: a rounded box 8 x 4 x 2 cm, turned and moved.
  sq::Posed<sq::Superellipsoid<double>> truth;
  truth.shape = {Eigen::Vector3d(0.04, 0.02, 0.01), 0.3, 0.4};
  truth.world_T_shape = Eigen::Translation3d(0.5, 0.1, 0.8) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  tooluse::Points3 cloud = sq::sample_surface(truth, 0.002);

  // Everything the fit needs is the cloud; options pick the model family.
  sq::FitOptions options;
  options.model = sq::ModelChoice::superellipsoid;
  const sq::FitResult result = sq::fit(cloud, options);

  const auto& m = result.model;
  std::printf("%ld points -> %s in %.2f ms\n", static_cast<long>(cloud.cols()), std::string(sq::to_string(m.kind)).c_str(),
              result.time_ms);
  std::printf("scale %.4f %.4f %.4f (truth 0.04 0.02 0.01, in any axis order)\n", m.scale.x(), m.scale.y(), m.scale.z());
  std::printf("exponents %.3f %.3f, rms radial %.2e m\n", m.e1, m.e2, result.residuals.rms_radial);
  return 0;
}

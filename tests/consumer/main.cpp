#include <cmath>
#include <cstdio>

#include <tooluse/superquadric/fit.hpp>
#include <tooluse/superquadric/sampling.hpp>

int main() {
  std::printf("consumer built by %s\n", __VERSION__);
  namespace sq = tooluse::superquadric;
  const sq::Superellipsoid<double> box{Eigen::Vector3d(0.03, 0.02, 0.01), 0.4, 0.6};
  const sq::FitResult result = sq::fit(sq::sample_surface(box, 0.002));
  const double largest = result.model.scale.maxCoeff(), smallest = result.model.scale.minCoeff();
  std::printf("consumer: fitted %s, semi-axes from %.4f to %.4f m\n", std::string(sq::to_string(result.model.kind)).c_str(),
              smallest, largest);
  return std::abs(largest - 0.03) < 0.002 && std::abs(smallest - 0.01) < 0.002 ? 0 : 1;
}

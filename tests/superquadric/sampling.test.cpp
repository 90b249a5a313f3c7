#include "tooluse/superquadric/sampling.hpp"
#include "tooluse/superquadric/synthetic.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

namespace sq = tooluse::superquadric;
using Eigen::Vector3d;

namespace {
std::vector<double> nearest_neighbour_distances(const tooluse::Points3& p) {
  std::vector<double> out;
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    double best = 1e300;
    for (Eigen::Index j = 0; j < p.cols(); ++j)
      if (j != i) best = std::min(best, (p.col(i) - p.col(j)).squaredNorm());
    out.push_back(std::sqrt(best));
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST_CASE("sampled points lie on the surface", "[superquadric][sampling]") {
  for (const auto& shape : {sq::Superellipsoid<double>{Vector3d(1.0, 0.6, 0.8), 0.05, 0.05},
                            sq::Superellipsoid<double>{Vector3d(0.5, 1.2, 0.7), 1.0, 1.9},
                            sq::Superellipsoid<double>{Vector3d(2.0, 2.0, 2.0), 2.0, 0.3}}) {
    const tooluse::Points3 p = sq::sample_surface(shape, 0.05);
    REQUIRE(p.cols() > 100);
    for (Eigen::Index i = 0; i < p.cols(); ++i) REQUIRE(std::abs(shape.radial_distance(p.col(i))) < 1e-6);
  }
  const sq::Superparaboloid<double> bowl{Vector3d(0.1, 0.08, 0.05), 0.7, 1.0};
  const tooluse::Points3 b = sq::sample_surface(bowl, 0.005);
  for (Eigen::Index i = 0; i < b.cols(); ++i) REQUIRE(std::abs(bowl.level(b.col(i))) < 1e-6 * bowl.scale.z());  // chords of a 4096-point trace
  CHECK(b.row(2).maxCoeff() == Approx(0.05));
}

TEST_CASE("spacing is near the requested arc length, also on box-like shapes", "[superquadric][sampling]") {
  // equal-angle sampling would crowd a box with e = 0.05 into its edges; equal arc length does not
  for (const auto& shape : {sq::Superellipsoid<double>{Vector3d(1.0, 1.0, 1.0), 1.0, 1.0},
                            sq::Superellipsoid<double>{Vector3d(1.0, 0.6, 0.8), 0.05, 0.05}}) {
    const double arc = 0.1;
    const auto nn = nearest_neighbour_distances(sq::sample_surface(shape, arc));
    const double median = nn[nn.size() / 2];
    CHECK(median == Approx(arc).epsilon(0.35));
    CHECK(nn[nn.size() * 9 / 10] < 1.6 * arc);  // no large holes
  }
}

TEST_CASE("meshes approximate the surface", "[superquadric][sampling]") {
  const sq::Superellipsoid<double> sphere{Vector3d(1, 1, 1), 1.0, 1.0};
  const tooluse::TriangleMesh mesh = sq::triangle_mesh(sphere, 64, 128);
  CHECK(mesh.area() == Approx(4.0 * std::numbers::pi).epsilon(0.01));
  const sq::Superellipsoid<double> box{Vector3d(1, 2, 3), 0.05, 0.05};
  CHECK(sq::triangle_mesh(box, 128, 256).area() == Approx(2 * (2 * 4 + 2 * 6 + 4 * 6)).epsilon(0.03));
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i) REQUIRE(std::abs(sphere.radial_distance(mesh.vertices.col(i))) < 1e-9);
  // posed meshes move with the pose
  sq::Posed<sq::Superellipsoid<double>> posed{sphere, Eigen::Isometry3d(Eigen::Translation3d(1, 2, 3))};
  CHECK((sq::triangle_mesh(posed).vertices.rowwise().mean() - Vector3d(1, 2, 3)).norm() < 1e-9);
  CHECK_THROWS_WITH(sq::triangle_mesh(sphere, 1, 2), Catch::Contains("at least"));
}

TEST_CASE("grid thinning keeps each occupied cell's centroid", "[superquadric][sampling]") {
  tooluse::Points3 p(3, 5);
  // three points in cell (0, 0, 0), two in cell (1, 0, -1) of side 0.2
  p << 0.01, 0.05, 0.09, 0.21, 0.39,  //
      0.02, 0.10, 0.18, 0.01, 0.03,   //
      0.03, 0.03, 0.03, -0.10, -0.02;
  const tooluse::Points3 thinned = sq::thin_on_grid(p, 0.2);
  REQUIRE(thinned.cols() == 2);
  // in the order of the cells' indices: (0, 0, 0), then (1, 0, -1)
  CHECK((thinned.col(0) - Vector3d(0.05, 0.10, 0.03)).norm() < 1e-12);
  CHECK((thinned.col(1) - Vector3d(0.30, 0.02, -0.06)).norm() < 1e-12);
}

TEST_CASE("the recovery protocol's grid sampling stays on the surface, one point a cell", "[superquadric][sampling]") {
  const auto c = sq::make_recovery_case(sq::RecoveryCondition::complete, 7, sq::RecoverySampling::grid);
  const auto again = sq::make_recovery_case(sq::RecoveryCondition::complete, 7, sq::RecoverySampling::grid);
  CHECK(c.cloud == again.cloud);
  const sq::Superellipsoid<double> shape{c.truth.scale, c.truth.e1, c.truth.e2};
  const tooluse::Points3 local = c.truth.world_T_shape.inverse() * c.cloud;
  const tooluse::Points3 surface = sq::sample_surface(shape, 0.01);
  // A centroid is within the points' enclosing radius of one of them (their variance about it is at
  // most that radius squared), so within a cube's circumradius, 0.1 sqrt(3), of the surface; on
  // average it is off by the patch's bulge only.
  double worst = 0, total = 0;
  for (Eigen::Index i = 0; i < local.cols(); ++i) {
    const double d = std::sqrt((surface.colwise() - local.col(i)).colwise().squaredNorm().minCoeff());
    worst = std::max(worst, d);
    total += d;
  }
  CHECK(total / static_cast<double>(local.cols()) < 0.01);
  CHECK(worst < 0.1 * std::sqrt(3.0) + 0.01);
  // no two points share a cell: thinning the thinned cloud again keeps all of them
  CHECK(sq::thin_on_grid(c.cloud, 0.2).cols() == c.cloud.cols());
}

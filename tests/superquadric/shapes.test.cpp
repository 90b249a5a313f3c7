#include "tooluse/superquadric/shapes.hpp"

#include <ceres/jet.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "tooluse/core/random.hpp"
#include "tooluse/superquadric/normal.hpp"

namespace sq = tooluse::superquadric;
using Eigen::Vector3d;

namespace {
const sq::Superellipsoid<double> kBox{Vector3d(0.3, 0.2, 0.5), 0.3, 0.6};
const sq::Superellipsoid<double> kDiamond{Vector3d(1.0, 0.7, 0.4), 1.8, 1.95};
const sq::Superparaboloid<double> kBowl{Vector3d(0.08, 0.07, 0.06), 0.8, 1.1};
}  // namespace

TEST_CASE("superellipsoid surface points have F = 1 and zero radial distance", "[superquadric][shapes]") {
  for (const auto& shape : {kBox, kDiamond}) {
    for (double eta = -1.5; eta <= 1.5; eta += 0.25) {
      for (double omega = -3.1; omega <= 3.1; omega += 0.3) {
        const Vector3d p = shape.surface_point(eta, omega);
        CHECK(shape.inside_outside(p) == Approx(1.0).epsilon(1e-9));
        CHECK(shape.radial_distance(p) == Approx(0.0).margin(1e-10));
      }
    }
  }
}

TEST_CASE("radial distance is exact along rays from the centre", "[superquadric][shapes]") {
  // F(lambda p) = lambda^(2/e1) F(p): a surface point scaled by lambda is |p|(lambda - 1) away.
  const Vector3d p = kBox.surface_point(0.4, 1.1);
  for (double lambda : {0.2, 0.9, 1.0, 1.5, 10.0}) {
    CHECK(kBox.radial_distance(lambda * p) == Approx(p.norm() * (lambda - 1.0)).margin(1e-12));
  }
  // far points and sharp exponents do not overflow
  const sq::Superellipsoid<double> sharp{Vector3d(0.01, 0.01, 0.01), 0.05, 0.05};
  CHECK(std::isfinite(sharp.radial_distance(Vector3d(50.0, -30.0, 20.0))));
  CHECK(sharp.radial_distance(Vector3d(50.0, -30.0, 20.0)) > 60.0);
}

TEST_CASE("superparaboloid surface, rim and distance", "[superquadric][shapes]") {
  for (double s = 0.05; s <= 1.0; s += 0.1) {
    for (double omega = -3.0; omega <= 3.0; omega += 0.5) {
      const Vector3d p = kBowl.surface_point(s, omega);
      CHECK(kBowl.level(p) == Approx(0.0).margin(1e-12));
      CHECK(kBowl.radial_distance(p) == Approx(0.0).margin(1e-12));
    }
  }
  const Vector3d rim = kBowl.rim_point(0.3);
  CHECK(rim.z() == Approx(kBowl.scale.z()));
  // in the cavity is negative, below the surface positive
  CHECK(kBowl.radial_distance(Vector3d(0, 0, 0.03)) < 0.0);
  CHECK(kBowl.radial_distance(Vector3d(0, 0, -0.01)) == Approx(0.01).epsilon(1e-6));
  // above the rim height the overshoot counts
  CHECK(std::abs(kBowl.radial_distance(Vector3d(0.0, 0.0, 0.09))) >= 0.03 - 1e-12);
}

TEST_CASE("taper and bend invert exactly", "[superquadric][shapes]") {
  using Tapered = sq::Deformed<sq::Superellipsoid<double>, sq::Taper<double>>;
  using Bent = sq::Deformed<sq::Superellipsoid<double>, sq::Bend<double>>;
  using Both = sq::Deformed<sq::Superellipsoid<double>, sq::Taper<double>, sq::Bend<double>>;
  const Tapered tapered{kBox, {sq::Taper<double>{0.4, -0.3}}};
  const Bent bent{kBox, {sq::Bend<double>{1.2, 0.7}}};
  const Bent bent_back{kBox, {sq::Bend<double>{-0.9, 2.0}}};
  const Both both{kBox, {sq::Taper<double>{0.2, 0.1}, sq::Bend<double>{0.8, -1.0}}};
  tooluse::Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    const double z = rng.uniform(-0.5, 0.5), y = rng.uniform(-0.2, 0.2), x = rng.uniform(-0.3, 0.3);  // sequenced draws
    const Vector3d p(x, y, z);
    CHECK((tapered.to_base(tapered.from_base(p)) - p).norm() < 1e-12);
    CHECK((bent.to_base(bent.from_base(p)) - p).norm() < 1e-12);
    CHECK((bent_back.to_base(bent_back.from_base(p)) - p).norm() < 1e-12);
    CHECK((both.to_base(both.from_base(p)) - p).norm() < 1e-12);
  }
  // Deformed surface points lie on the deformed surface.
  for (double eta = -1.4; eta <= 1.4; eta += 0.4) {
    CHECK(both.inside_outside(both.surface_point(eta, 0.3)) == Approx(1.0).epsilon(1e-9));
  }
  // Bending keeps the length of the centre line: the top centre moves on a circle of radius 1/k.
  const Vector3d top = bent.from_base(Vector3d(0, 0, 0.5));
  const Vector3d centre = Vector3d(std::cos(0.7), std::sin(0.7), 0.0) / 1.2;
  CHECK((top - centre).norm() == Approx(1.0 / 1.2).epsilon(1e-12));
}

TEST_CASE("support point is the farthest surface point along a direction", "[superquadric][shapes]") {
  tooluse::Rng rng(9);
  for (const auto& shape : {kBox, kDiamond, sq::Superellipsoid<double>{Vector3d(1, 2, 3), 1.0, 1.0}}) {
    for (int trial = 0; trial < 20; ++trial) {
      const double z = rng.normal(), y = rng.normal(), x = rng.normal();  // sequenced draws
      const Vector3d d = Vector3d(x, y, z).normalized();
      const Vector3d s = shape.support_point(d);
      CHECK(shape.inside_outside(s) == Approx(1.0).epsilon(1e-6));
      double best = -1e9;
      for (double eta = -std::numbers::pi / 2; eta <= std::numbers::pi / 2; eta += 0.005)
        for (double omega = -std::numbers::pi; omega <= std::numbers::pi; omega += 0.01)
          best = std::max(best, d.dot(shape.surface_point(eta, omega)));
      CHECK(d.dot(s) >= best - 1e-4 * shape.scale.maxCoeff());
    }
  }
}

TEST_CASE("outward normals are unit, point outwards and match finite differences", "[superquadric][shapes]") {
  for (const auto& shape : {kBox, kDiamond}) {
    for (double eta = -1.2; eta <= 1.2; eta += 0.4) {
      for (double omega = -2.8; omega <= 2.8; omega += 0.7) {
        const Vector3d p = shape.surface_point(eta, omega);
        const Vector3d n = sq::outward_normal(shape, p);
        CHECK(n.norm() == Approx(1.0));
        CHECK(n.dot(p) > 0.0);  // star-shaped about the centre
        Vector3d fd;
        for (int k = 0; k < 3; ++k) {
          Vector3d h = Vector3d::Zero();
          h(k) = 1e-7;
          fd(k) = (shape.level(p + h) - shape.level(p - h)) / 2e-7;
        }
        CHECK((fd.normalized() - n).norm() < 1e-5);
      }
    }
  }
  const Vector3d bowl_bottom = sq::outward_normal(kBowl, Vector3d(0, 0, 0));
  CHECK(bowl_bottom.z() == Approx(-1.0).margin(1e-6));  // away from the cavity
}

TEMPLATE_TEST_CASE("every shape instantiates with ceres::Jet and agrees with double", "[superquadric][shapes][jet]",
                   (sq::Superellipsoid<ceres::Jet<double, 4>>), (sq::Superparaboloid<ceres::Jet<double, 4>>)) {
  using Jet = ceres::Jet<double, 4>;
  TestType shape;
  shape.scale = sq::Vec3<Jet>(Jet(0.3, 0), Jet(0.2, 1), Jet(0.5, 2));
  shape.e1 = Jet(0.7, 3);
  shape.e2 = Jet(1.3);
  const sq::Vec3<Jet> p(Jet(0.1), Jet(-0.15), Jet(0.2));
  const auto plain = shape.template cast<double>();
  // cast<double> of a Jet shape: compare values
  const Jet r = shape.radial_distance(p);
  CHECK(r.a == Approx(plain.radial_distance(Vector3d(0.1, -0.15, 0.2))));
  CHECK(r.v.allFinite());
  CHECK(std::isfinite(shape.inside_outside(p).a));
  CHECK(shape.surface_point(Jet(0.3), Jet(0.2)).x().v.allFinite());
}

TEST_CASE("deformed shapes instantiate with ceres::Jet", "[superquadric][shapes][jet]") {
  using Jet = ceres::Jet<double, 2>;
  using Shape = sq::Deformed<sq::Superellipsoid<Jet>, sq::Taper<Jet>, sq::Bend<Jet>>;
  const Shape shape{{sq::Vec3<Jet>(Jet(0.3), Jet(0.2), Jet(0.5)), Jet(0.7), Jet(1.3)},
                    {sq::Taper<Jet>{Jet(0.2, 0), Jet(0.1)}, sq::Bend<Jet>{Jet(0.5, 1), Jet(0.3)}}};
  const Jet r = shape.radial_distance(sq::Vec3<Jet>(Jet(0.2), Jet(0.1), Jet(0.3)));
  CHECK(r.v.allFinite());
  const auto plain = shape.cast<double>();
  CHECK(r.a == Approx(plain.radial_distance(Vector3d(0.2, 0.1, 0.3))));
}

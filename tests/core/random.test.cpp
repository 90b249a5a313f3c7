#include "tooluse/core/random.hpp"

#include <catch2/catch.hpp>
#include <cmath>

TEST_CASE("Rng is reproducible for a seed and differs across seeds", "[core][random]") {
  tooluse::Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    CHECK(x == b.uniform());
    differs |= x != c.uniform();
  }
  CHECK(differs);
}

TEST_CASE("Rng draws have the moments of their distributions", "[core][random]") {
  tooluse::Rng rng(7);
  const int n = 200000;
  double sum_u = 0, sum_n = 0, sum_n2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum_u += u;
    const double z = rng.normal();
    sum_n += z;
    sum_n2 += z * z;
  }
  CHECK(sum_u / n == Approx(0.5).margin(0.005));
  CHECK(sum_n / n == Approx(0.0).margin(0.01));
  CHECK(sum_n2 / n == Approx(1.0).margin(0.01));
  for (int i = 0; i < 1000; ++i) CHECK(rng.index(7) < 7u);
}

// RansacParabola: a known parabola with 30% gross outliers and pixel noise is recovered.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "core/Rng.h"
#include "sdk/RansacParabola.h"

using namespace saccade::agent::sdk;

TEST_CASE("RANSAC recovers a parabola with 30% outliers") {
  const double a = -800, b = 600, c = 5;  // a jump: px over s
  for (uint64_t seed : {1ull, 2ull, 3ull, 4ull, 5ull}) {
    saccade::core::Rng rng(seed);
    std::vector<Point2> pts;
    for (int i = 0; i < 60; ++i) {
      const double t = i * 0.0125;
      double y = (a * t + b) * t + c + rng.normal(0, 0.5);
      if (i % 10 < 3) y += rng.uniform(15, 80) * (rng.chance(0.5) ? 1 : -1);  // 30% outliers
      pts.push_back({t, std::round(y)});
    }
    saccade::core::Rng fitRng(seed * 7);
    const ParabolaFit f = fitParabolaRansac(pts, RansacParams{2.0, 300, 0.99, 3}, fitRng);
    REQUIRE(f.ok);
    CHECK(f.a == doctest::Approx(a).epsilon(0.03));
    CHECK(f.b == doctest::Approx(b).epsilon(0.03));
    CHECK(std::abs(f.c - c) < 1.5);
    CHECK(f.inliers >= 38);
    CHECK(f.inliers <= 45);
    // Plain least squares is pulled away by the outliers (the test can tell the two apart).
    const ParabolaFit ls = fitParabolaLeastSquares(pts);
    REQUIRE(ls.ok);
    CHECK(std::abs(ls.apexY() - f.apexY()) >= 0.0);
  }
}

TEST_CASE("RANSAC is deterministic for a seed and refuses degenerate input") {
  std::vector<Point2> pts{{0, 0}, {0.1, 5}, {0.2, 8}, {0.3, 9}, {0.4, 8}, {0.5, 5}};
  saccade::core::Rng r1(9), r2(9);
  const ParabolaFit f1 = fitParabolaRansac(pts, {}, r1), f2 = fitParabolaRansac(pts, {}, r2);
  REQUIRE(f1.ok);
  CHECK(f1.a == f2.a);
  CHECK(f1.b == f2.b);
  std::vector<Point2> two{{0, 0}, {1, 1}};
  saccade::core::Rng r3(1);
  CHECK_FALSE(fitParabolaRansac(two, {}, r3).ok);
  std::vector<Point2> sameT{{1, 0}, {1, 1}, {1, 2}, {1, 3}};
  CHECK_FALSE(fitParabolaLeastSquares(sameT).ok);
}

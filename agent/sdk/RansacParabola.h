// RansacParabola: robust fit of y = a t^2 + b t + c (Fischler & Bolles 1981; 3-point minimal
// samples, inlier tolerance, least-squares refit on the inliers with Eigen). Used by fit-jumps on
// the vertical component of jump trajectories (t in s, y in working px) and by agents online.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/Rng.h"

namespace saccade::agent::sdk {

struct Point2 {
  double t = 0;  // abscissa (s for trajectories)
  double y = 0;  // ordinate (working px)
};

struct RansacParams {
  double inlierTolerance = 2.0;  // |residual| <= this is an inlier (units of y)
  int maxIterations = 200;       // upper bound; fewer when the adaptive count N drops below
  double confidence = 0.99;      // p in N = log(1-p) / log(1-w^3)
  int minInliers = 3;
};

struct ParabolaFit {
  bool ok = false;
  double a = 0, b = 0, c = 0;  // y = a t^2 + b t + c
  int inliers = 0;
  double rmsInliers = 0;       // RMS residual over the inliers after the refit
  std::vector<uint8_t> inlierMask;  // one per input point
  double at(double t) const { return (a * t + b) * t + c; }
  double apexT() const { return a != 0 ? -b / (2 * a) : 0; }
  double apexY() const { return at(apexT()); }
};

// Least squares on all points (at least 3 distinct t); ok=false when degenerate.
ParabolaFit fitParabolaLeastSquares(std::span<const Point2> points);
// RANSAC with the caller's seeded stream (core::Rng, forked from the run seed).
ParabolaFit fitParabolaRansac(std::span<const Point2> points, const RansacParams& params, core::Rng& rng);

}  // namespace saccade::agent::sdk

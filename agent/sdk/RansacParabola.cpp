// RansacParabola implementation (see RansacParabola.h).
#include "sdk/RansacParabola.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace saccade::agent::sdk {
namespace {

bool solve3(const Point2& p0, const Point2& p1, const Point2& p2, double& a, double& b, double& c) {
  Eigen::Matrix3d m;
  m << p0.t * p0.t, p0.t, 1, p1.t * p1.t, p1.t, 1, p2.t * p2.t, p2.t, 1;
  const double det = m.determinant();
  if (!std::isfinite(det) || std::abs(det) < 1e-12) return false;
  const Eigen::Vector3d x = m.partialPivLu().solve(Eigen::Vector3d(p0.y, p1.y, p2.y));
  a = x[0]; b = x[1]; c = x[2];
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

ParabolaFit leastSquares(std::span<const Point2> pts, const std::vector<uint8_t>* mask) {
  ParabolaFit f;
  size_t n = 0;
  for (size_t i = 0; i < pts.size(); ++i) n += (!mask || (*mask)[i]) ? 1u : 0u;
  if (n < 3) return f;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd y(static_cast<Eigen::Index>(n));
  Eigen::Index r = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (mask && !(*mask)[i]) continue;
    A(r, 0) = pts[i].t * pts[i].t; A(r, 1) = pts[i].t; A(r, 2) = 1; y(r) = pts[i].y;
    ++r;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 3) return f;
  const Eigen::Vector3d x = qr.solve(y);
  f.a = x[0]; f.b = x[1]; f.c = x[2];
  f.ok = std::isfinite(f.a) && std::isfinite(f.b) && std::isfinite(f.c);
  double ss = 0;
  for (size_t i = 0; i < pts.size(); ++i)
    if (!mask || (*mask)[i]) { const double e = pts[i].y - f.at(pts[i].t); ss += e * e; }
  f.rmsInliers = std::sqrt(ss / static_cast<double>(n));
  f.inliers = static_cast<int>(n);
  f.inlierMask = mask ? *mask : std::vector<uint8_t>(pts.size(), 1);
  return f;
}

}  // namespace

ParabolaFit fitParabolaLeastSquares(std::span<const Point2> points) { return leastSquares(points, nullptr); }

ParabolaFit fitParabolaRansac(std::span<const Point2> points, const RansacParams& params, core::Rng& rng) {
  const size_t n = points.size();
  if (n < 3) return {};
  std::vector<uint8_t> bestMask;
  int bestCount = 0;
  double bestSs = 0;
  int budget = std::max(1, params.maxIterations);
  for (int it = 0; it < budget && it < params.maxIterations; ++it) {
    const auto last = static_cast<int64_t>(n - 1);
    const auto i0 = static_cast<size_t>(rng.uniformInt(0, last));
    const auto i1 = static_cast<size_t>(rng.uniformInt(0, last));
    const auto i2 = static_cast<size_t>(rng.uniformInt(0, last));
    if (i0 == i1 || i1 == i2 || i0 == i2) continue;
    double a, b, c;
    if (!solve3(points[i0], points[i1], points[i2], a, b, c)) continue;
    std::vector<uint8_t> mask(n, 0);
    int count = 0;
    double ss = 0;
    for (size_t i = 0; i < n; ++i) {
      const double e = points[i].y - ((a * points[i].t + b) * points[i].t + c);
      if (std::abs(e) <= params.inlierTolerance) { mask[i] = 1; ++count; ss += e * e; }
    }
    if (count > bestCount || (count == bestCount && ss < bestSs)) {
      bestCount = count;
      bestSs = ss;
      bestMask = std::move(mask);
      // Adaptive iteration count N = log(1-p)/log(1-w^3) for the best inlier fraction so far.
      const double w = static_cast<double>(count) / static_cast<double>(n);
      const double denom = std::log(1.0 - w * w * w);
      if (denom < 0) {
        const double need = std::log(1.0 - params.confidence) / denom;
        budget = static_cast<int>(std::min<double>(params.maxIterations, std::ceil(need) + 1));
      }
    }
  }
  if (bestCount < std::max(3, params.minInliers)) return {};
  // Refit on the inliers, then once more on the inliers of the refit (a tolerance-consistent set).
  ParabolaFit f = leastSquares(points, &bestMask);
  if (!f.ok) return f;
  std::vector<uint8_t> mask2(n, 0);
  int count2 = 0;
  for (size_t i = 0; i < n; ++i)
    if (std::abs(points[i].y - f.at(points[i].t)) <= params.inlierTolerance) { mask2[i] = 1; ++count2; }
  if (count2 >= bestCount) {
    ParabolaFit g = leastSquares(points, &mask2);
    if (g.ok) f = std::move(g);
  }
  return f;
}

}  // namespace saccade::agent::sdk

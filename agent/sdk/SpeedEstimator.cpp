// SpeedEstimator implementation: global displacement vote, right-to-left constraint, trimmed mean of
// the last 15 instant velocities, then a moving average of 10 (thesis 3.4.1).
#include "sdk/SpeedEstimator.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace saccade::agent::sdk {
namespace {

template <class T>
void pushBounded(std::vector<T>& v, T x, size_t cap) {
  v.push_back(x);
  if (v.size() > cap) v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() - cap));
}

}  // namespace

// Step 1: samples beyond outlierSigmas standard deviations from the mean are dropped, the rest
// averaged (plain, or weighted by their dt). Returns the value and the centroid time of the kept.
static void trimmedMean(const std::vector<SpeedEstimatorInstant>& xs, double sigmas, double floorPx, bool weightByDt,
                        double& v, double& t) {
  v = t = 0;
  if (xs.empty()) return;
  double mean = 0;
  for (const auto& x : xs) mean += x.v;
  mean /= static_cast<double>(xs.size());
  double var = 0;
  for (const auto& x : xs) var += (x.v - mean) * (x.v - mean);
  const double sd = std::sqrt(var / static_cast<double>(xs.size()));
  double sumV = 0, sumDx = 0, sumDt = 0, sumT = 0;
  int n = 0;
  for (const auto& x : xs)
    if (std::abs(x.v - mean) <= std::max(sigmas * sd, floorPx / x.dt) + 1e-9) { sumV += x.v; sumDx += x.dx; sumDt += x.dt; sumT += x.t; ++n; }
  if (n == 0) { v = mean; t = xs.back().t; return; }
  v = weightByDt && sumDt > 0 ? -sumDx / sumDt : sumV / n;
  t = sumT / n;
}

void SpeedEstimator::reset() {
  m_prev.clear();
  m_havePrev = false;
  m_instant.clear();
  m_means.clear();
  m_smoothed.clear();
  m_history.clear();
  m_accel = 0;
  m_speed = 0;
  m_lastDx = 0;
  m_lastSupport = 0;
  m_misses = 0;
  m_lastMeasurementNs = 0;
}

void SpeedEstimator::rescaleTo(double speedPxPerS) {
  if (m_speed <= 0 || m_instant.empty() || !(speedPxPerS >= 0)) return;
  const double f = speedPxPerS / m_speed;
  for (auto& s : m_instant) { s.v *= f; s.dx *= f; }
  for (auto& m : m_means) m.v *= f;
  m_smoothed.clear();  // no lag-term slope across the step
  m_accel = 0;
  m_speed = speedPxPerS;
  m_lastDx *= f;
}

int SpeedEstimator::matchDisplacement(std::span<const Landmark> previous, std::span<const Landmark> current,
                                      double maxStepPx, const double* predictedDx, double& dxOut,
                                      double gateHalfWidthPx) const {
  const double tol = m_params.matchTolerancePx;
  std::vector<double> candidates;
  for (const Landmark& c : current)
    for (const Landmark& p : previous) {
      if (c.kind != p.kind) continue;  // rooftop ends match rooftop ends, objects match objects
      const double dx = static_cast<double>(c.x) - static_cast<double>(p.x);
      if (dx > m_params.rightwardTolerancePx || dx < -maxStepPx) continue;
      if (predictedDx && gateHalfWidthPx >= 0 && std::abs(dx - *predictedDx) > gateHalfWidthPx) continue;
      candidates.push_back(dx);
    }
  if (candidates.empty()) return 0;
  int bestSupport = 0;
  double bestDx = 0, bestKey = 0;
  for (double d : candidates) {
    // Support: current landmarks that have a same-kind previous landmark at displacement d +- tol.
    int support = 0;
    double sum = 0;
    for (const Landmark& c : current) {
      double bestErr = tol + 1, bestD = 0;
      for (const Landmark& p : previous) {
        if (c.kind != p.kind) continue;
        const double dx = static_cast<double>(c.x) - static_cast<double>(p.x);
        const double err = std::abs(dx - d);
        if (err <= tol && err < bestErr) { bestErr = err; bestD = dx; }
      }
      if (bestErr <= tol) { ++support; sum += bestD; }
    }
    const double refined = sum / support;
    const double key = predictedDx ? std::abs(refined - *predictedDx) : std::abs(refined);
    if (support > bestSupport || (support == bestSupport && key < bestKey)) {
      bestSupport = support;
      bestDx = refined;
      bestKey = key;
    }
  }
  dxOut = bestDx;
  return bestSupport;
}

void SpeedEstimator::update(int64_t tNs, std::span<const Landmark> landmarks) {
  if (landmarks.empty()) {  // nothing to measure: hold the speed (thesis: an empty rooftop)
    hold();
    return;
  }
  const double dt = static_cast<double>(tNs - m_prevT) * 1e-9;
  const bool usable = m_havePrev && dt > 0 && dt <= m_params.maxGapS;
  if (usable) {
    double dx = 0;
    double predicted = -m_speed * dt;
    const bool gated = valid() && m_misses < m_params.gateMisses;
    const double gate = m_params.gatePx + std::abs(m_speed) * m_params.gameFrameS;
    const int support = matchDisplacement(m_prev, landmarks, m_params.maxSpeedPxPerS * dt,
                                          valid() ? &predicted : nullptr, dx, gated ? gate : -1.0);
    addSample(tNs, dt, dx, support);
  }
  m_prev.assign(landmarks.begin(), landmarks.end());
  m_prevT = tNs;
  m_havePrev = true;
}

void SpeedEstimator::hold() {
  m_lastSupport = 0;
  m_smoothed.clear();  // the lag term's slope must not span a hold
}

void SpeedEstimator::addDisplacement(int64_t tNs, double dtS, double dxPx, int support) {
  const bool inRange = dtS > 0 && dtS <= m_params.maxGapS && dxPx <= m_params.rightwardTolerancePx &&
                       dxPx >= -m_params.maxSpeedPxPerS * dtS;
  addSample(tNs, dtS, dxPx, inRange ? std::max(1, support) : 0);
  m_prev.clear();
  m_havePrev = false;  // a landmark update after this one starts a new match
}

void SpeedEstimator::addSample(int64_t tNs, double dt, double dx, int support) {
  m_lastSupport = support;
  m_misses = support > 0 ? 0 : m_misses + 1;
  if (support == 0) {
    m_smoothed.clear();
    return;
  }
  m_lastDx = dx;
  m_lastMeasurementNs = tNs;
  const double now = static_cast<double>(tNs) * 1e-9;
  const double instant = -dx / dt;
  pushBounded(m_instant, SpeedEstimatorInstant{instant, dx, dt, now - 0.5 * dt},
              static_cast<size_t>(std::max(1, m_params.meanWindow)));
  double mean = 0, meanT = 0;
  const double floorPx = m_params.outlierFloorPx + std::abs(m_speed) * m_params.gameFrameS;
  trimmedMean(m_instant, m_params.outlierSigmas, floorPx, m_params.weightByDt, mean, meanT);
  pushBounded(m_means, SpeedEstimatorMean{mean, meanT}, static_cast<size_t>(std::max(1, m_params.smoothWindow)));
  double s = 0, st = 0;
  for (const auto& m : m_means) { s += m.v; st += m.t; }
  const double smooth = s / static_cast<double>(m_means.size());
  const double smoothT = st / static_cast<double>(m_means.size());
  m_speed = smooth;
  m_accel = 0;
  if (m_params.compensateLag) {
    m_smoothed.push_back(SpeedEstimatorMean{smooth, smoothT});
    while (!m_smoothed.empty() && m_smoothed.front().t < smoothT - m_params.accelWindowS)
      m_smoothed.erase(m_smoothed.begin());
    // Only with full windows and a history spanning half the acceleration window: a slope
    // through a few early values extrapolates wildly.
    const bool full = m_instant.size() >= static_cast<size_t>(std::max(1, m_params.meanWindow)) &&
                      m_means.size() >= static_cast<size_t>(std::max(1, m_params.smoothWindow));
    const double span = m_smoothed.empty() ? 0.0 : m_smoothed.back().t - m_smoothed.front().t;
    if (full && m_smoothed.size() >= 8 && span >= 0.5 * m_params.accelWindowS) {
      // Least-squares slope of the step-2 values over time.
      double mt = 0, mv = 0;
      for (const auto& m : m_smoothed) { mt += m.t; mv += m.v; }
      mt /= static_cast<double>(m_smoothed.size());
      mv /= static_cast<double>(m_smoothed.size());
      double sxy = 0, sxx = 0;
      for (const auto& m : m_smoothed) { sxy += (m.t - mt) * (m.v - mv); sxx += (m.t - mt) * (m.t - mt); }
      if (sxx > 1e-6) m_accel = std::clamp(sxy / sxx, -m_params.maxAccelPxPerS2, m_params.maxAccelPxPerS2);
      m_speed = std::max(0.0, smooth + m_accel * (now - smoothT));
    }
  }
  pushBounded(m_history, SpeedSample{tNs, dt, dx, support, instant, mean, smooth, m_speed},
              std::max<size_t>(1, m_params.historyCapacity));
}

}  // namespace saccade::agent::sdk

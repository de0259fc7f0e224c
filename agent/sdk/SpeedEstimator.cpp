// SpeedEstimator implementation: global displacement vote, right-to-left constraint, trimmed mean of
// the last 15 instant velocities, then a moving average of 10 (thesis 3.4.1).
#include "sdk/SpeedEstimator.h"

#include <algorithm>
#include <cmath>

namespace saccade::agent::sdk {
namespace {

template <class T>
void pushBounded(std::vector<T>& v, T x, size_t cap) {
  v.push_back(x);
  if (v.size() > cap) v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() - cap));
}

double trimmedMean(const std::vector<double>& xs, double sigmas) {
  if (xs.empty()) return 0;
  double mean = 0;
  for (double x : xs) mean += x;
  mean /= static_cast<double>(xs.size());
  double var = 0;
  for (double x : xs) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / static_cast<double>(xs.size()));
  double sum = 0;
  int n = 0;
  for (double x : xs)
    if (std::abs(x - mean) <= sigmas * sd + 1e-9) { sum += x; ++n; }
  return n > 0 ? sum / n : mean;
}

}  // namespace

void SpeedEstimator::reset() {
  m_prev.clear();
  m_havePrev = false;
  m_instant.clear();
  m_means.clear();
  m_history.clear();
  m_speed = 0;
  m_lastDx = 0;
  m_lastSupport = 0;
}

int SpeedEstimator::matchDisplacement(std::span<const Landmark> previous, std::span<const Landmark> current,
                                      double maxStepPx, const double* predictedDx, double& dxOut) const {
  const double tol = m_params.matchTolerancePx;
  std::vector<double> candidates;
  for (const Landmark& c : current)
    for (const Landmark& p : previous) {
      if (c.kind != p.kind) continue;  // rooftop ends match rooftop ends, objects match objects
      const double dx = static_cast<double>(c.x) - static_cast<double>(p.x);
      if (dx > m_params.rightwardTolerancePx || dx < -maxStepPx) continue;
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
    m_lastSupport = 0;
    return;
  }
  const double dt = static_cast<double>(tNs - m_prevT) * 1e-9;
  const bool usable = m_havePrev && dt > 0 && dt <= m_params.maxGapS;
  if (usable) {
    double dx = 0;
    double predicted = -m_speed * dt;
    const int support = matchDisplacement(m_prev, landmarks, m_params.maxSpeedPxPerS * dt,
                                          valid() ? &predicted : nullptr, dx);
    m_lastSupport = support;
    if (support > 0) {
      m_lastDx = dx;
      const double instant = -dx / dt;
      pushBounded(m_instant, instant, static_cast<size_t>(std::max(1, m_params.meanWindow)));
      const double mean = trimmedMean(m_instant, m_params.outlierSigmas);
      pushBounded(m_means, mean, static_cast<size_t>(std::max(1, m_params.smoothWindow)));
      double s = 0;
      for (double m : m_means) s += m;
      m_speed = s / static_cast<double>(m_means.size());
      pushBounded(m_history, SpeedSample{tNs, dt, dx, support, instant, mean, m_speed},
                  std::max<size_t>(1, m_params.historyCapacity));
    }
  }
  m_prev.assign(landmarks.begin(), landmarks.end());
  m_prevT = tNs;
  m_havePrev = true;
}

}  // namespace saccade::agent::sdk

// JumpFit implementation: segmentation, per-jump RANSAC parabola, regressions (see JumpFit.h).
#include "sdk/JumpFit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace saccade::agent::sdk {

double pearson(std::span<const double> x, std::span<const double> y) {
  const size_t n = std::min(x.size(), y.size());
  if (n < 2) return 0;
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) { mx += x[i]; my += y[i]; }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0;
}

std::vector<JumpSequence> findJumps(std::span<const PerceptionRecord> log, const JumpFitParams& p, int* discarded) {
  std::vector<JumpSequence> out;
  int dropped = 0;
  core::Rng rng(p.seed);
  size_t i = 1;
  while (i < log.size()) {
    const bool pressStart = log[i].jumpHeld && !log[i - 1].jumpHeld;
    if (!pressStart || !log[i].runnerFound) { ++i; continue; }
    const size_t first = i;
    const double t0 = static_cast<double>(log[first].tNs) * 1e-9;
    // Take-off height: the last frame before the key went down (the runner was still on the roof).
    const PerceptionRecord& before = log[first - 1].runnerFound ? log[first - 1] : log[first];
    const double world0 = before.runnerY + before.scrollY;
    // press_ns sits on the frame that issued the HOLD, at most a few frames before it shows as held.
    int64_t pressNs = 0;
    for (size_t k = first >= 3 ? first - 3 : 0; k <= first; ++k)
      if (log[k].pressNs > 0) pressNs = log[k].pressNs;
    std::vector<Point2> pts;
    double releaseS = -1, lastY = std::numeric_limits<double>::quiet_NaN(), peak = 0;
    int still = 0;
    size_t j = first, last = first;
    bool rose = false, landed = false;
    for (; j < log.size(); ++j) {
      const PerceptionRecord& r = log[j];
      const double t = static_cast<double>(r.tNs) * 1e-9 - t0;
      if (t > p.maxJumpS) break;
      if (j > first && r.jumpHeld && !log[j - 1].jumpHeld) break;  // the next press: not landed?
      if (releaseS < 0 && !r.jumpHeld) releaseS = t;
      if (!r.runnerFound) continue;
      const double h = world0 - (r.runnerY + r.scrollY);  // up positive
      pts.push_back(Point2{t, h});
      last = j;
      peak = std::max(peak, h);
      if (h > 3.0) rose = true;
      if (!std::isnan(lastY) && std::abs(h - lastY) <= p.landedStillPx && rose && h < peak - 3.0) {
        if (++still >= p.landedFrames) { landed = true; break; }
      } else {
        still = 0;
      }
      lastY = h;
    }
    i = std::max(j, first + 1);
    if (!landed || static_cast<int>(pts.size()) < p.minFrames) { ++dropped; continue; }
    // Drop the resting frames at the end (the landed plateau) except the first one.
    const size_t keep = pts.size() - static_cast<size_t>(p.landedFrames);
    pts.resize(std::max<size_t>(keep, 3));
    JumpSequence s;
    s.first = first;
    s.last = last;
    s.frames = static_cast<int>(pts.size());
    s.speedPxPerS = log[first].speedPxPerS;
    s.pressS = pressNs > 0 ? static_cast<double>(pressNs) * 1e-9
                                      : (releaseS > 0 ? releaseS : 0.0);
    s.landingS = pts.back().t;
    s.fit = fitParabolaRansac(pts, p.ransac, rng);
    if (!s.fit.ok || !(s.fit.a < 0) || s.frames < p.minFrames) { ++dropped; continue; }
    double apex = 0;
    for (size_t k = 0; k < pts.size(); ++k)
      if (s.fit.inlierMask[k]) apex = std::max(apex, pts[k].y);
    s.apexPx = apex;
    // The fall's speed: the steepest descent of a least-squares line through fallWindowFrames
    // consecutive points past the peak, in jumps that fall for at least fallMinS (a long fall reaches
    // the terminal speed).
    size_t top = 0;
    for (size_t k = 0; k < pts.size(); ++k)
      if (pts[k].y > pts[top].y) top = k;
    const size_t win = static_cast<size_t>(std::max(3, p.fallWindowFrames));
    if (pts.back().t - pts[top].t >= p.fallMinS)
      for (size_t k = top; k + win <= pts.size(); ++k) {
        double st = 0, sy = 0, stt = 0, sty = 0;
        for (size_t m = k; m < k + win; ++m) { st += pts[m].t; sy += pts[m].y; stt += pts[m].t * pts[m].t; sty += pts[m].t * pts[m].y; }
        const double n = static_cast<double>(win), den = n * stt - st * st;
        if (den > 0) s.descentPxPerS = std::max(s.descentPxPerS, -(n * sty - st * sy) / den);
      }
    out.push_back(std::move(s));
  }
  if (discarded) *discarded = dropped;
  return out;
}

namespace {

// Least squares y = sum c_k x^k (k < order); returns false when ill-posed.
bool polyFit(std::span<const double> x, std::span<const double> y, int order, std::vector<double>& coef) {
  const auto n = static_cast<Eigen::Index>(x.size());
  if (n < order) return false;
  // Scale x for conditioning.
  double sx = 0;
  for (double v : x) sx = std::max(sx, std::abs(v));
  if (sx == 0) sx = 1;
  Eigen::MatrixXd A(n, order);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double pw = 1;
    for (int k = 0; k < order; ++k) { A(i, k) = pw; pw *= x[static_cast<size_t>(i)] / sx; }
    b(i) = y[static_cast<size_t>(i)];
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < order) return false;
  const Eigen::VectorXd c = qr.solve(b);
  coef.assign(static_cast<size_t>(order), 0);
  double scale = 1;
  for (int k = 0; k < order; ++k) { coef[static_cast<size_t>(k)] = c[k] / scale; scale *= sx; }
  return true;
}

}  // namespace

core::Result<JumpFitResult> fitJumps(std::span<const PerceptionRecord> log, const JumpFitParams& params) {
  JumpFitResult res;
  res.jumps = findJumps(log, params, &res.discarded);
  const size_t n = res.jumps.size();
  if (n < 4)
    return core::makeError(core::ErrorCode::BadInput, "only " + std::to_string(n) + " usable jumps in the log (" +
                                                          std::to_string(res.discarded) + " discarded); need at least 4");
  std::vector<double> v(n), a(n), press(n), h(n);
  for (size_t i = 0; i < n; ++i) {
    v[i] = res.jumps[i].speedPxPerS;
    a[i] = res.jumps[i].fit.a;
    press[i] = res.jumps[i].pressS;
    h[i] = res.jumps[i].apexPx;
  }
  JumpPhysics ph = defaultRooftopPhysics();
  ph.source = "fit";
  ph.fittedJumps = static_cast<int>(n);
  // a(v): quadratic when the speeds spread enough, else linear, else constant (eq. 3).
  std::vector<double> c;
  const double vMin = *std::min_element(v.begin(), v.end()), vMax = *std::max_element(v.begin(), v.end());
  const bool spread = vMax - vMin > 0.2 * std::max(1.0, vMax);
  if (params.curvatureOrder >= 2 && n >= 8 && spread && polyFit(v, a, 3, c)) { ph.a3 = c[0]; ph.a2 = c[1]; ph.a1 = c[2]; }
  else if (params.curvatureOrder >= 1 && n >= 4 && spread && polyFit(v, a, 2, c)) { ph.a3 = c[0]; ph.a2 = c[1]; ph.a1 = 0; }
  else { double m = 0; for (double x : a) m += x; ph.a3 = m / static_cast<double>(n); ph.a2 = ph.a1 = 0; }
  res.corrSpeedCurvature = pearson(v, a);
  // Apex height vs effective press min(p, max_press, k v): search k over the breakpoints p_i/v_i
  // (and "no speed limit"), a linear fit for each; keep the smallest residual.
  std::vector<double> ks{0.0};
  for (size_t i = 0; i < n; ++i)
    if (v[i] > 0) ks.push_back(press[i] / v[i]);
  double bestSse = std::numeric_limits<double>::infinity(), bestK = 0, bestSlope = ph.heightPerPress, bestIcpt = ph.heightAtZeroPress;
  std::vector<double> eff(n);
  for (double k : ks) {
    for (size_t i = 0; i < n; ++i) {
      const double lim = k > 0 ? std::min(ph.maxPressS, k * v[i]) : ph.maxPressS;
      eff[i] = std::min(press[i], lim);
    }
    if (!polyFit(eff, h, 2, c) || !(c[1] > 0)) continue;
    double sse = 0;
    for (size_t i = 0; i < n; ++i) { const double e = h[i] - (c[0] + c[1] * eff[i]); sse += e * e; }
    if (sse < bestSse - 1e-9) { bestSse = sse; bestK = k; bestSlope = c[1]; bestIcpt = c[0]; }
  }
  if (!std::isfinite(bestSse))
    return core::makeError(core::ErrorCode::BadInput, "the press durations in the log do not vary: cannot fit height vs press");
  ph.heightPerPress = bestSlope;
  ph.heightAtZeroPress = bestIcpt;
  ph.pressPerSpeed = bestK;
  std::vector<double> satV, satH;
  for (size_t i = 0; i < n; ++i) {
    const double lim = bestK > 0 ? std::min(ph.maxPressS, bestK * v[i]) : ph.maxPressS;
    eff[i] = std::min(press[i], lim);
    if (press[i] >= lim - 1e-9) { satV.push_back(v[i]); satH.push_back(h[i]); }
  }
  // The terminal descent speed: the median late-fall rate (the defaults' value without long falls).
  std::vector<double> falls;
  for (const JumpSequence& s : res.jumps)
    if (s.descentPxPerS > 0) falls.push_back(s.descentPxPerS);
  if (falls.size() >= 3) {
    std::nth_element(falls.begin(), falls.begin() + static_cast<std::ptrdiff_t>(falls.size() / 2), falls.end());
    ph.maxFallPxPerS = falls[falls.size() / 2];
  }
  res.fallJumps = static_cast<int>(falls.size());
  ph.corrPressHeight = pearson(eff, h);
  ph.corrSpeedHeight = satV.size() >= 3 ? pearson(satV, satH) : 0.0;
  res.physics = ph;
  return res;
}

}  // namespace saccade::agent::sdk

// SpeedEstimator on synthetic landmark sequences: integer-rounded positions sampled at jittered
// 10-15 ms intervals while the true speed ramps like the game; outliers; repeated-crate ambiguity.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/Rng.h"
#include "sdk/SpeedEstimator.h"

using namespace saccade::agent::sdk;

namespace {

// A scrolling scene: world x positions of landmarks; screen x = world x - camera.
struct Scene {
  std::vector<std::pair<double, LandmarkKind>> world;
  std::vector<Landmark> visible(double camera, double width = 1024.0) const {
    std::vector<Landmark> out;
    for (const auto& [x, k] : world) {
      const double sx = std::round(x - camera);  // rasterization: whole pixels
      if (sx >= 0 && sx < width) out.push_back(Landmark{static_cast<float>(sx), k});
    }
    return out;
  }
};

// True speed (working px/s): 100 px/s + 30 px/s^2, capped at 800 (the game's ramp, in the
// units the brief gives).
double trueSpeed(double t) { return std::min(800.0, 100.0 + 30.0 * t); }
double trueCamera(double t) {
  const double tCap = 700.0 / 30.0;
  if (t <= tCap) return 100.0 * t + 15.0 * t * t;
  return trueCamera(tCap) + 800.0 * (t - tCap);
}

Scene makeScene(saccade::core::Rng& rng, double length) {
  Scene s;
  double x = 300;
  while (x < length) {
    const double w = rng.uniform(300, 900);
    s.world.push_back({x, LandmarkKind::EdgeStart});
    s.world.push_back({x + w, LandmarkKind::EdgeEnd});
    if (rng.chance(0.6)) s.world.push_back({x + rng.uniform(40, w - 40), LandmarkKind::Object});
    x += w + rng.uniform(60, 250);
  }
  return s;
}

}  // namespace

namespace {
// Worst relative error after 3 s over a 24 s ramp sampled at jittered 10-15 ms.
double worstError(const SpeedEstimatorParams& params, int& checked) {
  saccade::core::Rng rng(42);
  const Scene scene = makeScene(rng, 30000);
  SpeedEstimator est(params);
  double t = 0, worst = 0;
  checked = 0;
  while (t < 24.0) {
    est.update(static_cast<int64_t>(std::llround(t * 1e9)), scene.visible(trueCamera(t)));
    if (t > 3.0 && est.lastSupport() > 0) {
      worst = std::max(worst, std::abs(est.speedPxPerS() - trueSpeed(t)) / trueSpeed(t));
      ++checked;
    }
    t += rng.uniform(0.010, 0.015);
  }
  return worst;
}
}  // namespace

TEST_CASE("speed estimate converges within 2% under rounding and jittered sampling") {
  int checked = 0;
  const double worst = worstError(SpeedEstimatorParams{}, checked);
  SpeedEstimatorParams thesis;  // the thesis's averaging without our two refinements
  thesis.compensateLag = false;
  thesis.outlierFloorPx = 0;
  thesis.weightByDt = false;
  thesis.gameFrameS = 0;
  thesis.gatePx = 1e9;
  int c2 = 0;
  const double worstThesis = worstError(thesis, c2);
  SpeedEstimatorParams noLag;
  noLag.compensateLag = false;
  const double worstNoLag = worstError(noLag, c2);
  MESSAGE("frames checked " << checked << "; worst relative error after 3 s: " << worst << " (plain thesis averaging "
                            << worstThesis << ", without the lag term " << worstNoLag << ")");
  CHECK(checked > 1000);
  CHECK(worst < 0.02);
}

TEST_CASE("an empty frame holds the speed, and reset forgets it") {
  saccade::core::Rng rng(3);
  const Scene scene = makeScene(rng, 20000);
  SpeedEstimator est;
  double t = 0;
  for (int i = 0; i < 200; ++i, t += 0.0125) est.update(static_cast<int64_t>(t * 1e9), scene.visible(trueCamera(t)));
  const double held = est.speedPxPerS();
  CHECK(held > 100);
  for (int i = 0; i < 50; ++i, t += 0.0125) est.update(static_cast<int64_t>(t * 1e9), {});
  CHECK(est.speedPxPerS() == held);
  est.reset();
  CHECK_FALSE(est.valid());
  CHECK(est.speedPxPerS() == 0);
}

TEST_CASE("a known speed step (a crate hit) rescaled at once is tracked without the averages' lag") {
  // 1000 px/s at 12.5 ms (12.5 px per frame, rounded to whole px), then 700 px/s from the step on.
  auto run = [](bool rescale, double& worstAfter, int64_t& lastNs) {
    SpeedEstimator est;
    int64_t t = 0;
    double x = 0;
    auto step = [&](double v) {
      const double before = std::round(x);
      x -= v * 0.0125;
      t += 12'500'000;
      est.addDisplacement(t, 0.0125, std::round(x) - before);
    };
    for (int i = 0; i < 120; ++i) step(1000);
    if (rescale) est.rescaleTo(700);
    worstAfter = 0;
    for (int i = 0; i < 40; ++i) {  // 0.5 s
      step(700);
      worstAfter = std::max(worstAfter, std::abs(est.speedPxPerS() - 700) / 700);
    }
    lastNs = est.lastMeasurementNs();
    return est.speedPxPerS();
  };
  double worstRescaled = 0, worstPlain = 0;
  int64_t lastNs = 0;
  run(true, worstRescaled, lastNs);
  run(false, worstPlain, lastNs);
  MESSAGE("worst relative error in the 0.5 s after the step: rescaled " << worstRescaled << ", plain " << worstPlain);
  CHECK(worstRescaled < 0.03);
  CHECK(worstPlain > 0.2);  // what the rescale saves: the two averages still show the old speed
  CHECK(lastNs == 160 * 12'500'000LL);
  SpeedEstimator empty;
  empty.rescaleTo(500);  // nothing to rescale before the first sample
  CHECK_FALSE(empty.valid());
  CHECK(empty.speedPxPerS() == 0);
  CHECK(empty.lastMeasurementNs() == 0);
}

TEST_CASE("a single outlier displacement barely moves the estimate") {
  // Constant 400 px/s at exactly 12.5 ms: 5 px per frame.
  std::vector<Landmark> lm{{900, LandmarkKind::EdgeStart}, {600, LandmarkKind::Object}, {950, LandmarkKind::EdgeEnd}};
  SpeedEstimator est;
  int64_t t = 0;
  auto step = [&](double dx) {
    for (auto& l : lm) l.x += static_cast<float>(dx);
    t += 12'500'000;
    est.update(t, lm);
  };
  for (int i = 0; i < 60; ++i) step(-5);
  const double before = est.speedPxPerS();
  CHECK(before == doctest::Approx(400).epsilon(0.001));
  step(-15);  // one frame jumps 3x (a mis-detection of every landmark the same way)
  double worstAfter = 0;
  worstAfter = std::max(worstAfter, std::abs(est.speedPxPerS() - 400));
  for (int i = 0; i < 30; ++i) {
    step(-5);
    worstAfter = std::max(worstAfter, std::abs(est.speedPxPerS() - 400));
  }
  MESSAGE("largest deviation after the outlier: " << worstAfter << " px/s");
  CHECK(worstAfter < 0.02 * 400);
}

TEST_CASE("repeated identical crates: consistency with edges picks the true displacement") {
  // Five crates spaced 40 px and one rooftop end; the scene moves 12 px. Matching crate i to crate
  // i+1 (dx = -52 or +28) is wrong; only dx = -12 is supported by every landmark.
  std::vector<Landmark> prev, cur;
  for (int i = 0; i < 5; ++i) prev.push_back({static_cast<float>(500 + 40 * i), LandmarkKind::Object});
  prev.push_back({800, LandmarkKind::EdgeEnd});
  for (const auto& l : prev) cur.push_back({l.x - 12.0f, l.kind});
  // One crate left the view on the left, a new one entered on the right.
  cur.erase(cur.begin());
  cur.push_back({700, LandmarkKind::Object});
  SpeedEstimator est;
  double dx = 0;
  const int support = est.matchDisplacement(prev, cur, 200.0, nullptr, dx);
  CHECK(support == 5);
  CHECK(dx == doctest::Approx(-12));
  // Crates alone (no edge) and spacing equal to... the vote still prefers the full overlap.
  std::vector<Landmark> p2(prev.begin(), prev.begin() + 5), c2;
  for (const auto& l : p2) c2.push_back({l.x - 40.0f, l.kind});  // moved exactly one spacing
  const int s2 = est.matchDisplacement(p2, c2, 200.0, nullptr, dx);
  CHECK(s2 == 5);
  CHECK(dx == doctest::Approx(-40));
  // A rightward displacement is never chosen (the world scrolls left).
  std::vector<Landmark> c3;
  for (const auto& l : prev) c3.push_back({l.x + 6.0f, l.kind});
  est.matchDisplacement(prev, c3, 200.0, nullptr, dx);
  CHECK(dx <= 1.0);
}

TEST_CASE("ambiguous sequences follow the prediction once the estimate is valid") {
  // Two crates 30 px apart, moving 10 px per 12.5 ms frame (800 px/s); candidates -10 and -40 both
  // have support 1 when one crate enters/leaves... the tie goes to the predicted displacement.
  SpeedEstimator est;
  std::vector<Landmark> lm{{600, LandmarkKind::Object}, {630, LandmarkKind::Object}};
  int64_t t = 0;
  for (int i = 0; i < 40; ++i) {
    for (auto& l : lm) l.x -= 10;
    t += 12'500'000;
    est.update(t, lm);
  }
  CHECK(est.speedPxPerS() == doctest::Approx(800).epsilon(0.01));
  // Now only one crate visible, prev had two: candidates -10 (true) and -40 have support 1 each.
  std::vector<Landmark> prev = lm, cur{{lm[1].x - 10.0f, LandmarkKind::Object}};
  double dx = 0;
  const double predicted = -10;
  est.matchDisplacement(prev, cur, 200, &predicted, dx);
  CHECK(dx == doctest::Approx(-10));
}

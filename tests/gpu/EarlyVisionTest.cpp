// Tests of the early-vision kernels (resize, foveation pyramid and blend, gray, Sobel edges)
// against known answers and against the OpenCV reference on random frames of several sizes,
// odd ones included; validation layers on, max errors reported.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "gpu/ComputeBatch.h"
#include "vision/EarlyVision.h"
#include "vision/ref/EarlyVisionRef.h"
#include "GpuTestContext.h"

using namespace saccade;
using saccade::test::gpuContext;
using saccade::test::ValidationGuard;

namespace {

struct GpuRun {
  std::vector<float> working, pyramid, fovea, gray, sharpGray, magnitude;
  std::vector<uint32_t> mask;
  uint32_t count = 0;
};

GpuRun runGpu(const core::Frame& frame, core::Point2f gaze, const vision::EarlyVisionSettings& s) {
  auto ev = vision::EarlyVision::create(gpuContext(), s);
  REQUIRE(ev.ok());
  auto batch = gpu::ComputeBatch::create(gpuContext());
  REQUIRE(batch.ok());
  REQUIRE(batch->begin().ok());
  REQUIRE(ev->record(*batch, frame, gaze, s).ok());
  REQUIRE(batch->submitAndWait().ok());
  GpuRun r;
  REQUIRE(ev->readWorking(r.working).ok());
  REQUIRE(ev->readPyramid(r.pyramid).ok());
  REQUIRE(ev->readFovea(r.fovea).ok());
  REQUIRE(ev->readGray(r.gray).ok());
  REQUIRE(ev->readSharpGray(r.sharpGray).ok());
  REQUIRE(ev->readMagnitude(r.magnitude).ok());
  REQUIRE(ev->readMask(r.mask).ok());
  r.count = ev->edgeCount();
  return r;
}

float maxAbsDiff(const float* a, const cv::Mat& ref, size_t n) {
  const auto* b = reinterpret_cast<const float*>(ref.data);
  float m = 0;
  for (size_t i = 0; i < n; ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

vision::EarlyVisionSettings settings(int w, int h, int levels, float radius, float threshold) {
  vision::EarlyVisionSettings s;
  s.width = w;
  s.height = h;
  s.levels = levels;
  s.radiusPx = radius;
  s.sobelThreshold = threshold;
  return s;
}

}  // namespace

TEST_SUITE("gpu") {

TEST_CASE("fovea radius from the thesis's viewing geometry is 37.5 px") {
  CHECK(vision::fovealRadiusPx(2.0, 57.0, 23.0, 1920, 1080) == doctest::Approx(37.51).epsilon(0.001));
  core::ParamRegistry r;
  REQUIRE(vision::declareVisionParams(r).ok());
  CHECK(vision::fovealRadiusPx(r) == doctest::Approx(37.51).epsilon(0.001));
  CHECK(vision::EarlyVisionSettings::from(r).width == 1024);
}

TEST_CASE("a solid frame foveates to itself and has no edges") {
  ValidationGuard guard;
  const auto frame = test::solidFrame(960, 320, 176, 176, 191);
  const auto s = settings(1024, 256, 6, 37.5f, 0.01f);
  const auto g = runGpu(frame, {300, 100}, s);
  const float r = 176.0f / 255.0f, b = 191.0f / 255.0f;
  float err = 0;
  for (size_t i = 0; i < g.fovea.size(); i += 4) {
    err = std::max({err, std::abs(g.fovea[i] - r), std::abs(g.fovea[i + 1] - r), std::abs(g.fovea[i + 2] - b)});
  }
  MESSAGE("solid frame: max error " << err);
  CHECK(err < 1e-5f);
  CHECK(g.count == 0);
  CHECK(std::all_of(g.mask.begin(), g.mask.end(), [](uint32_t m) { return m == 0; }));
}

TEST_CASE("same-size resize is exact, a huge fovea gives level 0 and a tiny one the coarsest level") {
  ValidationGuard guard;
  const auto frame = test::randomFrame(64, 32, 11);
  {
    const auto g = runGpu(frame, {10, 10}, settings(64, 32, 4, 1e6f, 1.0f));
    for (size_t i = 0; i < g.working.size(); ++i) REQUIRE(g.working[i] == doctest::Approx(frame.rgba[i] / 255.0f).epsilon(1e-6));
    CHECK(std::equal(g.fovea.begin(), g.fovea.end(), g.working.begin()));
  }
  {
    // Two levels, gaze far away: every pixel comes from level 1 (2x2 block means), upsampled.
    const auto g = runGpu(frame, {-1e4f, -1e4f}, settings(64, 32, 2, 1e-3f, 1.0f));
    float mean = 0;
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) mean += frame.rgba[static_cast<size_t>((y * 64 + x) * 4)] / 255.0f;
    CHECK(g.fovea[0] == doctest::Approx(mean / 4).epsilon(1e-5));  // corner pixel, red channel
    CHECK(g.pyramid[64 * 32 * 4] == doctest::Approx(mean / 4).epsilon(1e-5));
  }
}

TEST_CASE("Sobel on a vertical step: magnitude 4 on the two columns beside it, edge count 2*H") {
  ValidationGuard guard;
  core::Frame f = test::solidFrame(64, 32, 0, 0, 0);
  for (int y = 0; y < 32; ++y)
    for (int x = 32; x < 64; ++x)
      for (int c = 0; c < 3; ++c) f.rgba[static_cast<size_t>((y * 64 + x) * 4 + c)] = 255;
  const auto g = runGpu(f, {32, 16}, settings(64, 32, 1, 37.5f, 1.0f));
  CHECK(g.count == 64);
  for (int y = 0; y < 32; ++y) {
    CHECK(g.magnitude[static_cast<size_t>(y * 64 + 31)] == doctest::Approx(4.0f).epsilon(1e-5));
    CHECK(g.magnitude[static_cast<size_t>(y * 64 + 32)] == doctest::Approx(4.0f).epsilon(1e-5));
    CHECK(g.magnitude[static_cast<size_t>(y * 64 + 10)] == 0.0f);
  }
}

TEST_CASE("GPU matches the OpenCV reference on random frames of several sizes") {
  ValidationGuard guard;
  struct Case { int srcW, srcH, w, h, levels; core::Point2f gaze; float radius; };
  const Case cases[] = {
      {960, 320, 1024, 256, 6, {400.5f, 120.25f}, 37.5f},  // the thesis's shapes
      {1023, 257, 1024, 256, 6, {0.0f, 0.0f}, 20.0f},      // odd input, gaze in a corner
      {37, 23, 64, 32, 3, {50.0f, 5.0f}, 4.0f},            // upscale
      {50, 50, 67, 33, 6, {33.0f, 16.0f}, 2.0f},           // odd working size, tiny top levels
      {100, 60, 64, 30, 5, {20.0f, 29.0f}, 8.0f},          // foveate_blend's 4x4 blocks, the last one cut at H
      {40, 8, 16, 2, 1, {3.0f, 1.0f}, 8.0f},              // two rows: foveate_blend's 4x4 blocks cut at H = 2
  };
  uint64_t seed = 100;
  for (const Case& c : cases) {
    CAPTURE(c.srcW);
    CAPTURE(c.srcH);
    CAPTURE(c.w);
    CAPTURE(c.h);
    const auto frame = test::randomFrame(c.srcW, c.srcH, ++seed);
    const auto s = settings(c.w, c.h, c.levels, c.radius, 0.5f);
    const auto g = runGpu(frame, c.gaze, s);
    const auto r = vision::ref::runEarlyVision(frame, c.gaze, s);
    const size_t px = static_cast<size_t>(c.w) * static_cast<size_t>(c.h);

    const float eWork = maxAbsDiff(g.working.data(), r.working, px * 4);
    float ePyr = 0;
    size_t offset = 0;
    for (const auto& level : r.pyramid) {
      ePyr = std::max(ePyr, maxAbsDiff(g.pyramid.data() + offset, level, level.total() * 4));
      offset += level.total() * 4;
    }
    const float eFovea = maxAbsDiff(g.fovea.data(), r.fovea, px * 4);
    const float eGray = maxAbsDiff(g.gray.data(), r.gray, px);
    const float eSharp = maxAbsDiff(g.sharpGray.data(), r.sharpGray, px);  // the CNN's input (cnn.input = sharp)
    const float eMag = maxAbsDiff(g.magnitude.data(), r.edges.magnitude, px);
    size_t maskMismatch = 0;
    for (size_t i = 0; i < px; ++i) {
      const float refMag = reinterpret_cast<const float*>(r.edges.magnitude.data)[i];
      if (g.mask[i] != r.edges.mask.data[i] && std::abs(refMag - s.sobelThreshold) > 1e-4f) ++maskMismatch;
    }
    MESSAGE(c.srcW << "x" << c.srcH << " -> " << c.w << "x" << c.h << ": max error working " << eWork
                   << ", pyramid " << ePyr << ", fovea " << eFovea << ", gray " << eGray << ", sharp gray " << eSharp << ", sobel " << eMag
                   << "; edges gpu " << g.count << " cpu " << r.edges.count);
    CHECK(eWork < 1e-5f);
    CHECK(ePyr < 1e-5f);
    CHECK(eFovea < 1e-5f);
    CHECK(eGray < 1e-5f);
    CHECK(eSharp < 1e-5f);
    CHECK(eMag < 1e-4f);
    CHECK(maskMismatch == 0);
    CHECK(std::abs(static_cast<int64_t>(g.count) - static_cast<int64_t>(r.edges.count)) <= 2);
    const auto maskSum = static_cast<uint32_t>(std::count(g.mask.begin(), g.mask.end(), 1u));
    CHECK(maskSum == g.count);
  }
}

TEST_CASE("a frame of another shape than the stage was built for is refused, not run") {
  ValidationGuard guard;
  auto ev = vision::EarlyVision::create(gpuContext(), settings(64, 32, 2, 10.0f, 1.0f));
  REQUIRE(ev.ok());
  auto batch = gpu::ComputeBatch::create(gpuContext());
  REQUIRE(batch.ok());
  REQUIRE(batch->begin().ok());
  core::Frame bad;
  CHECK_FALSE(ev->record(*batch, bad, {0, 0}, settings(64, 32, 2, 10.0f, 1.0f)).ok());
  CHECK_FALSE(ev->record(*batch, test::solidFrame(8, 8, 0, 0, 0), {0, 0}, settings(128, 32, 2, 10.0f, 1.0f)).ok());
  REQUIRE(batch->submitAndWait().ok());
}

}  // TEST_SUITE

// Tests of the cpu backend's early vision (ref/EarlyVisionRef.h, hand-fused SSE/AVX2 passes) against
// OpenCV's own operations (cv::resize INTER_LINEAR on the converted floats, cv::cvtColor,
// cv::Sobel + cv::magnitude) and a naive per-pixel foveation, on random frames of several shapes.
// The GPU kernels are tested against the same reference in tests/gpu/EarlyVisionTest.cpp.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "TestFrames.h"
#include "vision/ref/EarlyVisionRef.h"

using namespace saccade;
using saccade::test::randomFrame;

namespace {

float maxAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.type() == b.type());
  return static_cast<float>(cv::norm(a, b, cv::NORM_INF));
}

// Level l sampled bilinearly at working pixel (x, y) with cv::resize's mapping, clamp-to-edge.
cv::Vec4f sampleLevel(const cv::Mat& level, int W, int H, int x, int y) {
  auto tap = [](int d, int nSrc, int nDst, int& i0, int& i1, float& w) {
    const float s = (static_cast<float>(d) + 0.5f) * (static_cast<float>(nSrc) / static_cast<float>(nDst)) - 0.5f;
    const float f = std::floor(s);
    w = s - f;
    int i = static_cast<int>(f);
    if (i < 0) i = 0, w = 0.0f;
    if (i >= nSrc - 1) i = nSrc - 1, w = 0.0f;
    i0 = i;
    i1 = std::min(i + 1, nSrc - 1);
  };
  int x0, x1, y0, y1;
  float wx, wy;
  tap(x, level.cols, W, x0, x1, wx);
  tap(y, level.rows, H, y0, y1, wy);
  const auto& a = level.at<cv::Vec4f>(y0, x0);
  const auto& b = level.at<cv::Vec4f>(y0, x1);
  const auto& c = level.at<cv::Vec4f>(y1, x0);
  const auto& d = level.at<cv::Vec4f>(y1, x1);
  return (a * (1.0f - wx) + b * wx) * (1.0f - wy) + (c * (1.0f - wx) + d * wx) * wy;
}

}  // namespace

TEST_SUITE("cpu") {

TEST_CASE("cpu early vision equals OpenCV's resize, gray, pyramid and Sobel and a naive foveation") {
  struct Case { int srcW, srcH, w, h, levels; core::Point2f gaze; float radius; };
  const Case cases[] = {
      {960, 320, 1024, 256, 6, {200.0f, 150.0f}, 37.5f},  // the pipeline's shapes
      {1023, 257, 1024, 256, 6, {0.0f, 0.0f}, 20.0f},     // odd input, gaze in a corner
      {37, 23, 64, 32, 3, {50.0f, 5.0f}, 4.0f},           // upscale
      {50, 50, 67, 33, 6, {33.5f, 16.25f}, 2.0f},         // odd working size: cv::resize levels
      {20, 20, 17, 16, 1, {3.0f, 3.0f}, 5.0f},            // one level, width not a multiple of 4
  };
  uint64_t seed = 300;
  for (const Case& c : cases) {
    CAPTURE(c.w);
    CAPTURE(c.h);
    const auto frame = randomFrame(c.srcW, c.srcH, ++seed);
    vision::EarlyVisionSettings s;
    s.width = c.w;
    s.height = c.h;
    s.levels = c.levels;
    s.radiusPx = c.radius;
    s.sobelThreshold = 0.5f;
    vision::ref::EarlyVisionRef r;
    vision::ref::runEarlyVision(frame, c.gaze, s, r);
    vision::ref::runEarlyVision(frame, c.gaze, s, r);  // reused buffers give the same answer

    cv::Mat rgba8(frame.height, frame.width, CV_8UC4, const_cast<uint8_t*>(frame.rgba.data())), f, working;
    rgba8.convertTo(f, CV_32FC4, 1.0 / 255.0);
    cv::resize(f, working, cv::Size(c.w, c.h), 0, 0, cv::INTER_LINEAR);
    cv::Mat sharp, gray;
    cv::cvtColor(r.working, sharp, cv::COLOR_RGBA2GRAY);
    cv::cvtColor(r.fovea, gray, cv::COLOR_RGBA2GRAY);
    float ePyr = 0;
    for (int l = 1; l < c.levels; ++l) {
      cv::Mat next;
      cv::resize(r.pyramid[static_cast<size_t>(l - 1)], next,
                 cv::Size(std::max(1, c.w >> l), std::max(1, c.h >> l)), 0, 0, cv::INTER_LINEAR);
      ePyr = std::max(ePyr, maxAbsDiff(r.pyramid[static_cast<size_t>(l)], next));
    }
    float eFovea = 0;
    const float maxLod = static_cast<float>(c.levels - 1);
    for (int y = 0; y < c.h; ++y)
      for (int x = 0; x < c.w; ++x) {
        const float dist = std::hypot(static_cast<float>(x) - c.gaze.x, static_cast<float>(y) - c.gaze.y);
        const float lod = dist > 0.0f ? std::clamp(std::log2(dist / c.radius), 0.0f, maxLod) : 0.0f;
        const int l1 = static_cast<int>(std::floor(lod)), l2 = std::min(l1 + 1, c.levels - 1);
        const float m = lod - static_cast<float>(l1);
        cv::Vec4f want = sampleLevel(r.pyramid[static_cast<size_t>(l1)], c.w, c.h, x, y);
        if (m > 0.0f) want = want * (1.0f - m) + sampleLevel(r.pyramid[static_cast<size_t>(l2)], c.w, c.h, x, y) * m;
        const cv::Vec4f got = r.fovea.at<cv::Vec4f>(y, x);
        for (int k = 0; k < 4; ++k) eFovea = std::max(eFovea, std::abs(got[k] - want[k]));
      }
    cv::Mat gx, gy, mag;
    cv::Sobel(r.gray, gx, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REFLECT_101);
    cv::Sobel(r.gray, gy, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REFLECT_101);
    cv::magnitude(gx, gy, mag);
    size_t maskMismatch = 0;
    uint32_t count = 0;
    for (int y = 0; y < c.h; ++y)
      for (int x = 0; x < c.w; ++x) {
        const float m = mag.at<float>(y, x);
        const uint8_t e = r.edges.mask.at<uint8_t>(y, x);
        count += e;
        if (e != (m > s.sobelThreshold ? 1 : 0) && std::abs(m - s.sobelThreshold) > 1e-4f) ++maskMismatch;
      }
    const float eWork = maxAbsDiff(r.working, working), eSharp = maxAbsDiff(r.sharpGray, sharp),
                eGray = maxAbsDiff(r.gray, gray), eMag = maxAbsDiff(r.edges.magnitude, mag);
    MESSAGE(c.srcW << "x" << c.srcH << " -> " << c.w << "x" << c.h << ": max error working " << eWork << ", pyramid "
                   << ePyr << ", fovea " << eFovea << ", gray " << eGray << ", sharp gray " << eSharp << ", sobel " << eMag);
    CHECK(eWork < 1e-5f);
    CHECK(ePyr < 1e-5f);
    CHECK(eFovea < 1e-5f);
    CHECK(eGray < 1e-5f);
    CHECK(eSharp < 1e-5f);
    CHECK(eMag < 1e-4f);
    CHECK(maskMismatch == 0);
    CHECK(count == r.edges.count);
  }
}

}  // TEST_SUITE

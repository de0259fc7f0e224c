// Implementation of the early-vision CPU reference (EarlyVisionRef.h).
#include "vision/ref/EarlyVisionRef.h"

#include <algorithm>
#include <cmath>

#include <emmintrin.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace saccade::vision::ref {

cv::Mat resizeFrame(const core::Frame& frame, int width, int height) {
  cv::Mat rgba8(frame.height, frame.width, CV_8UC4, const_cast<uint8_t*>(frame.rgba.data()));
  cv::Mat f;
  rgba8.convertTo(f, CV_32FC4, 1.0 / 255.0);
  cv::Mat out;
  cv::resize(f, out, cv::Size(width, height), 0, 0, cv::INTER_LINEAR);
  return out;
}

std::vector<cv::Mat> buildPyramid(const cv::Mat& level0, int levels) {
  std::vector<cv::Mat> pyr{level0};
  for (int l = 1; l < levels; ++l) {
    cv::Mat next;
    cv::resize(pyr.back(), next, cv::Size(std::max(1, level0.cols >> l), std::max(1, level0.rows >> l)), 0, 0,
               cv::INTER_LINEAR);
    pyr.push_back(next);
  }
  return pyr;
}

namespace {
// Bilinear taps of every destination index when resizing nSrc -> nDst along one axis: cv::resize
// INTER_LINEAR's mapping (pixel centres at +0.5) with clamp-to-edge, as image.glsl's linearTaps.
struct LinearTap { int i0, i1; float w; };
std::vector<LinearTap> linearTaps(int nSrc, int nDst) {
  std::vector<LinearTap> taps(static_cast<size_t>(nDst));
  const float scale = static_cast<float>(nSrc) / static_cast<float>(nDst);
  for (int d = 0; d < nDst; ++d) {
    const float x = (static_cast<float>(d) + 0.5f) * scale - 0.5f;
    const float f = std::floor(x);
    float w = x - f;
    int i = static_cast<int>(f);
    if (i < 0) i = 0, w = 0.0f;
    if (i >= nSrc - 1) i = nSrc - 1, w = 0.0f;
    taps[static_cast<size_t>(d)] = {i, std::min(i + 1, nSrc - 1), w};
  }
  return taps;
}
}  // namespace

cv::Mat foveate(const std::vector<cv::Mat>& pyramid, core::Point2f gaze, float radiusPx) {
  // Each pixel samples only the two levels it blends (bilinearly, at its own position), instead
  // of upsampling every level to full size: the same values as cv::resize + blend within float
  // rounding, at a fraction of the memory traffic.
  const int W = pyramid[0].cols, H = pyramid[0].rows;
  const size_t L = pyramid.size();
  std::vector<std::vector<LinearTap>> tx(L), ty(L);
  for (size_t l = 0; l < L; ++l) {
    tx[l] = linearTaps(pyramid[l].cols, W);
    ty[l] = linearTaps(pyramid[l].rows, H);
  }
  const float maxLod = static_cast<float>(L - 1);
  cv::Mat out(H, W, CV_32FC4);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& range) {
    // Per row: each level's two source rows and vertical weight, hoisted out of the pixel loop.
    std::vector<const float*> r0(L), r1(L);
    std::vector<float> wy(L);
    std::vector<const LinearTap*> txl(L);
    for (size_t l = 0; l < L; ++l) txl[l] = tx[l].data();
    for (int y = range.start; y < range.end; ++y) {
      for (size_t l = 0; l < L; ++l) {
        const LinearTap& b = ty[l][static_cast<size_t>(y)];
        r0[l] = pyramid[l].ptr<float>(b.i0);
        r1[l] = pyramid[l].ptr<float>(b.i1);
        wy[l] = b.w;
      }
      float* dst = out.ptr<float>(y);
      const float* base = r0[0];
      const float dy = static_cast<float>(y) - gaze.y;
      // Level l's bilinear sample at (x, y), RGBA in one SSE register (baseline x86-64; the same
      // separate multiplies and adds as the scalar formula, so the same rounding).
      auto sample = [&](size_t l, int x) {
        const LinearTap& a = txl[l][x];
        const __m128 wa = _mm_set1_ps(a.w), wa1 = _mm_set1_ps(1.0f - a.w);
        const __m128 top = _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(r0[l] + 4 * a.i0), wa1),
                                      _mm_mul_ps(_mm_loadu_ps(r0[l] + 4 * a.i1), wa));
        const __m128 bottom = _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(r1[l] + 4 * a.i0), wa1),
                                         _mm_mul_ps(_mm_loadu_ps(r1[l] + 4 * a.i1), wa));
        return _mm_add_ps(_mm_mul_ps(top, _mm_set1_ps(1.0f - wy[l])), _mm_mul_ps(bottom, _mm_set1_ps(wy[l])));
      };
      for (int x = 0; x < W; ++x) {
        const float dx = static_cast<float>(x) - gaze.x;
        const float dist = std::sqrt(dx * dx + dy * dy);
        const float lod = dist > 0.0f ? std::clamp(std::log2(dist / radiusPx), 0.0f, maxLod) : 0.0f;
        const size_t l1 = static_cast<size_t>(std::floor(lod));
        const size_t l2 = std::min(l1 + 1, L - 1);
        const float m = lod - static_cast<float>(l1);
        __m128 pix = l1 == 0 ? _mm_loadu_ps(base + 4 * x) : sample(l1, x);
        if (m > 0.0f)
          pix = _mm_add_ps(_mm_mul_ps(pix, _mm_set1_ps(1.0f - m)), _mm_mul_ps(sample(l2, x), _mm_set1_ps(m)));
        _mm_storeu_ps(dst + 4 * x, pix);
      }
    }
  });
  return out;
}

cv::Mat toGray(const cv::Mat& rgba) {
  cv::Mat g;
  cv::cvtColor(rgba, g, cv::COLOR_RGBA2GRAY);
  return g;
}

EdgesRef sobelEdges(const cv::Mat& gray, float threshold) {
  cv::Mat gx, gy;
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REFLECT_101);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REFLECT_101);
  EdgesRef e;
  cv::magnitude(gx, gy, e.magnitude);
  e.mask = e.magnitude > threshold;  // 255 where true
  e.mask /= 255;
  e.count = static_cast<uint32_t>(cv::countNonZero(e.mask));
  return e;
}

EarlyVisionRef runEarlyVision(const core::Frame& frame, core::Point2f gaze, const EarlyVisionSettings& s) {
  EarlyVisionRef r;
  r.working = resizeFrame(frame, s.width, s.height);
  r.pyramid = buildPyramid(r.working, s.levels);
  r.fovea = foveate(r.pyramid, gaze, s.radiusPx);
  r.gray = toGray(r.fovea);
  r.sharpGray = toGray(r.working);
  r.edges = sobelEdges(r.gray, s.sobelThreshold);
  return r;
}

}  // namespace saccade::vision::ref

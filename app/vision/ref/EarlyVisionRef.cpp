// Implementation of the early-vision CPU reference (EarlyVisionRef.h). The cpu backend's hot path:
// resize straight from the RGBA8 frame (with the sharp gray in the same pass), the foveation with
// the fovea's gray in the same pass, and one fused Sobel pass (magnitude, mask and count); rows
// split over cv::parallel_for_, buffers reused between frames when the caller keeps the result.
#include "vision/ref/EarlyVisionRef.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <emmintrin.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace saccade::vision::ref {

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

// cv::COLOR_RGBA2GRAY's weights, in its order (shaders/common/image.glsl grayOf uses the same):
// (0.299 R + 0.587 G) + 0.114 B with separate multiplies and adds.
inline float grayOf(__m128 rgba) {
  const __m128 m = _mm_mul_ps(rgba, _mm_set_ps(0.0f, 0.114f, 0.587f, 0.299f));
  const __m128 rg = _mm_add_ss(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 1, 1, 1)));
  return _mm_cvtss_f32(_mm_add_ss(rg, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 2, 2, 2))));
}

// a * (1 - w) + b * w per channel (separate multiplies and adds, as the kernels round).
inline __m128 lerp4(__m128 a, __m128 b, float w) {
  return _mm_add_ps(_mm_mul_ps(a, _mm_set1_ps(1.0f - w)), _mm_mul_ps(b, _mm_set1_ps(w)));
}

inline __m128 loadRgba8(const uint8_t* p, __m128 scale) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  const __m128i z = _mm_setzero_si128();
  const __m128i i32 = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(static_cast<int>(v)), z), z);
  return _mm_mul_ps(_mm_cvtepi32_ps(i32), scale);
}

// log2 of 4 normal floats > 0: exponent + Cephes' logf polynomial on the mantissa in
// [sqrt(1/2), sqrt(2)) (~1 ulp), in SSE2.
inline __m128 log2Fast4(__m128 x) {
  const __m128i bits = _mm_castps_si128(x);
  __m128i e = _mm_sub_epi32(_mm_srli_epi32(bits, 23), _mm_set1_epi32(127));
  __m128 m = _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(0x007fffff)), _mm_set1_epi32(0x3f800000)));
  const __m128 big = _mm_cmpgt_ps(m, _mm_set1_ps(1.41421356f));
  m = _mm_mul_ps(m, _mm_or_ps(_mm_and_ps(big, _mm_set1_ps(0.5f)), _mm_andnot_ps(big, _mm_set1_ps(1.0f))));
  e = _mm_sub_epi32(e, _mm_castps_si128(big));  // +1 where halved
  const __m128 f = _mm_sub_ps(m, _mm_set1_ps(1.0f));
  const __m128 z = _mm_mul_ps(f, f);
  __m128 y = _mm_set1_ps(7.0376836292e-2f);
  for (float c : {-1.1514610310e-1f, 1.1676998740e-1f, -1.2420140846e-1f, 1.4249322787e-1f, -1.6668057665e-1f,
                  2.0000714765e-1f, -2.4999993993e-1f, 3.3333331174e-1f})
    y = _mm_add_ps(_mm_mul_ps(y, f), _mm_set1_ps(c));
  y = _mm_sub_ps(_mm_mul_ps(_mm_mul_ps(y, f), z), _mm_mul_ps(_mm_set1_ps(0.5f), z));
  return _mm_add_ps(_mm_mul_ps(_mm_add_ps(f, y), _mm_set1_ps(1.44269504088896341f)), _mm_cvtepi32_ps(e));
}

inline int reflect101(int i, int n) {
  if (n == 1) return 0;
  if (i < 0) i = -i;
  if (i >= n) i = 2 * n - 2 - i;
  return i;
}

}  // namespace

void resizeFrameInto(const core::Frame& frame, int width, int height, cv::Mat& out, cv::Mat* gray) {
  // Vertical taps first on the 8-bit rows (one float row per output row), then horizontal: the
  // same bilinear weights as cv::resize INTER_LINEAR on the converted floats, within rounding.
  out.create(height, width, CV_32FC4);
  if (gray) gray->create(height, width, CV_32FC1);
  const auto tx = linearTaps(frame.width, width), ty = linearTaps(frame.height, height);
  const int sw = frame.width;
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& range) {
    std::vector<float> row(static_cast<size_t>(sw) * 4);
    const __m128 scale = _mm_set1_ps(1.0f / 255.0f);
    for (int y = range.start; y < range.end; ++y) {
      const LinearTap& b = ty[static_cast<size_t>(y)];
      const uint8_t* r0 = frame.rgba.data() + static_cast<size_t>(b.i0) * static_cast<size_t>(sw) * 4;
      const uint8_t* r1 = frame.rgba.data() + static_cast<size_t>(b.i1) * static_cast<size_t>(sw) * 4;
      int sx = 0;
      const __m128i z = _mm_setzero_si128();
      for (; sx + 4 <= sw; sx += 4) {  // 4 pixels (16 bytes) per step
        const __m128i p0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r0 + 4 * sx));
        const __m128i p1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r1 + 4 * sx));
        const __m128i lo0 = _mm_unpacklo_epi8(p0, z), hi0 = _mm_unpackhi_epi8(p0, z);
        const __m128i lo1 = _mm_unpacklo_epi8(p1, z), hi1 = _mm_unpackhi_epi8(p1, z);
        const __m128i a0[4] = {_mm_unpacklo_epi16(lo0, z), _mm_unpackhi_epi16(lo0, z), _mm_unpacklo_epi16(hi0, z), _mm_unpackhi_epi16(hi0, z)};
        const __m128i a1[4] = {_mm_unpacklo_epi16(lo1, z), _mm_unpackhi_epi16(lo1, z), _mm_unpacklo_epi16(hi1, z), _mm_unpackhi_epi16(hi1, z)};
        for (int k = 0; k < 4; ++k)
          _mm_storeu_ps(row.data() + 4 * (sx + k), lerp4(_mm_mul_ps(_mm_cvtepi32_ps(a0[k]), scale),
                                                        _mm_mul_ps(_mm_cvtepi32_ps(a1[k]), scale), b.w));
      }
      for (; sx < sw; ++sx)
        _mm_storeu_ps(row.data() + 4 * sx, lerp4(loadRgba8(r0 + 4 * sx, scale), loadRgba8(r1 + 4 * sx, scale), b.w));
      float* dst = out.ptr<float>(y);
      float* g = gray ? gray->ptr<float>(y) : nullptr;
      for (int x = 0; x < width; ++x) {
        const LinearTap& a = tx[static_cast<size_t>(x)];
        const __m128 pix = lerp4(_mm_loadu_ps(row.data() + 4 * a.i0), _mm_loadu_ps(row.data() + 4 * a.i1), a.w);
        _mm_storeu_ps(dst + 4 * x, pix);
        if (g) g[x] = grayOf(pix);
      }
    }
  });
}

cv::Mat resizeFrame(const core::Frame& frame, int width, int height) {
  cv::Mat out;
  resizeFrameInto(frame, width, height, out, nullptr);
  return out;
}

void buildPyramidInto(const cv::Mat& level0, int levels, std::vector<cv::Mat>& pyr) {
  pyr.resize(static_cast<size_t>(levels));
  pyr[0] = level0;
  for (int l = 1; l < levels; ++l) {
    const cv::Mat& prev = pyr[static_cast<size_t>(l - 1)];
    cv::Mat& next = pyr[static_cast<size_t>(l)];
    const int w = std::max(1, level0.cols >> l), h = std::max(1, level0.rows >> l);
    if (prev.cols == 2 * w && prev.rows == 2 * h) {
      // Exact halving: cv::resize INTER_LINEAR's taps are the 2x2 block with weights 1/2.
      next.create(h, w, CV_32FC4);
      cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& range) {
        for (int y = range.start; y < range.end; ++y) {
          const float* a = prev.ptr<float>(2 * y);
          const float* c = prev.ptr<float>(2 * y + 1);
          float* d = next.ptr<float>(y);
          for (int x = 0; x < w; ++x) {
            const __m128 top = lerp4(_mm_loadu_ps(a + 8 * x), _mm_loadu_ps(a + 8 * x + 4), 0.5f);
            const __m128 bottom = lerp4(_mm_loadu_ps(c + 8 * x), _mm_loadu_ps(c + 8 * x + 4), 0.5f);
            _mm_storeu_ps(d + 4 * x, lerp4(top, bottom, 0.5f));
          }
        }
      }, h >= 64 ? 4 : 1);
    } else {
      cv::resize(prev, next, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
    }
  }
}

void foveateInto(const std::vector<cv::Mat>& pyramid, core::Point2f gaze, float radiusPx, cv::Mat& out, cv::Mat* gray) {
  // Per row, each level the row blends is first interpolated vertically (one row of the level),
  // so a pixel's bilinear sample of that level is one horizontal lerp: the same weights as
  // sampling each level bilinearly at the pixel (foveate_blend.comp), within float rounding.
  const int W = pyramid[0].cols, H = pyramid[0].rows;
  const int L = static_cast<int>(pyramid.size());
  // Horizontal taps of every level, flat: level l's tap for pixel x at [l * W + x], indices in floats.
  struct Tap { int o0, o1; float w; };
  std::vector<Tap> tx(static_cast<size_t>(L) * static_cast<size_t>(W));
  std::vector<std::vector<LinearTap>> ty(static_cast<size_t>(L));
  for (int l = 0; l < L; ++l) {
    const auto t = linearTaps(pyramid[static_cast<size_t>(l)].cols, W);
    for (int x = 0; x < W; ++x)
      tx[static_cast<size_t>(l * W + x)] = {4 * t[static_cast<size_t>(x)].i0, 4 * t[static_cast<size_t>(x)].i1, t[static_cast<size_t>(x)].w};
    ty[static_cast<size_t>(l)] = linearTaps(pyramid[static_cast<size_t>(l)].rows, H);
  }
  const float maxLod = static_cast<float>(L - 1);
  const float logRadius = std::log2(radiusPx);
  out.create(H, W, CV_32FC4);
  if (gray) gray->create(H, W, CV_32FC1);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& range) {
    std::vector<float> lod(static_cast<size_t>(W + 3));
    std::vector<std::vector<float>> vrow(static_cast<size_t>(L));
    for (int l = 1; l < L; ++l) vrow[static_cast<size_t>(l)].resize(static_cast<size_t>(pyramid[static_cast<size_t>(l)].cols) * 4);
    for (int y = range.start; y < range.end; ++y) {
      const float dy = static_cast<float>(y) - gaze.y;
      // lod = clamp(log2(dist / r), 0, L-1) = 0.5 log2(dist^2) - log2(r); 0 at the gaze itself.
      __m128 lo4 = _mm_set1_ps(maxLod), hi4 = _mm_setzero_ps();
      const __m128 dy2 = _mm_set1_ps(dy * dy), gx = _mm_set1_ps(gaze.x), lr = _mm_set1_ps(logRadius);
      const __m128 zero = _mm_setzero_ps(), top = _mm_set1_ps(maxLod), half = _mm_set1_ps(0.5f);
      for (int x = 0; x < W; x += 4) {  // lod has room for W rounded up to 4
        const __m128 dx = _mm_sub_ps(_mm_add_ps(_mm_set1_ps(static_cast<float>(x)), _mm_set_ps(3, 2, 1, 0)), gx);
        const __m128 d2 = _mm_add_ps(_mm_mul_ps(dx, dx), dy2);
        const __m128 pos = _mm_cmpgt_ps(d2, zero);
        const __m128 safe = _mm_or_ps(_mm_and_ps(pos, d2), _mm_andnot_ps(pos, _mm_set1_ps(1.0f)));
        __m128 v = _mm_sub_ps(_mm_mul_ps(half, log2Fast4(safe)), lr);
        v = _mm_and_ps(pos, _mm_min_ps(_mm_max_ps(v, zero), top));
        _mm_storeu_ps(lod.data() + x, v);
        if (x + 4 > W) {  // the last lanes past W do not count
          alignas(16) float t[4];
          _mm_store_ps(t, v);
          for (int k = W - x; k < 4; ++k) t[k] = t[0];
          v = _mm_load_ps(t);
        }
        lo4 = _mm_min_ps(lo4, v);
        hi4 = _mm_max_ps(hi4, v);
      }
      alignas(16) float los[4], his[4];
      _mm_store_ps(los, lo4);
      _mm_store_ps(his, hi4);
      const float lodMin = std::min({los[0], los[1], los[2], los[3]});
      const float lodMax = std::max({his[0], his[1], his[2], his[3]});
      const int l1Min = static_cast<int>(lodMin), lMax = std::min(L - 1, static_cast<int>(lodMax) + 1);
      for (int l = std::max(1, l1Min); l <= lMax; ++l) {
        const cv::Mat& lv = pyramid[static_cast<size_t>(l)];
        const LinearTap& b = ty[static_cast<size_t>(l)][static_cast<size_t>(y)];
        const float* r0 = lv.ptr<float>(b.i0);
        const float* r1 = lv.ptr<float>(b.i1);
        float* v = vrow[static_cast<size_t>(l)].data();
        for (int x = 0; x < lv.cols; ++x) _mm_storeu_ps(v + 4 * x, lerp4(_mm_loadu_ps(r0 + 4 * x), _mm_loadu_ps(r1 + 4 * x), b.w));
      }
      const float* base = pyramid[0].ptr<float>(y);
      float* dst = out.ptr<float>(y);
      float* g = gray ? gray->ptr<float>(y) : nullptr;
      const float* vr[8] = {};
      for (int l = 1; l < L && l < 8; ++l) vr[l] = vrow[static_cast<size_t>(l)].data();
      auto sample = [&](const Tap* t, const float* v, int x) {
        return lerp4(_mm_loadu_ps(v + t[x].o0), _mm_loadu_ps(v + t[x].o1), t[x].w);
      };
      // Spans of pixels with the same lower level (lod grows with the distance from the gaze, so a
      // row has few): no per-pixel level dispatch.
      for (int x = 0; x < W;) {
        const int l1 = static_cast<int>(lod[static_cast<size_t>(x)]);
        int xe = x + 1;
        while (xe < W && static_cast<int>(lod[static_cast<size_t>(xe)]) == l1) ++xe;
        const int l2 = std::min(l1 + 1, L - 1);
        const Tap* t1 = tx.data() + static_cast<size_t>(l1 * W);
        const Tap* t2 = tx.data() + static_cast<size_t>(l2 * W);
        const float* v1 = vr[l1];
        const float* v2 = l2 == 0 ? base : vr[l2];
        const float f1 = static_cast<float>(l1);
        for (; x < xe; ++x) {
          const float m = lod[static_cast<size_t>(x)] - f1;
          __m128 pix = l1 == 0 ? _mm_loadu_ps(base + 4 * x) : sample(t1, v1, x);
          if (m > 0.0f) pix = lerp4(pix, sample(t2, v2, x), m);
          _mm_storeu_ps(dst + 4 * x, pix);
          if (g) g[x] = grayOf(pix);
        }
      }
    }
  });
}

void sobelEdgesInto(const cv::Mat& gray, float threshold, EdgesRef& e) {
  // One pass: the 3x3 Sobel of edges_sobel.comp (BORDER_REFLECT_101), magnitude, mask, count.
  const int W = gray.cols, H = gray.rows;
  e.magnitude.create(H, W, CV_32FC1);
  e.mask.create(H, W, CV_8UC1);
  std::vector<uint32_t> counts(static_cast<size_t>(H), 0);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const float* __restrict a = gray.ptr<float>(reflect101(y - 1, H));
      const float* __restrict b = gray.ptr<float>(y);
      const float* __restrict c = gray.ptr<float>(reflect101(y + 1, H));
      float* __restrict mag = e.magnitude.ptr<float>(y);
      uint8_t* __restrict mask = e.mask.ptr<uint8_t>(y);
      auto at = [&](int x) {
        const int xl = reflect101(x - 1, W), xr = reflect101(x + 1, W);
        const float gx = (a[xr] - a[xl]) + 2.0f * (b[xr] - b[xl]) + (c[xr] - c[xl]);
        const float gy = (c[xl] - a[xl]) + 2.0f * (c[x] - a[x]) + (c[xr] - a[xr]);
        mag[x] = std::sqrt(gx * gx + gy * gy);
      };
      at(0);
      // Interior 4 pixels per step (explicit SSE: std::sqrt's errno path keeps the compiler scalar).
      int x = 1;
      const __m128 two = _mm_set1_ps(2.0f);
      for (; x + 4 <= W - 1; x += 4) {
        const __m128 al = _mm_loadu_ps(a + x - 1), am = _mm_loadu_ps(a + x), ar = _mm_loadu_ps(a + x + 1);
        const __m128 bl = _mm_loadu_ps(b + x - 1), br = _mm_loadu_ps(b + x + 1);
        const __m128 cl = _mm_loadu_ps(c + x - 1), cm = _mm_loadu_ps(c + x), cr = _mm_loadu_ps(c + x + 1);
        const __m128 gx = _mm_add_ps(_mm_add_ps(_mm_sub_ps(ar, al), _mm_mul_ps(two, _mm_sub_ps(br, bl))), _mm_sub_ps(cr, cl));
        const __m128 gy = _mm_add_ps(_mm_add_ps(_mm_sub_ps(cl, al), _mm_mul_ps(two, _mm_sub_ps(cm, am))), _mm_sub_ps(cr, ar));
        _mm_storeu_ps(mag + x, _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(gx, gx), _mm_mul_ps(gy, gy))));
      }
      for (; x < W - 1; ++x) at(x);
      if (W > 1) at(W - 1);
      uint32_t n = 0;
      const __m128 thr = _mm_set1_ps(threshold);
      x = 0;
      for (; x + 4 <= W; x += 4) {
        const int bits = _mm_movemask_ps(_mm_cmpgt_ps(_mm_loadu_ps(mag + x), thr));
        for (int k = 0; k < 4; ++k) mask[x + k] = static_cast<uint8_t>((bits >> k) & 1);
        n += static_cast<uint32_t>((0x4332322132212110ull >> (4 * bits)) & 0xfu);  // popcount of 4 bits (no popcnt in baseline x86-64)
      }
      for (; x < W; ++x) {
        const uint8_t m = mag[x] > threshold ? 1 : 0;
        mask[x] = m;
        n += m;
      }
      counts[static_cast<size_t>(y)] = n;
    }
  });
  e.count = 0;
  for (uint32_t n : counts) e.count += n;
}

void runEarlyVision(const core::Frame& frame, core::Point2f gaze, const EarlyVisionSettings& s, EarlyVisionRef& r) {
  resizeFrameInto(frame, s.width, s.height, r.working, &r.sharpGray);
  buildPyramidInto(r.working, s.levels, r.pyramid);
  foveateInto(r.pyramid, gaze, s.radiusPx, r.fovea, &r.gray);
  sobelEdgesInto(r.gray, s.sobelThreshold, r.edges);
}

EarlyVisionRef runEarlyVision(const core::Frame& frame, core::Point2f gaze, const EarlyVisionSettings& s) {
  EarlyVisionRef r;
  runEarlyVision(frame, gaze, s, r);
  return r;
}

}  // namespace saccade::vision::ref

// Implementation of the early-vision CPU reference (EarlyVisionRef.h). The cpu backend's hot path:
// resize straight from the RGBA8 frame (with the sharp gray of each row while it is in cache), the
// foveation with the fovea's gray the same way, and one fused Sobel pass (magnitude, mask and
// count); SSE, with AVX2 for the horizontal resampling, the blends and the gray where the CPU has
// it (bit-identical); rows split over cv::parallel_for_, buffers reused between frames when the
// caller keeps the result.
#include "vision/ref/EarlyVisionRef.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <immintrin.h>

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

// GCC vector types: the lod and Sobel rows below are one source for SSE2 (4 lanes) and AVX2 (8 lanes).
typedef float v4f __attribute__((vector_size(16)));
typedef int32_t v4i __attribute__((vector_size(16)));
typedef float v8f __attribute__((vector_size(32)));
typedef int32_t v8i __attribute__((vector_size(32)));

// x = log2(x) for normal floats > 0: exponent + Cephes' logf polynomial on the mantissa in
// [sqrt(1/2), sqrt(2)) (~1 ulp). In place: a 32-byte vector return would change the ABI.
template <typename V, typename I>
inline __attribute__((always_inline)) void log2Fast(V& x) {
  const I bits = (I)x;
  I e = (bits >> 23) - 127;
  V m = (V)((bits & 0x007fffff) | 0x3f800000);
  const I big = m > 1.41421356f;
  m = m * (big ? V{} + 0.5f : V{} + 1.0f);
  e = e - big;  // +1 where halved
  const V f = m - 1.0f;
  const V z = f * f;
  V y = V{} + 7.0376836292e-2f;
  for (float c : {-1.1514610310e-1f, 1.1676998740e-1f, -1.2420140846e-1f, 1.4249322787e-1f, -1.6668057665e-1f,
                  2.0000714765e-1f, -2.4999993993e-1f, 3.3333331174e-1f})
    y = y * f + c;
  y = y * f * z - 0.5f * z;
  x = (f + y) * 1.44269504088896341f + __builtin_convertvector(e, V);
}

// lod = clamp(log2(dist / r), 0, L-1) = 0.5 log2(dist^2) - log2(r) of pixels [0, W) of one row (0
// at the gaze itself) into lod (room for W rounded up to 8), and their min and max.
template <typename V, typename I>
inline __attribute__((always_inline)) void lodRow(float dy2, float gx, float logRadius, float maxLod, int W, float* lod,
                                                  float& lodMin, float& lodMax) {
  constexpr int N = static_cast<int>(sizeof(V) / sizeof(float));
  V lane;
  for (int k = 0; k < N; ++k) lane[k] = static_cast<float>(k);
  V lo = V{} + maxLod, hi = V{};
  for (int x = 0; x < W; x += N) {
    const V dx = (static_cast<float>(x) + lane) - gx;
    const V d2 = dx * dx + dy2;
    const I pos = d2 > 0.0f;
    V v = pos ? d2 : V{} + 1.0f;
    log2Fast<V, I>(v);
    v = 0.5f * v - logRadius;
    v = v > 0.0f ? v : V{};
    v = v < maxLod ? v : V{} + maxLod;
    v = pos ? v : V{};
    std::memcpy(lod + x, &v, sizeof v);
    for (int k = W - x; k < N; ++k) v[k] = v[0];  // the last lanes past W do not count
    lo = lo < v ? lo : v;
    hi = hi > v ? hi : v;
  }
  lodMin = lo[0], lodMax = hi[0];
  for (int k = 1; k < N; ++k) lodMin = std::min(lodMin, lo[k]), lodMax = std::max(lodMax, hi[k]);
}

inline void sqrtInPlace(v4f& x) { x = (v4f)_mm_sqrt_ps((__m128)x); }
__attribute__((target("avx2"))) inline void sqrtInPlace(v8f& x) { x = (v8f)_mm256_sqrt_ps((__m256)x); }

// Sobel magnitudes of the interior pixels [x, W - 1) of row b between rows a and c, a vector at a
// time (returns where it stopped); explicit SIMD, as std::sqrt's errno path keeps the compiler scalar.
template <typename V>
inline __attribute__((always_inline)) int sobelRow(const float* a, const float* b, const float* c, float* mag, int x,
                                                   int W) {
  constexpr int N = static_cast<int>(sizeof(V) / sizeof(float));
  for (; x + N <= W - 1; x += N) {
    V al, am, ar, bl, br, cl, cm, cr;
    std::memcpy(&al, a + x - 1, sizeof al), std::memcpy(&am, a + x, sizeof am), std::memcpy(&ar, a + x + 1, sizeof ar);
    std::memcpy(&bl, b + x - 1, sizeof bl), std::memcpy(&br, b + x + 1, sizeof br);
    std::memcpy(&cl, c + x - 1, sizeof cl), std::memcpy(&cm, c + x, sizeof cm), std::memcpy(&cr, c + x + 1, sizeof cr);
    const V gx = ((ar - al) + 2.0f * (br - bl)) + (cr - cl);
    const V gy = ((cl - al) + 2.0f * (cm - am)) + (cr - ar);
    V m = gx * gx + gy * gy;
    sqrtInPlace(m);
    std::memcpy(mag + x, &m, sizeof m);
  }
  return x;
}

inline int reflect101(int i, int n) {
  if (n == 1) return 0;
  if (i < 0) i = -i;
  if (i >= n) i = 2 * n - 2 - i;
  return i;
}

// AVX2 versions of the per-pixel steps, two RGBA pixels per register: the same operations in the
// same order per channel as lerp4 and grayOf (no FMA), so the values are bit-identical.
bool hasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

// A bilinear tap along x of a pyramid level's interpolated row: offsets in floats, weight of o1.
struct Tap { int o0, o1; float w; };

// Pixels k = 0, 1: a_k * (1 - w_k) + b_k * w_k.
__attribute__((target("avx2"))) inline __m256 lerp4x2(const float* a0, const float* b0, float w0, const float* a1,
                                                      const float* b1, float w1) {
  const __m256 w = _mm256_set_m128(_mm_set1_ps(w1), _mm_set1_ps(w0));
  return _mm256_add_ps(_mm256_mul_ps(_mm256_loadu2_m128(a1, a0), _mm256_sub_ps(_mm256_set1_ps(1.0f), w)),
                       _mm256_mul_ps(_mm256_loadu2_m128(b1, b0), w));
}

// Pixels [x, xe) (pairs; returns where it stopped) of a span blending levels l1 >= 1 and l1 + 1:
// each level's horizontal sample, then the blend by m = lod - l1, as foveateInto's scalar loop
// (whose blend is skipped where m = 0: m = 0 gives the same value, the samples being finite).
__attribute__((target("avx2"))) int blendSpanAvx2(const Tap* t1, const float* v1, const Tap* t2, const float* v2,
                                                  const float* lod, float f1, float* dst, int x, int xe) {
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256i rep = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
  for (; x + 2 <= xe; x += 2) {
    const Tap &a1 = t1[x], &b1 = t1[x + 1], &a2 = t2[x], &b2 = t2[x + 1];
    const __m256 s1 = lerp4x2(v1 + a1.o0, v1 + a1.o1, a1.w, v1 + b1.o0, v1 + b1.o1, b1.w);
    const __m256 s2 = lerp4x2(v2 + a2.o0, v2 + a2.o1, a2.w, v2 + b2.o0, v2 + b2.o1, b2.w);
    const __m128 m2 = _mm_sub_ps(_mm_setr_ps(lod[x], lod[x + 1], 0.0f, 0.0f), _mm_set1_ps(f1));
    const __m256 m = _mm256_permutevar8x32_ps(_mm256_castps128_ps256(m2), rep);
    _mm256_storeu_ps(dst + 4 * x, _mm256_add_ps(_mm256_mul_ps(s1, _mm256_sub_ps(one, m)), _mm256_mul_ps(s2, m)));
  }
  return x;
}

// Pixels [0, n) (pairs; returns where it stopped) of a row resampled along x by `taps` (pixel indices).
__attribute__((target("avx2"))) int resampleRowAvx2(const float* row, const LinearTap* taps, float* dst, int n) {
  int x = 0;
  for (; x + 2 <= n; x += 2) {
    const LinearTap &a = taps[x], &b = taps[x + 1];
    _mm256_storeu_ps(dst + 4 * x, lerp4x2(row + 4 * a.i0, row + 4 * a.i1, a.w, row + 4 * b.i0, row + 4 * b.i1, b.w));
  }
  return x;
}

__attribute__((target("avx2"))) int sobelRowAvx2(const float* a, const float* b, const float* c, float* mag, int x,
                                                 int W) {
  return sobelRow<v8f>(a, b, c, mag, x, W);
}

__attribute__((target("avx2"))) void lodRowAvx2(float dy2, float gx, float logRadius, float maxLod, int W, float* lod,
                                                float& lodMin, float& lodMax) {
  lodRow<v8f, v8i>(dy2, gx, logRadius, maxLod, W, lod, lodMin, lodMax);
}

// Source pixels [0, sw) (pairs; returns where it stopped) of the resize's vertical pass: RGBA8 rows
// r0 and r1 to floats times `scale`, lerped by w (resizeFrameInto's operations, bit-identical).
__attribute__((target("avx2"))) int verticalRowAvx2(const uint8_t* r0, const uint8_t* r1, float w, float* row, int sw) {
  const __m256 scale = _mm256_set1_ps(1.0f / 255.0f), wa = _mm256_set1_ps(1.0f - w), wb = _mm256_set1_ps(w);
  int sx = 0;
  for (; sx + 2 <= sw; sx += 2) {
    const __m256 p0 = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(r0 + 4 * sx))));
    const __m256 p1 = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(r1 + 4 * sx))));
    _mm256_storeu_ps(row + 4 * sx, _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(p0, scale), wa), _mm256_mul_ps(_mm256_mul_ps(p1, scale), wb)));
  }
  return sx;
}

// n floats of r0 * (1 - w) + r1 * w into v.
__attribute__((target("avx2"))) void lerpRowAvx2(const float* r0, const float* r1, float w, float* v, int n) {
  const __m256 wa = _mm256_set1_ps(1.0f - w), wb = _mm256_set1_ps(w);
  int i = 0;
  for (; i + 8 <= n; i += 8)
    _mm256_storeu_ps(v + i, _mm256_add_ps(_mm256_mul_ps(_mm256_loadu_ps(r0 + i), wa), _mm256_mul_ps(_mm256_loadu_ps(r1 + i), wb)));
  for (; i < n; i += 4) _mm_storeu_ps(v + i, lerp4(_mm_loadu_ps(r0 + i), _mm_loadu_ps(r1 + i), w));
}

// The gray of n RGBA pixels, 4 at a time: channels gathered by unpacks, then grayOf's sums.
__attribute__((target("avx2"))) void grayRowAvx2(const float* rgba, float* g, int n) {
  const __m256 wrg = _mm256_setr_ps(0.299f, 0.299f, 0.587f, 0.587f, 0.299f, 0.299f, 0.587f, 0.587f);
  const __m256 wb = _mm256_set1_ps(0.114f);
  const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 0, 0, 0, 0);
  int x = 0;
  for (; x + 4 <= n; x += 4) {
    const __m256 p01 = _mm256_loadu_ps(rgba + 4 * x), p23 = _mm256_loadu_ps(rgba + 4 * x + 8);
    const __m256 rg = _mm256_mul_ps(_mm256_unpacklo_ps(p01, p23), wrg);  // R0 R2 G0 G2 | R1 R3 G1 G3, weighted
    const __m256 b = _mm256_mul_ps(_mm256_unpackhi_ps(p01, p23), wb);    // B0 B2 A0 A2 | B1 B3 A1 A3, weighted
    const __m256 sum = _mm256_add_ps(_mm256_add_ps(rg, _mm256_permute_ps(rg, _MM_SHUFFLE(1, 0, 3, 2))), b);
    _mm_storeu_ps(g + x, _mm256_castps256_ps128(_mm256_permutevar8x32_ps(sum, order)));
  }
  for (; x < n; ++x) g[x] = grayOf(_mm_loadu_ps(rgba + 4 * x));
}

}  // namespace

void resizeFrameInto(const core::Frame& frame, int width, int height, cv::Mat& out, cv::Mat* gray) {
  // Vertical taps first on the 8-bit rows (one float row per output row), then horizontal: the
  // same bilinear weights as cv::resize INTER_LINEAR on the converted floats, within rounding.
  out.create(height, width, CV_32FC4);
  if (gray) gray->create(height, width, CV_32FC1);
  const auto tx = linearTaps(frame.width, width), ty = linearTaps(frame.height, height);
  const int sw = frame.width;
  const bool avx2 = hasAvx2();
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& range) {
    std::vector<float> row(static_cast<size_t>(sw) * 4);
    const __m128 scale = _mm_set1_ps(1.0f / 255.0f);
    for (int y = range.start; y < range.end; ++y) {
      const LinearTap& b = ty[static_cast<size_t>(y)];
      const uint8_t* r0 = frame.rgba.data() + static_cast<size_t>(b.i0) * static_cast<size_t>(sw) * 4;
      const uint8_t* r1 = frame.rgba.data() + static_cast<size_t>(b.i1) * static_cast<size_t>(sw) * 4;
      int sx = avx2 ? verticalRowAvx2(r0, r1, b.w, row.data(), sw) : 0;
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
      for (int x = avx2 ? resampleRowAvx2(row.data(), tx.data(), dst, width) : 0; x < width; ++x) {
        const LinearTap& a = tx[static_cast<size_t>(x)];
        _mm_storeu_ps(dst + 4 * x, lerp4(_mm_loadu_ps(row.data() + 4 * a.i0), _mm_loadu_ps(row.data() + 4 * a.i1), a.w));
      }
      if (g && avx2)
        grayRowAvx2(dst, g, width);
      else if (g)
        for (int x = 0; x < width; ++x) g[x] = grayOf(_mm_loadu_ps(dst + 4 * x));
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
  // Horizontal taps of every level, flat: level l's tap for pixel x at [l * W + x].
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
  const bool avx2 = hasAvx2();
  out.create(H, W, CV_32FC4);
  if (gray) gray->create(H, W, CV_32FC1);
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& range) {
    std::vector<float> lod(static_cast<size_t>(W + 7));
    std::vector<std::vector<float>> vrow(static_cast<size_t>(L));
    for (int l = 1; l < L; ++l) vrow[static_cast<size_t>(l)].resize(static_cast<size_t>(pyramid[static_cast<size_t>(l)].cols) * 4);
    for (int y = range.start; y < range.end; ++y) {
      const float dy = static_cast<float>(y) - gaze.y;
      float lodMin = 0, lodMax = 0;
      if (avx2)
        lodRowAvx2(dy * dy, gaze.x, logRadius, maxLod, W, lod.data(), lodMin, lodMax);
      else
        lodRow<v4f, v4i>(dy * dy, gaze.x, logRadius, maxLod, W, lod.data(), lodMin, lodMax);
      const int l1Min = static_cast<int>(lodMin), lMax = std::min(L - 1, static_cast<int>(lodMax) + 1);
      for (int l = std::max(1, l1Min); l <= lMax; ++l) {
        const cv::Mat& lv = pyramid[static_cast<size_t>(l)];
        const LinearTap& b = ty[static_cast<size_t>(l)][static_cast<size_t>(y)];
        const float* r0 = lv.ptr<float>(b.i0);
        const float* r1 = lv.ptr<float>(b.i1);
        float* v = vrow[static_cast<size_t>(l)].data();
        if (avx2)
          lerpRowAvx2(r0, r1, b.w, v, 4 * lv.cols);
        else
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
        if (avx2 && l1 > 0) x = blendSpanAvx2(t1, v1, t2, v2, lod.data(), f1, dst, x, xe);
        for (; x < xe; ++x) {
          const float m = lod[static_cast<size_t>(x)] - f1;
          __m128 pix = l1 == 0 ? _mm_loadu_ps(base + 4 * x) : sample(t1, v1, x);
          if (m > 0.0f) pix = lerp4(pix, sample(t2, v2, x), m);
          _mm_storeu_ps(dst + 4 * x, pix);
        }
      }
      if (g && avx2)
        grayRowAvx2(dst, g, W);
      else if (g)
        for (int x = 0; x < W; ++x) g[x] = grayOf(_mm_loadu_ps(dst + 4 * x));
    }
  });
}

void sobelEdgesInto(const cv::Mat& gray, float threshold, EdgesRef& e) {
  // One pass: the 3x3 Sobel of edges_sobel.comp (BORDER_REFLECT_101), magnitude, mask, count.
  const int W = gray.cols, H = gray.rows;
  e.magnitude.create(H, W, CV_32FC1);
  e.mask.create(H, W, CV_8UC1);
  e.words.resize(static_cast<size_t>(W) * static_cast<size_t>(H));
  std::vector<uint32_t> counts(static_cast<size_t>(H), 0);
  const bool avx2 = hasAvx2();
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& range) {
    for (int y = range.start; y < range.end; ++y) {
      const float* __restrict a = gray.ptr<float>(reflect101(y - 1, H));
      const float* __restrict b = gray.ptr<float>(y);
      const float* __restrict c = gray.ptr<float>(reflect101(y + 1, H));
      float* __restrict mag = e.magnitude.ptr<float>(y);
      uint8_t* __restrict mask = e.mask.ptr<uint8_t>(y);
      uint32_t* __restrict words = e.words.data() + static_cast<size_t>(y) * static_cast<size_t>(W);
      auto at = [&](int x) {
        const int xl = reflect101(x - 1, W), xr = reflect101(x + 1, W);
        const float gx = (a[xr] - a[xl]) + 2.0f * (b[xr] - b[xl]) + (c[xr] - c[xl]);
        const float gy = (c[xl] - a[xl]) + 2.0f * (c[x] - a[x]) + (c[xr] - a[xr]);
        mag[x] = std::sqrt(gx * gx + gy * gy);
      };
      at(0);
      // Interior pixels 8 (AVX2) and 4 at a time.
      int x = sobelRow<v4f>(a, b, c, mag, avx2 ? sobelRowAvx2(a, b, c, mag, 1, W) : 1, W);
      for (; x < W - 1; ++x) at(x);
      if (W > 1) at(W - 1);
      uint32_t n = 0;
      const __m128 thr = _mm_set1_ps(threshold);
      x = 0;
      for (; x + 4 <= W; x += 4) {
        const __m128 gt = _mm_cmpgt_ps(_mm_loadu_ps(mag + x), thr);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(words + x), _mm_srli_epi32(_mm_castps_si128(gt), 31));
        const int bits = _mm_movemask_ps(gt);
        for (int k = 0; k < 4; ++k) mask[x + k] = static_cast<uint8_t>((bits >> k) & 1);
        n += static_cast<uint32_t>((0x4332322132212110ull >> (4 * bits)) & 0xfu);  // popcount of 4 bits (no popcnt in baseline x86-64)
      }
      for (; x < W; ++x) {
        const uint8_t m = mag[x] > threshold ? 1 : 0;
        mask[x] = m;
        words[x] = m;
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

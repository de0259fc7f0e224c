// Implementation of the CNN CPU reference (CnnRef.h).
#include "vision/ref/CnnRef.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

#include <immintrin.h>

#include <opencv2/core/utility.hpp>

namespace saccade::vision::ref {

namespace {
inline float sigm(float x) { return 1.0f / (1.0f + std::exp(-x)); }
// Sigmoid over a row, vectorisable: exp(-z) by Cephes-style range reduction (2^n * e^r, |r| <= ln2/2)
// and a degree-6 polynomial, ~2 ulp; the per-patch oracle above keeps std::exp. Differences
// against it stay near 1e-7 (test: dense vs per-patch < 1e-5).
inline __attribute__((always_inline)) void sigmoidRow(const float* z, float bias, float* out, int n) {
  for (int i = 0; i < n; ++i) {
    float x = -(z[i] + bias);
    x = x < -87.0f ? -87.0f : (x > 87.0f ? 87.0f : x);
    const float t = x * 1.44269504088896341f + 0.5f;
    int k = static_cast<int>(t);
    k -= (static_cast<float>(k) > t) ? 1 : 0;  // floor
    const float fk = static_cast<float>(k);
    float r = x - fk * 0.693359375f;
    r -= fk * -2.12194440e-4f;
    float p = 1.9875691500e-4f;
    p = p * r + 1.3981999507e-3f;
    p = p * r + 8.3334519073e-3f;
    p = p * r + 4.1665795894e-2f;
    p = p * r + 1.6666665459e-1f;
    p = p * r + 5.0000001201e-1f;
    const float e = p * r * r + r + 1.0f;
    uint32_t bits = static_cast<uint32_t>(k + 127) << 23;
    float scale;
    std::memcpy(&scale, &bits, 4);
    out[i] = 1.0f / (1.0f + e * scale);
  }
}
inline int clampi(int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); }
constexpr int kHalf = kCnnPatch / 2;  // 15: the patch spans [c-15, c+14]
}  // namespace

void extractPatch(const float* gray, int W, int H, CnnSample s, float* out) {
  const int cx = std::min(static_cast<int>(std::min<uint32_t>(s.x, 1u << 30)), W - 1);
  const int cy = std::min(static_cast<int>(std::min<uint32_t>(s.y, 1u << 30)), H - 1);
  for (int r = 0; r < kCnnPatch; ++r) {
    const float* row = gray + static_cast<size_t>(clampi(cy - kHalf + r, 0, H - 1)) * static_cast<size_t>(W);
    for (int c = 0; c < kCnnPatch; ++c) out[r * kCnnPatch + c] = row[clampi(cx - kHalf + c, 0, W - 1)];
  }
}

void extractPatch(const cv::Mat& gray, CnnSample s, float* out) {
  assert(gray.type() == CV_32FC1 && gray.isContinuous() && "gray must be a continuous CV_32FC1 image");
  extractPatch(gray.ptr<float>(0), gray.cols, gray.rows, s, out);
}

std::array<float, kCnnClasses> cnnForward(const CnnWeights& w, const float* x) {
  // conv1 + sigmoid, then 2x2 mean pool.
  const int M1 = w.layout.maps1, M2 = w.layout.maps2, NF = w.layout.features();
  float a1[kCnnMaxMaps][kCnnConv1][kCnnConv1];
  for (int m = 0; m < M1; ++m) {
    const float* k = w.w1() + m * kCnnK1 * kCnnK1;
    for (int y = 0; y < kCnnConv1; ++y)
      for (int xx = 0; xx < kCnnConv1; ++xx) {
        float z = 0.0f;
        for (int u = 0; u < kCnnK1; ++u)
          for (int v = 0; v < kCnnK1; ++v) z += x[(y + u) * kCnnPatch + xx + v] * k[u * kCnnK1 + v];
        a1[m][y][xx] = sigm(z + w.b1()[m]);
      }
  }
  float p1[kCnnMaxMaps][kCnnPool1][kCnnPool1];
  for (int m = 0; m < M1; ++m)
    for (int y = 0; y < kCnnPool1; ++y)
      for (int xx = 0; xx < kCnnPool1; ++xx)
        p1[m][y][xx] = 0.25f * (a1[m][2 * y][2 * xx] + a1[m][2 * y][2 * xx + 1] + a1[m][2 * y + 1][2 * xx] +
                                a1[m][2 * y + 1][2 * xx + 1]);
  // conv2 (every output map sums over all input maps) + sigmoid, then pool into the features.
  float fv[kCnnMaxMaps * kCnnPool2 * kCnnPool2];
  for (int n = 0; n < M2; ++n) {
    float a2[kCnnConv2][kCnnConv2];
    for (int y = 0; y < kCnnConv2; ++y)
      for (int xx = 0; xx < kCnnConv2; ++xx) {
        float z = 0.0f;
        for (int m = 0; m < M1; ++m) {
          const float* k = w.w2() + (n * M1 + m) * kCnnK2 * kCnnK2;
          for (int u = 0; u < kCnnK2; ++u)
            for (int v = 0; v < kCnnK2; ++v) z += p1[m][y + u][xx + v] * k[u * kCnnK2 + v];
        }
        a2[y][xx] = sigm(z + w.b2()[n]);
      }
    for (int r = 0; r < kCnnPool2; ++r)
      for (int c = 0; c < kCnnPool2; ++c)
        fv[cnnFeatureIndex(n, r, c)] = 0.25f * (a2[2 * r][2 * c] + a2[2 * r][2 * c + 1] + a2[2 * r + 1][2 * c] +
                                                a2[2 * r + 1][2 * c + 1]);
  }
  std::array<float, kCnnClasses> o{};
  for (int j = 0; j < kCnnClasses; ++j) {
    float z = 0.0f;
    for (int f = 0; f < NF; ++f) z += w.wf()[j * NF + f] * fv[f];
    o[static_cast<size_t>(j)] = sigm(z + w.bf()[j]);
  }
  return o;
}

void cnnForwardBatch(const CnnWeights& w, std::span<const float> patches, std::span<float> scores) {
  const size_t n = patches.size() / kCnnPatchPixels;
  assert(scores.size() >= n * kCnnClasses && "scores too small");
  for (size_t i = 0; i < n; ++i) {
    const auto o = cnnForward(w, patches.data() + i * kCnnPatchPixels);
    std::copy(o.begin(), o.end(), scores.begin() + static_cast<std::ptrdiff_t>(i * kCnnClasses));
  }
}

uint32_t argmaxClass(const float* s) {
  uint32_t best = 0;
  for (uint32_t j = 1; j < kCnnClasses; ++j)
    if (s[j] > s[best]) best = j;
  return best;
}

namespace {

// The dense path's maps are computed only where some sample needs them: per map row, the x-runs
// covered by the samples' rectangles. With the patch top-left at the clamped centre (ox, oy) in
// region coordinates, a sample reads conv2 outputs T in [oy, oy+19) x [ox, ox+19), pooled maps Q
// in [oy, oy+25) x [ox, ox+25) and conv1 outputs S in [oy, oy+26) x [ox, ox+26); the region's
// gray in [oy, oy+30) x [ox, ox+30). Each set contains what the next layer reads.
constexpr int kSpanT = 2 * (kCnnConv2 - 1) + 1;            // 19
constexpr int kSpanQ = kSpanT + 2 * (kCnnK2 - 1);          // 25
constexpr int kSpanS = kSpanQ + 1;                         // 26

struct Run { int x0, x1; };
// The runs of every row of one map: runs[start[y] .. start[y+1]).
struct RowRuns {
  std::vector<Run> runs;
  std::vector<int> start;
  // bits: rows x words bitmap of the sample origins whose rectangle covers the row; a set bit x
  // covers [x, x + span), clipped to `width`.
  void build(const std::vector<uint64_t>& bits, int words, int rows, int span, int width) {
    runs.clear();
    start.assign(static_cast<size_t>(rows) + 1, 0);
    for (int y = 0; y < rows; ++y) {
      start[static_cast<size_t>(y)] = static_cast<int>(runs.size());
      int a = -1, b = -1;
      for (int w = 0; w < words; ++w) {
        uint64_t word = bits[static_cast<size_t>(y * words + w)];
        while (word) {
          const int x = w * 64 + __builtin_ctzll(word);
          word &= word - 1;
          if (x <= b) {
            b = std::max(b, std::min(x + span, width));
          } else {
            if (b > a) runs.push_back({a, b});
            a = x;
            b = std::min(x + span, width);
          }
        }
      }
      if (b > a) runs.push_back({a, b});
    }
    start[static_cast<size_t>(rows)] = static_cast<int>(runs.size());
  }
  std::span<const Run> row(int y) const {
    return {runs.data() + start[static_cast<size_t>(y)], runs.data() + start[static_cast<size_t>(y) + 1]};
  }
};

// Scratch reused from frame to frame (one per calling thread): no allocation once warm.
struct DenseScratch {
  // The buffers only grow: std::vector::resize would zero-fill whatever a frame's region adds
  // over the previous frame's (memset was 3% of the eval bench's CPU samples, on the calling thread),
  // and every value the layers read is written first.
  static void growTo(std::vector<float>& v, size_t n) {
    if (v.size() < n) v.resize(n);
  }
  std::vector<float> region, s1, p1, t2;
  std::vector<uint64_t> origin, dT, dQ, dS;
  RowRuns runsT, runsQ, runsS;
};

// The row kernels, compiled for AVX2 and baseline x86-64 (chosen at load time). No FMA: both
// clones round exactly like the per-patch oracle's separate multiply and add.
__attribute__((target_clones("avx2", "default")))
void conv1Row(const float* region, int Rw, int M1, const float* w, const float* b, std::span<const Run> runs,
              float* acc, float* s1, size_t plane) {
  for (int m = 0; m < M1; ++m) {
    const float* k = w + m * kCnnK1 * kCnnK1;
    float* out = s1 + plane * static_cast<size_t>(m);
    for (const Run& r : runs) {
      const int n = r.x1 - r.x0;
      float* a = acc + r.x0;
      for (int x = 0; x < n; ++x) a[x] = 0.0f;
      for (int u = 0; u < kCnnK1; ++u) {
        const float* src = region + static_cast<ptrdiff_t>(u) * Rw + r.x0;
        for (int v = 0; v < kCnnK1; ++v) {
          const float kv = k[u * kCnnK1 + v];
          const float* sv = src + v;
          for (int x = 0; x < n; ++x) a[x] += sv[x] * kv;
        }
      }
      sigmoidRow(a, b[m], out + r.x0, n);
    }
  }
}

__attribute__((target_clones("avx2", "default")))
void pool1Row(const float* s1, int Rw, int M1, size_t plane, std::span<const Run> runs, float* p1) {
  for (int m = 0; m < M1; ++m) {
    const float* a = s1 + plane * static_cast<size_t>(m);
    const float* c = a + Rw;
    float* dst = p1 + plane * static_cast<size_t>(m);
    for (const Run& r : runs)
      for (int x = r.x0; x < r.x1; ++x) dst[x] = 0.25f * (a[x] + a[x + 1] + c[x] + c[x + 1]);
  }
}

__attribute__((target_clones("avx2", "default")))
void conv2Row(const float* p1, int Rw, int M1, int M2, size_t plane, const float* w, const float* b,
              std::span<const Run> runs, float* acc, float* t2) {
  for (int n = 0; n < M2; ++n) {
    float* out = t2 + plane * static_cast<size_t>(n);
    for (const Run& r : runs) {
      const int len = r.x1 - r.x0;
      float* a = acc + r.x0;
      for (int x = 0; x < len; ++x) a[x] = 0.0f;
      for (int m = 0; m < M1; ++m) {
        const float* k = w + (n * M1 + m) * kCnnK2 * kCnnK2;
        const float* pm = p1 + plane * static_cast<size_t>(m) + r.x0;
        for (int u = 0; u < kCnnK2; ++u) {
          const float* src = pm + static_cast<ptrdiff_t>(2 * u) * Rw;
          for (int v = 0; v < kCnnK2; ++v) {
            const float kv = k[u * kCnnK2 + v];
            const float* sv = src + 2 * v;
            for (int x = 0; x < len; ++x) a[x] += sv[x] * kv;
          }
        }
      }
      sigmoidRow(a, b[n], out + r.x0, len);
    }
  }
}

// Register-blocked AVX versions of conv1Row / conv2Row: every output map of 8 (conv1) or 16
// (conv2) neighbouring pixels accumulates in registers over the taps, in the oracle's tap order
// with separate multiplies and adds and the sigmoid on 8 lanes, so each value is bit-identical to
// the loops above. Blocks may read up to 24 floats past a run (the buffers carry kCnnPad floats of
// slack); only the run's own pixels are written.
constexpr int kCnnPad = 64;

// sigmoidRow's arithmetic on 8 lanes (the same IEEE operations in the same order: bit-identical).
__attribute__((target("avx2"))) inline __m256 sigmoid8(__m256 z, float bias) {
  __m256 x = _mm256_xor_ps(_mm256_add_ps(z, _mm256_set1_ps(bias)), _mm256_set1_ps(-0.0f));  // -(z + b)
  x = _mm256_min_ps(_mm256_max_ps(x, _mm256_set1_ps(-87.0f)), _mm256_set1_ps(87.0f));
  const __m256 t = _mm256_add_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)), _mm256_set1_ps(0.5f));
  __m256i k = _mm256_cvttps_epi32(t);
  const __m256 gt = _mm256_cmp_ps(_mm256_cvtepi32_ps(k), t, _CMP_GT_OQ);
  k = _mm256_add_epi32(k, _mm256_castps_si256(gt));  // -1 where float(k) > t: floor
  const __m256 fk = _mm256_cvtepi32_ps(k);
  __m256 r = _mm256_sub_ps(x, _mm256_mul_ps(fk, _mm256_set1_ps(0.693359375f)));
  r = _mm256_sub_ps(r, _mm256_mul_ps(fk, _mm256_set1_ps(-2.12194440e-4f)));
  __m256 p = _mm256_set1_ps(1.9875691500e-4f);
  p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(1.3981999507e-3f));
  p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(8.3334519073e-3f));
  p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(4.1665795894e-2f));
  p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(1.6666665459e-1f));
  p = _mm256_add_ps(_mm256_mul_ps(p, r), _mm256_set1_ps(5.0000001201e-1f));
  const __m256 e = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(p, r), r), r), _mm256_set1_ps(1.0f));
  const __m256 scale = _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_add_epi32(k, _mm256_set1_epi32(127)), 23));
  const __m256 one = _mm256_set1_ps(1.0f);
  return _mm256_div_ps(one, _mm256_add_ps(one, _mm256_mul_ps(e, scale)));
}

// The sigmoids of a block of 8 sums at x0 into dst, only the lanes before x1.
__attribute__((target("avx2"))) inline void storeSigmoid8(__m256 z, float bias, float* dst, int x0, int x1) {
  const __m256 v = sigmoid8(z, bias);
  if (x0 + 8 <= x1) {
    _mm256_storeu_ps(dst + x0, v);
  } else {
    alignas(32) float t[8];
    _mm256_store_ps(t, v);
    for (int i = 0; i < x1 - x0; ++i) dst[x0 + i] = t[i];
  }
}

// conv1 maps [m0, m0 + G) of one run, 8 pixels at a time, G accumulators in registers.
template <int G>
__attribute__((target("avx2"))) void conv1MapsAvx(const float* region, int Rw, int m0, const float* w, const float* b,
                                                  const Run& r, float* s1, size_t plane) {
  constexpr int kM = kCnnK1 * kCnnK1;
  for (int x0 = r.x0; x0 < r.x1; x0 += 8) {
    __m256 a[static_cast<size_t>(G)];
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) a[g] = _mm256_setzero_ps();
    for (int u = 0; u < kCnnK1; ++u) {
      const float* src = region + static_cast<ptrdiff_t>(u) * Rw + x0;
      for (int v = 0; v < kCnnK1; ++v) {
        const __m256 sv = _mm256_loadu_ps(src + v);
        const float* k = w + m0 * kM + u * kCnnK1 + v;
#pragma GCC unroll 8
        for (int g = 0; g < G; ++g) a[g] = _mm256_add_ps(a[g], _mm256_mul_ps(sv, _mm256_broadcast_ss(k + g * kM)));
      }
    }
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) storeSigmoid8(a[g], b[m0 + g], s1 + plane * static_cast<size_t>(m0 + g), x0, r.x1);
  }
}

// Maps in groups of up to 5 (the thesis net's conv1 is one group).
__attribute__((target("avx2"))) void conv1RowAvx(const float* region, int Rw, int M1, const float* w, const float* b,
                                                 std::span<const Run> runs, float* s1, size_t plane) {
  for (const Run& r : runs)
    for (int m0 = 0; m0 < M1; m0 += 5) switch (std::min(5, M1 - m0)) {
        case 5: conv1MapsAvx<5>(region, Rw, m0, w, b, r, s1, plane); break;
        case 4: conv1MapsAvx<4>(region, Rw, m0, w, b, r, s1, plane); break;
        case 3: conv1MapsAvx<3>(region, Rw, m0, w, b, r, s1, plane); break;
        case 2: conv1MapsAvx<2>(region, Rw, m0, w, b, r, s1, plane); break;
        default: conv1MapsAvx<1>(region, Rw, m0, w, b, r, s1, plane); break;
      }
}

// conv2 output maps [n0, n0 + G) of one run, 16 pixels at a time (2 x G accumulators).
template <int G>
__attribute__((target("avx2"))) void conv2MapsAvx(const float* p1, int Rw, int M1, int n0, size_t plane, const float* w,
                                                  const float* b, const Run& r, float* t2) {
  constexpr int kTaps = kCnnK2 * kCnnK2;
  const int perMap = M1 * kTaps;
  for (int x0 = r.x0; x0 < r.x1; x0 += 16) {
    __m256 a[static_cast<size_t>(G)], c[static_cast<size_t>(G)];
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) a[g] = c[g] = _mm256_setzero_ps();
    for (int m = 0; m < M1; ++m) {
      const float* pm = p1 + plane * static_cast<size_t>(m) + x0;
      for (int u = 0; u < kCnnK2; ++u) {
        const float* src = pm + static_cast<ptrdiff_t>(2 * u) * Rw;
        for (int v = 0; v < kCnnK2; ++v) {
          const __m256 s0 = _mm256_loadu_ps(src + 2 * v), s1 = _mm256_loadu_ps(src + 2 * v + 8);
          const float* k = w + n0 * perMap + m * kTaps + u * kCnnK2 + v;
#pragma GCC unroll 8
          for (int g = 0; g < G; ++g) {
            const __m256 kv = _mm256_broadcast_ss(k + g * perMap);
            a[g] = _mm256_add_ps(a[g], _mm256_mul_ps(s0, kv));
            c[g] = _mm256_add_ps(c[g], _mm256_mul_ps(s1, kv));
          }
        }
      }
    }
#pragma GCC unroll 8
    for (int g = 0; g < G; ++g) {
      float* out = t2 + plane * static_cast<size_t>(n0 + g);
      storeSigmoid8(a[g], b[n0 + g], out, x0, r.x1);
      if (x0 + 8 < r.x1) storeSigmoid8(c[g], b[n0 + g], out, x0 + 8, r.x1);
    }
  }
}

// Output maps in groups of up to 4 (the thesis net's conv2 is one group).
__attribute__((target("avx2"))) void conv2RowAvx(const float* p1, int Rw, int M1, int M2, size_t plane, const float* w,
                                                 const float* b, std::span<const Run> runs, float* t2) {
  for (const Run& r : runs)
    for (int n0 = 0; n0 < M2; n0 += 4) switch (std::min(4, M2 - n0)) {
        case 4: conv2MapsAvx<4>(p1, Rw, M1, n0, plane, w, b, r, t2); break;
        case 3: conv2MapsAvx<3>(p1, Rw, M1, n0, plane, w, b, r, t2); break;
        case 2: conv2MapsAvx<2>(p1, Rw, M1, n0, plane, w, b, r, t2); break;
        default: conv2MapsAvx<1>(p1, Rw, M1, n0, plane, w, b, r, t2); break;
      }
}

bool hasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

// Row y of `dst` = OR of rows y-k of `src`, k in [kLo, kHi) (rows outside [0, srcRows) are empty).
void orRows(const std::vector<uint64_t>& src, int srcRows, int words, int rows, int kLo, int kHi,
            std::vector<uint64_t>& dst, bool accumulate) {
  if (!accumulate) dst.assign(static_cast<size_t>(rows) * static_cast<size_t>(words), 0);
  for (int y = 0; y < rows; ++y) {
    uint64_t* d = dst.data() + static_cast<size_t>(y) * static_cast<size_t>(words);
    for (int k = kLo; k < kHi; ++k) {
      const int sy = y - k;
      if (sy < 0 || sy >= srcRows) continue;
      const uint64_t* sr = src.data() + static_cast<size_t>(sy) * static_cast<size_t>(words);
      for (int w = 0; w < words; ++w) d[w] |= sr[w];
    }
  }
}

}  // namespace

CnnClassification classifyPoints(const CnnWeights& w, const cv::Mat& gray, std::span<const CnnSample> samples) {
  assert(gray.type() == CV_32FC1 && gray.isContinuous() && "gray must be a continuous CV_32FC1 image");
  CnnClassification out;
  const size_t N = samples.size();
  out.scores.assign(N * kCnnClasses, 0.0f);
  out.classes.assign(N, 0);
  if (N == 0) return out;
  thread_local DenseScratch scratch;
  DenseScratch& sc = scratch;  // the caller's: the worker threads below must not see their own
  const int W = gray.cols, H = gray.rows;
  const float* g = gray.ptr<float>(0);
  // Patch top-left corners in padded coordinates (the image padded by 15 px of replicated edge on
  // each side): the clamped centre itself.
  std::vector<int> px(N), py(N);
  int x0 = W, x1 = 0, y0 = H, y1 = 0;
  for (size_t i = 0; i < N; ++i) {
    px[i] = static_cast<int>(std::min<uint32_t>(samples[i].x, static_cast<uint32_t>(W - 1)));
    py[i] = static_cast<int>(std::min<uint32_t>(samples[i].y, static_cast<uint32_t>(H - 1)));
    x0 = std::min(x0, px[i]), x1 = std::max(x1, px[i]);
    y0 = std::min(y0, py[i]), y1 = std::max(y1, py[i]);
  }
  // Region of the padded image every patch lies in, origin (y0, x0) in padded coordinates.
  const int Rw = x1 - x0 + kCnnPatch, Rh = y1 - y0 + kCnnPatch;
  const size_t plane = static_cast<size_t>(Rw) * static_cast<size_t>(Rh);
  DenseScratch::growTo(sc.region, plane + kCnnPad);
  // Columns inside the image are one copy per row; only the padding columns clamp.
  const int inLo = std::clamp(kHalf - x0, 0, Rw), inHi = std::clamp(W + kHalf - x0, inLo, Rw);
  for (int y = 0; y < Rh; ++y) {
    const float* row = g + static_cast<size_t>(clampi(y0 + y - kHalf, 0, H - 1)) * static_cast<size_t>(W);
    float* dst = sc.region.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw);
    for (int x = 0; x < inLo; ++x) dst[x] = row[clampi(x0 + x - kHalf, 0, W - 1)];
    std::memcpy(dst + inLo, row + (x0 + inLo - kHalf), sizeof(float) * static_cast<size_t>(inHi - inLo));
    for (int x = inHi; x < Rw; ++x) dst[x] = row[clampi(x0 + x - kHalf, 0, W - 1)];
  }
  // Dense maps over the region; every map keeps the region's row stride Rw (unused columns at the
  // right are never read). conv1+sigmoid: Rh-4 rows; pool1 (2x2 box, stride 1): Rh-5 rows;
  // conv2 dilated by 2 + sigmoid: Rh-11 rows. Only the runs some sample reads are computed.
  const int Sh = Rh - kCnnK1 + 1, Sw = Rw - kCnnK1 + 1;
  const int Ph = Sh - 1, Pw = Sw - 1;
  const int Ch = Ph - 2 * (kCnnK2 - 1), Cw = Pw - 2 * (kCnnK2 - 1);
  const int words = (Rw + 63) / 64, originRows = y1 - y0 + 1;
  sc.origin.assign(static_cast<size_t>(originRows) * static_cast<size_t>(words), 0);
  for (size_t i = 0; i < N; ++i) {
    const int ox = px[i] - x0, oy = py[i] - y0;
    sc.origin[static_cast<size_t>(oy * words + ox / 64)] |= uint64_t{1} << (ox % 64);
  }
  orRows(sc.origin, originRows, words, Ch, 0, kSpanT, sc.dT, false);
  orRows(sc.dT, Ch, words, Ph, 0, 1, sc.dQ, false);
  orRows(sc.dT, Ch, words, Ph, kSpanQ - kSpanT, kSpanQ - kSpanT + 1, sc.dQ, true);
  orRows(sc.dQ, Ph, words, Sh, 0, 1, sc.dS, false);
  orRows(sc.origin, originRows, words, Sh, kSpanS - 1, kSpanS, sc.dS, true);
  sc.runsT.build(sc.dT, words, Ch, kSpanT, Cw);
  sc.runsQ.build(sc.dQ, words, Ph, kSpanQ, Pw);
  sc.runsS.build(sc.dS, words, Sh, kSpanS, Sw);
  const int M1 = w.layout.maps1, M2 = w.layout.maps2, NF = w.layout.features();
  DenseScratch::growTo(sc.s1, plane * static_cast<size_t>(M1) + kCnnPad);
  DenseScratch::growTo(sc.p1, plane * static_cast<size_t>(M1) + kCnnPad);
  DenseScratch::growTo(sc.t2, plane * static_cast<size_t>(M2) + kCnnPad);
  const bool avx = hasAvx2();
  const int stripes = std::max(1, cv::getNumThreads()) * 4;
  cv::parallel_for_(cv::Range(0, Sh), [&](const cv::Range& r) {
    thread_local std::vector<float> acc;
    acc.resize(static_cast<size_t>(Rw));
    for (int y = r.start; y < r.end; ++y)
      if (avx)
        conv1RowAvx(sc.region.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw), Rw, M1, w.w1(), w.b1(),
                    sc.runsS.row(y), sc.s1.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw), plane);
      else
        conv1Row(sc.region.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw), Rw, M1, w.w1(), w.b1(),
               sc.runsS.row(y), acc.data(), sc.s1.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw), plane);
  }, stripes);
  cv::parallel_for_(cv::Range(0, Ph), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y)
      pool1Row(sc.s1.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw), Rw, M1, plane, sc.runsQ.row(y),
               sc.p1.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw));
  }, stripes);
  cv::parallel_for_(cv::Range(0, Ch), [&](const cv::Range& r) {
    thread_local std::vector<float> acc;
    acc.resize(static_cast<size_t>(Rw));
    for (int y = r.start; y < r.end; ++y)
      if (avx)
        conv2RowAvx(sc.p1.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw), Rw, M1, M2, plane, w.w2(), w.b2(),
                    sc.runsT.row(y), sc.t2.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw));
      else
        conv2Row(sc.p1.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw), Rw, M1, M2, plane, w.w2(), w.b2(),
               sc.runsT.row(y), acc.data(), sc.t2.data() + static_cast<size_t>(y) * static_cast<size_t>(Rw));
  }, stripes);
  // Per sample: pool2 at stride 4 (taps 2 apart) into the features, then the FC layer.
  cv::parallel_for_(cv::Range(0, static_cast<int>(N)), [&](const cv::Range& range) {
    for (size_t i = static_cast<size_t>(range.start); i < static_cast<size_t>(range.end); ++i) {
      const int ox = px[i] - x0, oy = py[i] - y0;
      float fv[kCnnMaxMaps * kCnnPool2 * kCnnPool2];
      for (int n = 0; n < M2; ++n) {
        const float* tn = sc.t2.data() + plane * static_cast<size_t>(n);
        for (int r = 0; r < kCnnPool2; ++r)
          for (int c = 0; c < kCnnPool2; ++c) {
            const float* a = tn + static_cast<size_t>((oy + 4 * r) * Rw + ox + 4 * c);
            fv[cnnFeatureIndex(n, r, c)] = 0.25f * (a[0] + a[2] + a[2 * Rw] + a[2 * Rw + 2]);
          }
      }
      float* o = out.scores.data() + i * kCnnClasses;
      for (int j = 0; j < kCnnClasses; ++j) {
        float z = 0.0f;
        for (int f = 0; f < NF; ++f) z += w.wf()[j * NF + f] * fv[f];
        o[j] = sigm(z + w.bf()[j]);
      }
      out.classes[i] = argmaxClass(o);
    }
  }, 4);
  return out;
}

}  // namespace saccade::vision::ref

// Implementation of the AIM CPU reference (AimRef.h).
#include "vision/ref/AimRef.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <immintrin.h>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/ref/AimCorrelate.h"

namespace saccade::vision::ref {

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void minMax(const cv::Mat& m, float& lo, float& hi) {
  double a = 0, b = 0;
  cv::minMaxLoc(m, &a, &b);
  lo = static_cast<float>(a);
  hi = static_cast<float>(b);
}

bool hasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}

// Pixels [0, w) (pairs with the same number of x taps; returns where it stopped) of one row of
// the area downscale into the planes: the SSE loop's multiplies and adds per channel, two RGBA
// pixels per register (bit-identical).
__attribute__((target("avx2"))) int downscaleRowAvx2(const cv::Mat& rgba, const std::vector<AreaTap>& ty,
                                                     const std::vector<std::vector<AreaTap>>& tx, int w, float* pr,
                                                     float* pg, float* pb) {
  int x = 0;
  for (; x + 2 <= w && tx[static_cast<size_t>(x)].size() == tx[static_cast<size_t>(x) + 1].size(); x += 2) {
    const auto& t0 = tx[static_cast<size_t>(x)];
    const auto& t1 = tx[static_cast<size_t>(x) + 1];
    __m256 acc = _mm256_setzero_ps();
    for (const auto& a : ty) {
      const float* row = rgba.ptr<float>(a.index);
      for (size_t k = 0; k < t0.size(); ++k) {
        const __m256 wt = _mm256_set_m128(_mm_set1_ps(a.weight * t1[k].weight), _mm_set1_ps(a.weight * t0[k].weight));
        acc = _mm256_add_ps(acc, _mm256_mul_ps(wt, _mm256_loadu2_m128(row + 4 * t1[k].index, row + 4 * t0[k].index)));
      }
    }
    alignas(32) float px[8];
    _mm256_store_ps(px, acc);
    pr[x] = px[0], pg[x] = px[1], pb[x] = px[2];
    pr[x + 1] = px[4], pg[x + 1] = px[5], pb[x + 1] = px[6];
  }
  return x;
}

}  // namespace

std::vector<std::vector<AreaTap>> areaTaps(int nSrc, int nDst) {
  // Exact integer overlaps in units of 1/nDst source px: d covers [d*nSrc, (d+1)*nSrc), source
  // pixel i covers [i*nDst, (i+1)*nDst); weight = overlap / nSrc.
  std::vector<std::vector<AreaTap>> taps(static_cast<size_t>(nDst));
  for (int d = 0; d < nDst; ++d) {
    const int a0 = d * nSrc, a1 = (d + 1) * nSrc;
    for (int i = a0 / nDst; i < std::min(nSrc, (a1 + nDst - 1) / nDst); ++i) {
      const int ov = std::min(a1, (i + 1) * nDst) - std::max(a0, i * nDst);
      if (ov > 0) taps[static_cast<size_t>(d)].push_back({i, static_cast<float>(ov) / static_cast<float>(nSrc)});
    }
  }
  return taps;
}

std::vector<float> gaussianTaps(float sigma, int radius) {
  std::vector<float> w(static_cast<size_t>(2 * radius + 1));
  float sum = 0.0f;
  for (int i = -radius; i <= radius; ++i) {
    const float v = std::exp(-static_cast<float>(i * i) / (2.0f * sigma * sigma));
    w[static_cast<size_t>(i + radius)] = v;
    sum += v;
  }
  for (auto& v : w) v /= sum;
  return w;
}

AimRef::AimRef(const AimBasis& basis, int width, int height, float scale)
    : m_geometry(aimGeometry(width, height, scale, basis.patch)), m_features(basis.features) {
  m_featuresPad = (basis.features + kAimCorrRows - 1) / kAimCorrRows * kAimCorrRows;
  const size_t dims = static_cast<size_t>(basis.dims()), kPad = static_cast<size_t>(m_featuresPad);
  m_basis.assign(kPad * dims, 0.0f);  // tap-major
  for (size_t n = 0; n < static_cast<size_t>(basis.features); ++n)
    for (size_t t = 0; t < dims; ++t) m_basis[t * kPad + n] = basis.rows[n * dims + t];
  m_tapsX = areaTaps(m_geometry.W, m_geometry.w);
  m_tapsY = areaTaps(m_geometry.H, m_geometry.h);
}

const AimRefResult& AimRef::run(const cv::Mat& rgba, const AimSettings& s) {
  CV_Assert(rgba.type() == CV_32FC4 && rgba.cols == m_geometry.W && rgba.rows == m_geometry.H);
  CV_Assert(m_geometry.ok());
  const AimGeometry& g = m_geometry;
  const int K = m_features, p = g.p, N = g.validCount();
  AimRefResult& r = m_result;
  r.geometry = g;

  // 1. Area downscale to w x h, planar RGB (identity when scale = 1).
  auto t0 = std::chrono::steady_clock::now();
  r.planes.resize(3);
  for (auto& pl : r.planes) pl.create(g.h, g.w, CV_32FC1);
  if (g.w == g.W && g.h == g.H) {
    cv::Mat parts[4];
    cv::split(rgba, parts);
    for (int c = 0; c < 3; ++c) parts[c].copyTo(r.planes[static_cast<size_t>(c)]);
  } else {
    const bool avx2 = hasAvx2();
    cv::parallel_for_(cv::Range(0, g.h), [&](const cv::Range& range) {
      for (int y = range.start; y < range.end; ++y) {
        const auto& ty = m_tapsY[static_cast<size_t>(y)];
        const int x0 = avx2 ? downscaleRowAvx2(rgba, ty, m_tapsX, g.w, r.planes[0].ptr<float>(y), r.planes[1].ptr<float>(y),
                                               r.planes[2].ptr<float>(y))
                            : 0;
        for (int x = x0; x < g.w; ++x) {
          const auto& tx = m_tapsX[static_cast<size_t>(x)];
          // RGBA in one SSE register: per channel the same multiply and add as the scalar sum.
          __m128 acc = _mm_setzero_ps();
          for (const auto& a : ty) {
            const float* row = rgba.ptr<float>(a.index);
            for (const auto& b : tx)
              acc = _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(a.weight * b.weight), _mm_loadu_ps(row + 4 * b.index)));
          }
          alignas(16) float px[4];
          _mm_store_ps(px, acc);
          for (int c = 0; c < 3; ++c) r.planes[static_cast<size_t>(c)].at<float>(y, x) = px[c];
        }
      }
    });
  }
  r.times.downscaleMs = msSince(t0);

  // 2. Projection: the valid correlation with every feature, straight from the planes; blocks of
  //    output rows split over threads.
  t0 = std::chrono::steady_clock::now();
  r.features.resize(static_cast<size_t>(K));
  for (auto& f : r.features) f.create(g.vh, g.vw, CV_32FC1);
  AimCorrelation corr;
  corr.weights = m_basis.data();
  corr.kPad = m_featuresPad;
  corr.p = p;
  for (int c = 0; c < 3; ++c) corr.planes[c] = r.planes[static_cast<size_t>(c)].ptr<float>(0);
  corr.w = g.w;
  corr.vw = g.vw;
  std::vector<float*> outs(static_cast<size_t>(K));
  for (int n = 0; n < K; ++n) outs[static_cast<size_t>(n)] = r.features[static_cast<size_t>(n)].ptr<float>(0);
  cv::parallel_for_(cv::Range(0, g.vh), [&](const cv::Range& range) {
    aimCorrelate(corr, K, range.start, range.end, outs.data());
  });
  r.times.projectMs = msSince(t0);

  // 3. Min/max scaling and histograms.
  t0 = std::chrono::steady_clock::now();
  r.minValue.assign(static_cast<size_t>(K), 0.0f);
  r.maxValue.assign(static_cast<size_t>(K), 0.0f);
  for (int n = 0; n < K; ++n) minMax(r.features[static_cast<size_t>(n)], r.minValue[static_cast<size_t>(n)], r.maxValue[static_cast<size_t>(n)]);
  const float gLo = *std::min_element(r.minValue.begin(), r.minValue.end());
  const float gHi = *std::max_element(r.maxValue.begin(), r.maxValue.end());
  r.histograms.assign(static_cast<size_t>(K) * kAimBins, 0u);
  std::vector<uint8_t>& bins = r.bins;
  bins.resize(static_cast<size_t>(K) * static_cast<size_t>(N));
  cv::parallel_for_(cv::Range(0, K), [&](const cv::Range& range) {
    for (int n = range.start; n < range.end; ++n) {
      const float lo = s.scaling == AimScaling::Global ? gLo : r.minValue[static_cast<size_t>(n)];
      const float hi = s.scaling == AimScaling::Global ? gHi : r.maxValue[static_cast<size_t>(n)];
      const float range1 = hi - lo;
      // Lane k counts into copy k, summed at the end: neighbouring values often share a bin, and
      // one copy would chain those increments through memory.
      uint32_t copies[4][kAimBins] = {};
      uint8_t* b = &bins[static_cast<size_t>(n) * static_cast<size_t>(N)];
      const cv::Mat& f = r.features[static_cast<size_t>(n)];
      for (int y = 0; y < g.vh; ++y) {
        const float* row = f.ptr<float>(y);
        int x = 0;
        if (range1 > 0.0f) {
          // aimBin on 4 values: the same division, multiply and add; truncation equals floor
          // wherever the clamp to [0, 255] does not decide anyway.
          const __m128 lo4 = _mm_set1_ps(lo), r4 = _mm_set1_ps(range1);
          const __m128 top = _mm_set1_ps(static_cast<float>(kAimBins - 1)), half = _mm_set1_ps(0.5f);
          alignas(16) int32_t k4[4];
          for (; x + 4 <= g.vw; x += 4) {
            const __m128 v = _mm_div_ps(_mm_sub_ps(_mm_loadu_ps(row + x), lo4), r4);
            const __m128 t = _mm_min_ps(_mm_max_ps(_mm_add_ps(_mm_mul_ps(v, top), half), _mm_setzero_ps()), top);
            _mm_store_si128(reinterpret_cast<__m128i*>(k4), _mm_cvttps_epi32(t));
            for (int k = 0; k < 4; ++k) {
              copies[k][k4[k]]++;
              b[y * g.vw + x + k] = static_cast<uint8_t>(k4[k]);
            }
          }
        }
        for (; x < g.vw; ++x) {
          const float v = range1 > 0.0f ? (row[x] - lo) / range1 : 0.0f;
          const int bin = aimBin(v);
          copies[0][bin]++;
          b[y * g.vw + x] = static_cast<uint8_t>(bin);
        }
      }
      uint32_t* hist = &r.histograms[static_cast<size_t>(n) * kAimBins];
      for (int i = 0; i < kAimBins; ++i) hist[i] = copies[0][i] + copies[1][i] + copies[2][i] + copies[3][i];
    }
  });
  r.times.histogramMs = msSince(t0);

  // 4. Self-information: -ln(p + 1e-6) tabulated per feature and bin, summed over features.
  t0 = std::chrono::steady_clock::now();
  std::vector<float> table(static_cast<size_t>(K) * kAimBins);
  for (size_t i = 0; i < table.size(); ++i)
    table[i] = -std::log(static_cast<float>(r.histograms[i]) / static_cast<float>(N) + 1e-6f);
  r.info.create(g.vh, g.vw, CV_32FC1);
  auto* info = r.info.ptr<float>(0);
  for (int i = 0; i < N; ++i) {
    float acc = 0.0f;
    for (int n = 0; n < K; ++n)
      acc += table[static_cast<size_t>(n) * kAimBins + bins[static_cast<size_t>(n) * static_cast<size_t>(N) + static_cast<size_t>(i)]];
    info[i] = acc;
  }
  r.times.infoMs = msSince(t0);

  // 5. Optional separable Gaussian blur on the valid region, BORDER_REFLECT_101.
  t0 = std::chrono::steady_clock::now();
  if (s.blur) {
    const float sigma = s.blurSigmaPx * static_cast<float>(g.w) / static_cast<float>(g.W);
    const int radius = aimBlurRadius(sigma);
    const auto taps = gaussianTaps(sigma, radius);
    cv::Mat k(1, static_cast<int>(taps.size()), CV_32FC1, const_cast<float*>(taps.data()));
    cv::sepFilter2D(r.info, r.smoothed, CV_32F, k, k, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT_101);
  } else {
    r.info.copyTo(r.smoothed);
  }
  r.times.blurMs = msSince(t0);

  // 6. Normalize to [0,1], pad to w x h with the minimum (0), resample to W x H.
  t0 = std::chrono::steady_clock::now();
  float lo = 0, hi = 0;
  minMax(r.smoothed, lo, hi);
  r.map = cv::Mat::zeros(g.h, g.w, CV_32FC1);
  const int ph = p / 2;
  for (int y = 0; y < g.vh; ++y) {
    const float* src = r.smoothed.ptr<float>(y);
    float* dst = r.map.ptr<float>(y + ph) + ph;
    for (int x = 0; x < g.vw; ++x) dst[x] = hi > lo ? (src[x] - lo) / (hi - lo) : 0.0f;
  }
  if (g.w == g.W && g.h == g.H)
    r.working = r.map.clone();
  else
    cv::resize(r.map, r.working, cv::Size(g.W, g.H), 0, 0, cv::INTER_LINEAR);
  r.times.outputMs = msSince(t0);
  return r;
}

AimRefResult runAim(const AimBasis& basis, const cv::Mat& rgba, const AimSettings& settings) {
  AimRef ref(basis, rgba.cols, rgba.rows, settings.scale);
  return ref.run(rgba, settings);
}

}  // namespace saccade::vision::ref

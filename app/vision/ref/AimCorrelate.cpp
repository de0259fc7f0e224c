// Implementation of the AIM reference's projection (AimCorrelate.h). AVX2 kernel: per output row,
// blocks of 16 pixels x 6 features in 12 accumulators; per tap one pair of loads of the plane row
// and 6 broadcasts of the tap's weights (contiguous, tap-major). A row whose width is not a
// multiple of 16 ends with a block shifted left to overlap the previous one (same values twice).
// The AVX-512 kernel is the same with 32-pixel blocks: every lane runs the same FMA chain in the
// same tap order, so both give bit-identical values.
#include "vision/ref/AimCorrelate.h"

#include <immintrin.h>

namespace saccade::vision::ref {

namespace {

void correlatePortable(const AimCorrelation& a, int K, int y0, int y1, float* const* out) {
  const int p = a.p;
  for (int n = 0; n < K; ++n)
    for (int y = y0; y < y1; ++y) {
      float* o = out[n] + static_cast<long>(y) * a.vw;
      for (int x = 0; x < a.vw; ++x) o[x] = 0.0f;
      for (int c = 0; c < 3; ++c)
        for (int dy = 0; dy < p; ++dy) {
          const float* src = a.planes[c] + static_cast<long>(y + dy) * a.w;
          for (int dx = 0; dx < p; ++dx) {
            const float wt = a.weights[static_cast<long>(dy + p * dx + p * p * c) * a.kPad + n];
            const float* s = src + dx;
            for (int x = 0; x < a.vw; ++x) o[x] += wt * s[x];
          }
        }
    }
}

__attribute__((target("avx2,fma"))) void correlateAvx2(const AimCorrelation& a, int K, int y0, int y1,
                                                       float* const* out) {
  const int p = a.p, vw = a.vw;
  for (int y = y0; y < y1; ++y)
    for (int n0 = 0; n0 < K; n0 += kAimCorrRows)
      for (int xb = 0; xb < vw; xb += 16) {
        const int x0 = xb + 16 <= vw ? xb : vw - 16;
        __m256 acc[kAimCorrRows][2];
        for (auto& r : acc) r[0] = r[1] = _mm256_setzero_ps();
        for (int c = 0; c < 3; ++c)
          for (int dy = 0; dy < p; ++dy) {
            const float* src = a.planes[c] + static_cast<long>(y + dy) * a.w + x0;
            for (int dx = 0; dx < p; ++dx) {
              const __m256 s0 = _mm256_loadu_ps(src + dx), s1 = _mm256_loadu_ps(src + dx + 8);
              const float* wt = a.weights + static_cast<long>(dy + p * dx + p * p * c) * a.kPad + n0;
              for (int j = 0; j < kAimCorrRows; ++j) {
                const __m256 b = _mm256_broadcast_ss(wt + j);
                acc[j][0] = _mm256_fmadd_ps(b, s0, acc[j][0]);
                acc[j][1] = _mm256_fmadd_ps(b, s1, acc[j][1]);
              }
            }
          }
        for (int j = 0; j < kAimCorrRows && n0 + j < K; ++j) {
          float* o = out[n0 + j] + static_cast<long>(y) * vw + x0;
          _mm256_storeu_ps(o, acc[j][0]);
          _mm256_storeu_ps(o + 8, acc[j][1]);
        }
      }
}

__attribute__((target("avx512f,fma"))) void correlateAvx512(const AimCorrelation& a, int K, int y0, int y1,
                                                           float* const* out) {
  const int p = a.p, vw = a.vw;
  for (int y = y0; y < y1; ++y)
    for (int n0 = 0; n0 < K; n0 += kAimCorrRows)
      for (int xb = 0; xb < vw; xb += 32) {
        const int x0 = xb + 32 <= vw ? xb : vw - 32;
        __m512 acc[kAimCorrRows][2];
        for (auto& r : acc) r[0] = r[1] = _mm512_setzero_ps();
        for (int c = 0; c < 3; ++c)
          for (int dy = 0; dy < p; ++dy) {
            const float* src = a.planes[c] + static_cast<long>(y + dy) * a.w + x0;
            for (int dx = 0; dx < p; ++dx) {
              const __m512 s0 = _mm512_loadu_ps(src + dx), s1 = _mm512_loadu_ps(src + dx + 16);
              const float* wt = a.weights + static_cast<long>(dy + p * dx + p * p * c) * a.kPad + n0;
              for (int j = 0; j < kAimCorrRows; ++j) {
                const __m512 b = _mm512_set1_ps(wt[j]);
                acc[j][0] = _mm512_fmadd_ps(b, s0, acc[j][0]);
                acc[j][1] = _mm512_fmadd_ps(b, s1, acc[j][1]);
              }
            }
          }
        for (int j = 0; j < kAimCorrRows && n0 + j < K; ++j) {
          float* o = out[n0 + j] + static_cast<long>(y) * vw + x0;
          _mm512_storeu_ps(o, acc[j][0]);
          _mm512_storeu_ps(o + 16, acc[j][1]);
        }
      }
}

bool hasAvx2Fma() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}

bool hasAvx512() {
  static const bool has = hasAvx2Fma() && __builtin_cpu_supports("avx512f");
  return has;
}

}  // namespace

void aimCorrelate(const AimCorrelation& a, int K, int y0, int y1, float* const* out) {
  if (hasAvx512() && a.vw >= 32)
    correlateAvx512(a, K, y0, y1, out);
  else if (hasAvx2Fma() && a.vw >= 16)
    correlateAvx2(a, K, y0, y1, out);
  else
    correlatePortable(a, K, y0, y1, out);
}

void aimCorrelatePortable(const AimCorrelation& a, int K, int y0, int y1, float* const* out) {
  correlatePortable(a, K, y0, y1, out);
}

const char* aimCorrelateKernel() { return hasAvx512() ? "avx512+fma" : hasAvx2Fma() ? "avx2+fma" : "portable"; }

}  // namespace saccade::vision::ref

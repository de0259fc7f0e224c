// Implementation of the AIM reference's projection product (AimGemm.h). Loop order: for each
// 16-column tile of P (dims x 16 floats, stays in L1), for each 4-row tile of B, over dims:
// 8 accumulators of 8 lanes, 2 loads of P and 4 broadcasts of B per 8 FMAs.
#include "vision/ref/AimGemm.h"

#include <immintrin.h>

namespace saccade::vision::ref {

namespace {

void gemmPortable(const float* B, int K, int dims, const float* P, int cols, float* out) {
  for (int c0 = 0; c0 < cols; c0 += kAimGemmCols)
    for (int n0 = 0; n0 < K; n0 += kAimGemmRows) {
      float acc[kAimGemmRows][kAimGemmCols] = {};
      for (int d = 0; d < dims; ++d) {
        const float* p = P + static_cast<long>(d) * cols + c0;
        for (int r = 0; r < kAimGemmRows; ++r) {
          const float b = B[static_cast<long>(n0 + r) * dims + d];
          for (int j = 0; j < kAimGemmCols; ++j) acc[r][j] += b * p[j];
        }
      }
      for (int r = 0; r < kAimGemmRows; ++r)
        for (int j = 0; j < kAimGemmCols; ++j) out[static_cast<long>(n0 + r) * cols + c0 + j] = acc[r][j];
    }
}

__attribute__((target("avx2,fma"))) void gemmAvx2(const float* B, int K, int dims, const float* P, int cols,
                                                  float* out) {
  for (int c0 = 0; c0 < cols; c0 += kAimGemmCols)
    for (int n0 = 0; n0 < K; n0 += kAimGemmRows) {
      __m256 a00 = _mm256_setzero_ps(), a01 = _mm256_setzero_ps(), a10 = _mm256_setzero_ps(), a11 = _mm256_setzero_ps();
      __m256 a20 = _mm256_setzero_ps(), a21 = _mm256_setzero_ps(), a30 = _mm256_setzero_ps(), a31 = _mm256_setzero_ps();
      const float* b0 = B + static_cast<long>(n0) * dims;
      const float* b1 = b0 + dims;
      const float* b2 = b1 + dims;
      const float* b3 = b2 + dims;
      const float* p = P + c0;
      for (int d = 0; d < dims; ++d, p += cols) {
        const __m256 p0 = _mm256_loadu_ps(p), p1 = _mm256_loadu_ps(p + 8);
        __m256 w = _mm256_broadcast_ss(b0 + d);
        a00 = _mm256_fmadd_ps(w, p0, a00);
        a01 = _mm256_fmadd_ps(w, p1, a01);
        w = _mm256_broadcast_ss(b1 + d);
        a10 = _mm256_fmadd_ps(w, p0, a10);
        a11 = _mm256_fmadd_ps(w, p1, a11);
        w = _mm256_broadcast_ss(b2 + d);
        a20 = _mm256_fmadd_ps(w, p0, a20);
        a21 = _mm256_fmadd_ps(w, p1, a21);
        w = _mm256_broadcast_ss(b3 + d);
        a30 = _mm256_fmadd_ps(w, p0, a30);
        a31 = _mm256_fmadd_ps(w, p1, a31);
      }
      float* o = out + static_cast<long>(n0) * cols + c0;
      _mm256_storeu_ps(o, a00);
      _mm256_storeu_ps(o + 8, a01);
      o += cols;
      _mm256_storeu_ps(o, a10);
      _mm256_storeu_ps(o + 8, a11);
      o += cols;
      _mm256_storeu_ps(o, a20);
      _mm256_storeu_ps(o + 8, a21);
      o += cols;
      _mm256_storeu_ps(o, a30);
      _mm256_storeu_ps(o + 8, a31);
    }
}

bool hasAvx2Fma() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}

}  // namespace

void aimGemm(const float* B, int K, int dims, const float* P, int cols, float* out) {
  if (hasAvx2Fma())
    gemmAvx2(B, K, dims, P, cols, out);
  else
    gemmPortable(B, K, dims, P, cols, out);
}

void aimGemmPortable(const float* B, int K, int dims, const float* P, int cols, float* out) {
  gemmPortable(B, K, dims, P, cols, out);
}

const char* aimGemmKernel() { return hasAvx2Fma() ? "avx2+fma" : "portable"; }

}  // namespace saccade::vision::ref

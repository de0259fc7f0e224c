// Implementation of the AIM reference's projection (AimCorrelate.h). AVX2 kernel: per output row,
// blocks of 16 pixels x 6 features in 12 accumulators; per tap one pair of loads of the plane row
// and 6 broadcasts of the tap's weights (contiguous, tap-major). A row whose width is not a
// multiple of 16 ends with a block shifted left to overlap the previous one (same values twice).
// The AVX-512 kernel is the same with 32-pixel blocks: every lane runs the same FMA chain in the
// same tap order, so both give bit-identical values.
#include "vision/ref/AimCorrelate.h"

#include <cstring>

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

// GCC vector types for the two register widths, and the one FMA per width (explicit: the chain's
// single rounding must not depend on the compiler contracting a * b + c).
typedef float v8f __attribute__((vector_size(32)));
typedef float v16f __attribute__((vector_size(64)));
__attribute__((target("avx2,fma"))) inline void fmaInPlace(v8f& acc, v8f b, v8f s) {
  acc = (v8f)_mm256_fmadd_ps((__m256)b, (__m256)s, (__m256)acc);
}
__attribute__((target("avx512f"))) inline void fmaInPlace(v16f& acc, v16f b, v16f s) {
  acc = (v16f)_mm512_fmadd_ps((__m512)b, (__m512)s, (__m512)acc);
}

// Blocks of 2 vectors of pixels x kAimCorrRows features for the vector type V (inlined into the
// per-width kernels below).
template <typename V>
inline __attribute__((always_inline)) void correlateBlocks(const AimCorrelation& a, int K, int y0, int y1,
                                                           float* const* out) {
  constexpr int kLanes = static_cast<int>(sizeof(V) / sizeof(float)), kBlock = 2 * kLanes;
  const int p = a.p, vw = a.vw;
  for (int y = y0; y < y1; ++y)
    for (int n0 = 0; n0 < K; n0 += kAimCorrRows)
      for (int xb = 0; xb < vw; xb += kBlock) {
        const int x0 = xb + kBlock <= vw ? xb : vw - kBlock;
        V acc[kAimCorrRows][2] = {};
        for (int c = 0; c < 3; ++c)
          for (int dy = 0; dy < p; ++dy) {
            const float* src = a.planes[c] + static_cast<long>(y + dy) * a.w + x0;
            for (int dx = 0; dx < p; ++dx) {
              V s0, s1;
              std::memcpy(&s0, src + dx, sizeof s0);
              std::memcpy(&s1, src + dx + kLanes, sizeof s1);
              const float* wt = a.weights + static_cast<long>(dy + p * dx + p * p * c) * a.kPad + n0;
              for (int j = 0; j < kAimCorrRows; ++j) {
                const V b = wt[j] - V{};  // a broadcast (x - 0 is x; x + 0 would be an add)
                fmaInPlace(acc[j][0], b, s0);
                fmaInPlace(acc[j][1], b, s1);
              }
            }
          }
        for (int j = 0; j < kAimCorrRows && n0 + j < K; ++j) {
          float* o = out[n0 + j] + static_cast<long>(y) * vw + x0;
          std::memcpy(o, &acc[j][0], sizeof(V));
          std::memcpy(o + kLanes, &acc[j][1], sizeof(V));
        }
      }
}

__attribute__((target("avx2,fma"))) void correlateAvx2(const AimCorrelation& a, int K, int y0, int y1,
                                                       float* const* out) {
  correlateBlocks<v8f>(a, K, y0, y1, out);
}

__attribute__((target("avx512f"))) void correlateAvx512(const AimCorrelation& a, int K, int y0, int y1,
                                                       float* const* out) {
  correlateBlocks<v16f>(a, K, y0, y1, out);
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

// The AIM reference's projection (ref/AimRef.cpp): the valid correlation of the 3-plane AIM image
// with every basis feature, computed directly from the planes (no im2col copy) by a register-
// blocked AVX-512 or AVX2 FMA kernel chosen at run time when the CPU has it, or a portable loop. Plain
// functions on raw arrays (no templates, so the AVX2 code cannot leak into other translation units).
#pragma once

namespace saccade::vision::ref {

inline constexpr int kAimCorrRows = 6;   // features per register block: pad K to a multiple

// Inputs of one projection. Basis tap t = dy + p*dx + p*p*c (AIM.m's column-major patch order).
struct AimCorrelation {
  const float* weights = nullptr;  // taps x kPad, tap-major: weights[t * kPad + n] (zero for n >= K)
  int kPad = 0;                    // features, padded to a multiple of kAimCorrRows
  int p = 0;                       // patch side
  const float* planes[3] = {};     // h x w each, row stride w
  int w = 0;                       // AIM image width
  int vw = 0;                      // valid width w - p + 1
};

// out[n] + y * vw + x = sum over taps of weights * planes, for output rows [y0, y1), x < vw,
// features n < K (out has K row-major vh x vw maps).
void aimCorrelate(const AimCorrelation& a, int K, int y0, int y1, float* const* out);
// The portable kernel alone (tests compare it with the dispatched one).
void aimCorrelatePortable(const AimCorrelation& a, int K, int y0, int y1, float* const* out);
// Which kernel aimCorrelate uses on this CPU for rows of 32 or more: "avx512+fma", "avx2+fma" or
// "portable" (rows of 16-31 take AVX2 where AVX-512 is chosen).
const char* aimCorrelateKernel();

}  // namespace saccade::vision::ref

// The AIM reference's projection product out = B * P (ref/AimRef.cpp): a small dense GEMM with a
// register-tiled AVX2/FMA kernel chosen at run time when the CPU has it, and a portable kernel.
// Plain functions on raw row-major arrays (no templates, so the AVX2 code cannot leak into other
// translation units).
#pragma once

namespace saccade::vision::ref {

inline constexpr int kAimGemmRows = 4;   // B rows (features) per tile: pad K to a multiple
inline constexpr int kAimGemmCols = 16;  // P columns per tile: pad cols to a multiple

// out[K][cols] = B[K][dims] * P[dims][cols]; K % kAimGemmRows == 0, cols % kAimGemmCols == 0.
void aimGemm(const float* B, int K, int dims, const float* P, int cols, float* out);
// The portable kernel alone (tests compare it with the dispatched one).
void aimGemmPortable(const float* B, int K, int dims, const float* P, int cols, float* out);
// Which kernel aimGemm uses on this CPU: "avx2+fma" or "portable".
const char* aimGemmKernel();

}  // namespace saccade::vision::ref

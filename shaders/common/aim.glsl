// Shared helpers of the aim_*.comp kernels: order-preserving float <-> uint keys (so min/max
// reductions are integer atomics and deterministic), the bin rule bin = round(v*(n-1)) shared by
// counting and lookup, and BORDER_REFLECT_101 for any offset (as OpenCV's borderInterpolate).
#ifndef SACCADE_AIM_GLSL
#define SACCADE_AIM_GLSL

const uint kAimBins = 256u;
// The feature min/max key buffers as uniform buffers (aim_histogram): 4*16 = 64 keys, the most
// features a basis has (AimParams.h kAimMaxFeatures).
const uint kAimMaxKeyVecs = 16u;

// Monotonic: a < b (as floats, no NaN) <=> floatKey(a) < floatKey(b) (as uints).
uint floatKey(float f) {
  uint u = floatBitsToUint(f);
  return (u & 0x80000000u) != 0u ? ~u : (u | 0x80000000u);
}
float keyFloat(uint k) {
  return uintBitsToFloat((k & 0x80000000u) != 0u ? (k & 0x7fffffffu) : ~k);
}

// v in [0,1] (clamped) -> bin index, round half up.
uint aimBin(float v) {
  return uint(clamp(floor(v * float(kAimBins - 1u) + 0.5), 0.0, float(kAimBins - 1u)));
}

// BORDER_REFLECT_101 for offsets that may exceed the size more than once (n >= 1).
int reflect101Any(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) {
    if (i < 0) i = -i;
    if (i >= n) i = 2 * n - 2 - i;
  }
  return i;
}

#endif

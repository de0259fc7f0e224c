// aim_project: projection of every valid p x p x 3 patch of the AIM image onto the basis (a valid
// correlation): feature n at valid pixel (x, y) = sum_{c,dx,dy} B[n, dy + p*dx + p*p*c] *
// plane_c(y + dy, x + dx). One invocation computes KB features of one pixel (the patch values are
// read once per KB multiply-adds); workgroup z selects the block of KB features.
// Bindings: 0 planes float[] (3*w*h), 1 basisT float[] (3*p*p rows of KPAD: basisT[i*KPAD + n] =
// B[n, i], zero for n >= K), 2 features float[] (K maps of vw*vh, row-major).
// Push: w, h, vw, vh. Spec: 0 K, 1 P (odd), 2 KB (features per invocation), 3 KPAD (multiple of KB).
// Dispatch: ceil(vw/8) x ceil(vh/8) x (KPAD/KB).
#version 450

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const uint K = 8u;
layout(constant_id = 1) const uint P = 9u;
layout(constant_id = 2) const uint KB = 8u;
layout(constant_id = 3) const uint KPAD = 8u;
layout(std430, binding = 0) readonly buffer Planes { float planes[]; };
layout(std430, binding = 1) readonly buffer BasisT { float basisT[]; };
layout(std430, binding = 2) writeonly buffer Features { float features[]; };
layout(push_constant) uniform Push { uint w, h, vw, vh; } pc;

void main() {
  uint x = gl_GlobalInvocationID.x, y = gl_GlobalInvocationID.y;
  if (x >= pc.vw || y >= pc.vh) return;
  uint n0 = gl_WorkGroupID.z * KB;
  float acc[KB];
  for (uint k = 0u; k < KB; ++k) acc[k] = 0.0;
  uint plane = pc.w * pc.h;
  for (uint c = 0u; c < 3u; ++c) {
    for (uint dx = 0u; dx < P; ++dx) {
      uint src = c * plane + y * pc.w + x + dx;
      uint b = (P * dx + P * P * c) * KPAD + n0;
      for (uint dy = 0u; dy < P; ++dy) {
        float v = planes[src + dy * pc.w];
        for (uint k = 0u; k < KB; ++k) acc[k] += v * basisT[b + k];
        b += KPAD;
      }
    }
  }
  uint count = pc.vw * pc.vh, i = y * pc.vw + x;
  for (uint k = 0u; k < KB; ++k)
    if (n0 + k < K) features[(n0 + k) * count + i] = acc[k];
}

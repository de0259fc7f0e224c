// aim_project: projection of every valid p x p x 3 patch of the AIM image onto the basis (a valid
// correlation): feature n at valid pixel (x, y) = sum_{c,dx,dy} B[n, dy + p*dx + p*p*c] *
// plane_c(y + dy, x + dx). One invocation computes 8 features of one pixel (the patch value is
// read once per 8 multiply-adds); workgroup z selects the block of 8 features. The 8 basis
// weights of a patch element are loaded by 8 lanes of the subgroup (one per feature) and
// broadcast: on lavapipe, where a workgroup runs as 8-wide SIMD on a CPU thread, a per-lane load
// of the same weight is a gather, and this cuts them 8-fold; on GPUs it is a coalesced load.
// Needs subgroups of >= 8 lanes (lavapipe 8, GPUs 16-64) with the ballot operations.
// Bindings: 0 planes float[] (3*w*h), 1 basisT float[] (3*p*p rows of KPAD: basisT[i*KPAD + n] =
// B[n, i], zero for n >= K), 2 features float[] (K maps of vw*vh, row-major).
// Push: w, h, vw, vh. Spec: 0 K, 1 P (odd), 2 KPAD (multiple of 8 >= K).
// Dispatch: ceil(vw/8) x ceil(vh/8) x (KPAD/8). Every invocation runs the loop (the broadcasts
// need all lanes); out-of-range ones read a clamped pixel and write nothing.
#version 450
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const uint K = 8u;
layout(constant_id = 1) const uint P = 9u;
layout(constant_id = 2) const uint KPAD = 8u;
layout(std430, binding = 0) readonly buffer Planes { float planes[]; };
layout(std430, binding = 1) readonly buffer BasisT { float basisT[]; };
layout(std430, binding = 2) writeonly buffer Features { float features[]; };
layout(push_constant) uniform Push { uint w, h, vw, vh; } pc;

void main() {
  uint gx = gl_GlobalInvocationID.x, gy = gl_GlobalInvocationID.y;
  bool inside = gx < pc.vw && gy < pc.vh;
  uint x = min(gx, pc.vw - 1u), y = min(gy, pc.vh - 1u);
  uint n0 = gl_WorkGroupID.z * 8u;
  uint lane = gl_SubgroupInvocationID & 7u;
  float a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0, a4 = 0.0, a5 = 0.0, a6 = 0.0, a7 = 0.0;
  uint plane = pc.w * pc.h;
  for (uint c = 0u; c < 3u; ++c) {
    for (uint dx = 0u; dx < P; ++dx) {
      uint src = c * plane + y * pc.w + x + dx;
      uint b = (P * dx + P * P * c) * KPAD + n0 + lane;
      for (uint dy = 0u; dy < P; ++dy) {
        float v = planes[src + dy * pc.w];
        float wl = basisT[b];
        a0 += v * subgroupBroadcast(wl, 0u);
        a1 += v * subgroupBroadcast(wl, 1u);
        a2 += v * subgroupBroadcast(wl, 2u);
        a3 += v * subgroupBroadcast(wl, 3u);
        a4 += v * subgroupBroadcast(wl, 4u);
        a5 += v * subgroupBroadcast(wl, 5u);
        a6 += v * subgroupBroadcast(wl, 6u);
        a7 += v * subgroupBroadcast(wl, 7u);
        b += KPAD;
      }
    }
  }
  if (!inside) return;
  uint count = pc.vw * pc.vh, i = y * pc.vw + x;
  float acc[8] = float[8](a0, a1, a2, a3, a4, a5, a6, a7);
  for (uint k = 0u; k < 8u; ++k)
    if (n0 + k < K) features[(n0 + k) * count + i] = acc[k];
}

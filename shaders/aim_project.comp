// aim_project: projection of every valid p x p x 3 patch of the AIM image onto the basis (a valid
// correlation): feature n at valid pixel (x, y) = sum_{c,dx,dy} B[n, dy + p*dx + p*p*c] *
// plane_c(y + dy, x + dx). One invocation computes 8 features of 4 pixels in a column (x, y..y+3):
// each basis weight is read once per 4 pixels and each patch value once per 8 features;
// workgroup z selects the block of 8 features. The 8 basis weights of a patch element are loaded
// by 8 lanes of the subgroup (one per feature) and broadcast: on lavapipe, where a workgroup runs as 8-wide SIMD on a CPU thread, a per-lane load
// of the same weight is a gather, and this cuts them 8-fold; on GPUs it is a coalesced load.
// Needs subgroups of >= 8 lanes (lavapipe 8, GPUs 16-64) with the ballot operations.
// Bindings: 0 planes float[] (3*w*h), 1 basisT float[] (3*p*p rows of KPAD: basisT[i*KPAD + n] =
// B[n, i], zero for n >= K), 2 features float[] (K maps of vw*vh, row-major).
// Push: w, h, vw, vh. Spec: 0 K, 1 P (odd), 2 KPAD (multiple of 8 >= K).
// Dispatch: ceil(vw/8) x ceil(vh/32) x (KPAD/8). Every invocation runs the loop (the broadcasts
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

#define ROWS 4u
// Row r's 8 accumulators += its patch value times the 8 broadcast weights.
#define MAD8(r, v) \
  a[r * 8u + 0u] += v * w0; a[r * 8u + 1u] += v * w1; a[r * 8u + 2u] += v * w2; a[r * 8u + 3u] += v * w3; \
  a[r * 8u + 4u] += v * w4; a[r * 8u + 5u] += v * w5; a[r * 8u + 6u] += v * w6; a[r * 8u + 7u] += v * w7;

void main() {
  uint gx = gl_GlobalInvocationID.x, gy = gl_GlobalInvocationID.y * ROWS;
  bool inside = gx < pc.vw && gy < pc.vh;
  uint x = min(gx, pc.vw - 1u);
  // Rows past the end read the last row (clamped) and are not written.
  uint y0 = min(gy, pc.vh - 1u), y1 = min(gy + 1u, pc.vh - 1u), y2 = min(gy + 2u, pc.vh - 1u), y3 = min(gy + 3u, pc.vh - 1u);
  uint n0 = gl_WorkGroupID.z * 8u;
  uint lane = gl_SubgroupInvocationID & 7u;
  float a[32];
  for (uint k = 0u; k < 32u; ++k) a[k] = 0.0;
  uint plane = pc.w * pc.h;
  for (uint c = 0u; c < 3u; ++c) {
    for (uint dx = 0u; dx < P; ++dx) {
      uint col = c * plane + x + dx;
      uint r0 = col + y0 * pc.w, r1 = col + y1 * pc.w, r2 = col + y2 * pc.w, r3 = col + y3 * pc.w;
      uint b = (P * dx + P * P * c) * KPAD + n0 + lane;
      for (uint dy = 0u; dy < P; ++dy) {
        float wl = basisT[b];
        float w0 = subgroupBroadcast(wl, 0u), w1 = subgroupBroadcast(wl, 1u), w2 = subgroupBroadcast(wl, 2u),
              w3 = subgroupBroadcast(wl, 3u), w4 = subgroupBroadcast(wl, 4u), w5 = subgroupBroadcast(wl, 5u),
              w6 = subgroupBroadcast(wl, 6u), w7 = subgroupBroadcast(wl, 7u);
        uint o = dy * pc.w;
        float v0 = planes[r0 + o], v1 = planes[r1 + o], v2 = planes[r2 + o], v3 = planes[r3 + o];
        MAD8(0u, v0)
        MAD8(1u, v1)
        MAD8(2u, v2)
        MAD8(3u, v3)
        b += KPAD;
      }
    }
  }
  if (!inside) return;
  uint count = pc.vw * pc.vh;
  for (uint r = 0u; r < ROWS; ++r) {
    if (gy + r >= pc.vh) break;
    uint i = (gy + r) * pc.vw + x;
    for (uint k = 0u; k < 8u; ++k)
      if (n0 + k < K) features[(n0 + k) * count + i] = a[r * 8u + k];
  }
}

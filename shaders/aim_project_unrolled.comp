// aim_project_unrolled: the AIM projection of aim_project.comp for bases whose weights fit one
// 64 KiB uniform buffer (the shipped K = 11, p = 9 basis): feature n at valid pixel (x, y) =
// sum_{c,dx,dy} B[n, dy + p*dx + p*p*c] * plane_c(y + dy, x + dx). The loops over the patch and
// the features are unrolled (shapes are specialization constants), so every basis weight is a
// uniform-buffer load at a constant offset: on lavapipe one scalar load and a broadcast (a
// storage-buffer load there is a loop over the 8 lanes), on GPUs constant memory. One invocation
// computes FB features of R = 4 horizontally adjacent pixels in each of ROWS rows; each plane row
// is read as vec4s (rows padded to a multiple of 4 floats) and serves every output row it touches.
// Bindings: 0 planes (texel buffer, RGBA32F: 3 planes of pitch x h floats, plane c at c*pitch*h, then slack),
//           1 basis: uniform vec4[4096] (basis[(block*3p^2 + i)*FB + f] = B[block*FB + f, i],
//           zero for features >= K), 2 features float[] (K maps of vw*vh, row-major).
// Push: pitch (w rounded up to 4), h, vw, vh, block (this dispatch's block of FB features).
// Spec: 0 K, 1 P, 2 FB, 3 ROWS.
// Dispatch, once per feature block: ceil(vw/32) x ceil(vh/(8*ROWS)) x 1. Out-of-range
// invocations read clamped rows and the slack and write nothing.
#version 450
#extension GL_EXT_control_flow_attributes : require

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const uint K = 8u;
layout(constant_id = 1) const uint P = 9u;
layout(constant_id = 2) const uint FB = 4u;
layout(constant_id = 3) const uint ROWS = 1u;
const uint R = 4u;                          // pixels per invocation along x (one vec4)
const uint NV = (R + P - 1u + 3u) / 4u;     // vec4s per loaded plane row
const uint TAPS = 3u * P * P;

layout(binding = 0) uniform samplerBuffer Planes;  // texel buffer (RGBA32F; common/texel.glsl)
layout(std140, binding = 1) uniform Basis { vec4 basisVecs[4096]; };
layout(std430, binding = 2) writeonly buffer Features { float features[]; };
layout(push_constant) uniform Push { uint pitch, h, vw, vh, block; } pc;

float weight(uint tap, uint f) {
  uint k = (pc.block * TAPS + tap) * FB + f;
  return basisVecs[k >> 2u][k & 3u];
}

void main() {
  uint x0 = gl_GlobalInvocationID.x * R, y0 = gl_GlobalInvocationID.y * ROWS;
  uint pitch4 = pc.pitch / 4u, plane4 = pitch4 * pc.h;
  uint count = pc.vw * pc.vh;
  // One output row at a time: FB x R accumulators stay in registers (llvmpipe keeps every lane's
  // value of a local in a vector register; ROWS x FB x R of them would spill), the plane rows are
  // fetched again for each (texel fetches are cheap there). Per output the sums run over c, dy, dx.
  [[unroll]] for (uint r = 0u; r < ROWS; ++r) {
    float a[FB * R];
    [[unroll]] for (uint k = 0u; k < FB * R; ++k) a[k] = 0.0;
    [[unroll]] for (uint c = 0u; c < 3u; ++c)
      [[unroll]] for (uint dy = 0u; dy < P; ++dy) {
        uint base = c * plane4 + min(y0 + r + dy, pc.h - 1u) * pitch4 + x0 / 4u;
        float v[4u * NV];
        [[unroll]] for (uint q = 0u; q < NV; ++q) {
          vec4 t = texelFetch(Planes, int(base + q));
          v[4u * q] = t.x;
          v[4u * q + 1u] = t.y;
          v[4u * q + 2u] = t.z;
          v[4u * q + 3u] = t.w;
        }
        [[unroll]] for (uint dx = 0u; dx < P; ++dx)
          [[unroll]] for (uint f = 0u; f < FB; ++f) {
            float wt = weight(dy + P * dx + P * P * c, f);
            [[unroll]] for (uint i = 0u; i < R; ++i) a[f * R + i] += wt * v[dx + i];
          }
      }
    if (y0 + r >= pc.vh) break;
    [[unroll]] for (uint f = 0u; f < FB; ++f) {
      uint n = pc.block * FB + f;
      if (n >= K) break;
      [[unroll]] for (uint i = 0u; i < R; ++i)
        if (x0 + i < pc.vw) features[n * count + (y0 + r) * pc.vw + x0 + i] = a[f * R + i];
    }
  }
}

// cnn_conv2: dense second CNN layer, dilated by 2 over the stride-1 pooled maps:
// T_n(y,x) = sigmoid(b2_n + sum_m sum_uv Q_m(y+2u, x+2v) k2_nm(u,v)); a patch at top-left (cx, cy)
// reads its conv2 output (a, b) at T(cy+2a, cx+2b).
// Bindings: 0 Q float[M1][SH][SW], 1 weights float[858], 2 T float[M2][SH][SW] (same stride; valid
// (SW-1-2(K2-1)) x (SH-1-2(K2-1))), 3 tiles uint[] (x | y << 16: 64x16 tiles of T some sample
// reads, from tileBase).
// Push: SW, SH, tileBase. Specialization: 0 local X (16), 1 local Y (16), 2 M1 (5), 3 K1 (5), 4 M2 (4), 5 K2 (4).
// Each invocation computes R = 4 outputs of one parity, x0 + 2r (x0 = 8*(gid.x/2) + gid.x%2), which
// share 7 of their 16 loads per kernel row and every weight load (lavapipe is load-bound here).
// Dispatch: one workgroup per listed tile (16 x-invocations x 4 outputs cover 64 columns).
#version 450

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint M1 = 5;
layout(constant_id = 3) const uint K1 = 5;
layout(constant_id = 4) const uint M2 = 4;
layout(constant_id = 5) const uint K2 = 4;

const uint OW2 = M1 * K1 * K1 + M1;
const uint OB2 = OW2 + M2 * M1 * K2 * K2;

layout(std430, binding = 0) readonly buffer Q { float q[]; };
layout(std430, binding = 1) readonly buffer Weights { float weights[]; };
layout(std430, binding = 2) writeonly buffer T { float t[]; };
layout(std430, binding = 3) readonly buffer Tiles { uint tiles[]; };
layout(push_constant) uniform Push { uint SW, SH, tileBase; } pc;

const uint R = 4u;

void main() {
  uint tile = tiles[pc.tileBase + gl_WorkGroupID.x];
  uvec2 g = uvec2((tile & 0xffffu) * gl_WorkGroupSize.x, (tile >> 16) * gl_WorkGroupSize.y) + gl_LocalInvocationID.xy;
  uint reach = 1u + 2u * (K2 - 1u);
  uint TW = pc.SW - reach;
  uint x0 = (g.x / 2u) * 2u * R + g.x % 2u;
  if (x0 >= TW || g.y + reach >= pc.SH) return;
  uint plane = pc.SW * pc.SH;
  float z[M2 * R];
  for (uint i = 0u; i < M2 * R; ++i) z[i] = 0.0;
  for (uint m = 0u; m < M1; ++m)
    for (uint u = 0u; u < K2; ++u) {
      float a[K2 + R - 1u];
      uint row = m * plane + (g.y + 2u * u) * pc.SW;
      for (uint k = 0u; k < K2 + R - 1u; ++k) a[k] = q[row + min(x0 + 2u * k, pc.SW - 1u)];
      for (uint v = 0u; v < K2; ++v)
        for (uint n = 0u; n < M2; ++n) {
          float w = weights[OW2 + ((n * M1 + m) * K2 + u) * K2 + v];
          for (uint r = 0u; r < R; ++r) z[n * R + r] += a[v + r] * w;
        }
    }
  for (uint n = 0u; n < M2; ++n) {
    float b = weights[OB2 + n];
    for (uint r = 0u; r < R; ++r)
      if (x0 + 2u * r < TW) t[n * plane + g.y * pc.SW + x0 + 2u * r] = 1.0 / (1.0 + exp(-(z[n * R + r] + b)));
  }
}

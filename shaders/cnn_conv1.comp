// cnn_conv1: dense first CNN layer over the listed tiles of the gray image (the shortcut of algorithms.md
// section 5): S_m = sigmoid(b1_m + sum_uv G(y+u, x+v) k1_m(u,v)) for every patch position at once.
// G is the gray image padded by P/2 px of replicated edge on the left/top and P/2-1 on the
// right/bottom (the CnnSample border rule), so a patch centred on (cx, cy) is the P x P window of G
// at top-left (cx, cy) and its conv1 outputs are S at (cy..cy+C1-1, cx..cx+C1-1).
// Bindings: 0 gray float[W*H], 1 weights float[858] (CnnWeights.h layout), 2 S float[M1][SH][SW],
//           3 tiles uint[] (x | y << 16: 64x16-output tiles of S some sample reads, from tileBase).
// Push: W, H, SW = W+P-K1, SH = H+P-K1 (also the row stride and plane height of every dense map),
//       tileBase.
// Specialization: 0 local X (16), 1 local Y (16), 2 P (30), 3 M1 (5), 4 K1 (5).
// Each invocation computes R = 4 horizontally adjacent outputs (x0 = 4*gid.x), so the window loads
// and the weight loads are shared 4 ways (lavapipe is load-bound here).
// Dispatch: one workgroup per listed tile (16x16 invocations x 4 outputs = 64x16 outputs).
#version 450

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint P = 30;
layout(constant_id = 3) const uint M1 = 5;
layout(constant_id = 4) const uint K1 = 5;

layout(std430, binding = 0) readonly buffer Gray { float gray[]; };
layout(std430, binding = 1) readonly buffer Weights { float weights[]; };
layout(std430, binding = 2) writeonly buffer S { float s[]; };
layout(std430, binding = 3) readonly buffer Tiles { uint tiles[]; };
layout(push_constant) uniform Push { uint W, H, SW, SH, tileBase; } pc;

const uint R = 4u;

void main() {
  uint tile = tiles[pc.tileBase + gl_WorkGroupID.x];
  uvec2 g = uvec2((tile & 0xffffu) * gl_WorkGroupSize.x, (tile >> 16) * gl_WorkGroupSize.y) + gl_LocalInvocationID.xy;
  uint x0 = g.x * R;
  if (x0 >= pc.SW || g.y >= pc.SH) return;
  float win[K1 * (K1 + R - 1u)];
  for (uint u = 0u; u < K1; ++u) {
    uint row = uint(clamp(int(g.y + u) - int(P / 2u), 0, int(pc.H) - 1)) * pc.W;
    for (uint v = 0u; v < K1 + R - 1u; ++v)
      win[u * (K1 + R - 1u) + v] = gray[row + uint(clamp(int(x0 + v) - int(P / 2u), 0, int(pc.W) - 1))];
  }
  uint plane = pc.SW * pc.SH;
  for (uint m = 0u; m < M1; ++m) {
    float z[R];
    for (uint r = 0u; r < R; ++r) z[r] = 0.0;
    for (uint u = 0u; u < K1; ++u)
      for (uint v = 0u; v < K1; ++v) {
        float k = weights[(m * K1 + u) * K1 + v];
        for (uint r = 0u; r < R; ++r) z[r] += win[u * (K1 + R - 1u) + v + r] * k;
      }
    float b = weights[M1 * K1 * K1 + m];
    for (uint r = 0u; r < R; ++r)
      if (x0 + r < pc.SW) s[m * plane + g.y * pc.SW + x0 + r] = 1.0 / (1.0 + exp(-(z[r] + b)));
  }
}

// cnn_conv2: dense second CNN layer, dilated by 2 over the stride-1 pooled maps:
// T_n(y,x) = sigmoid(b2_n + sum_m sum_uv Q_m(y+2u, x+2v) k2_nm(u,v)); a patch at top-left (cx, cy)
// reads its conv2 output (a, b) at T(cy+2a, cx+2b).
// Bindings: 0 Q float[M1][SH][SW], 1 weights float[858], 2 T float[M2][SH][SW] (same stride; valid
// (SW-1-2(K2-1)) x (SH-1-2(K2-1))).
// Push: SW, SH. Specialization: 0 local X (16), 1 local Y (16), 2 M1 (5), 3 K1 (5), 4 M2 (4), 5 K2 (4).
// Dispatch: ceil(TW/16) x ceil(TH/16) with TW = SW-1-2(K2-1), TH = SH-1-2(K2-1).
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
layout(push_constant) uniform Push { uint SW, SH; } pc;

void main() {
  uvec2 g = gl_GlobalInvocationID.xy;
  uint reach = 1u + 2u * (K2 - 1u);
  if (g.x + reach >= pc.SW || g.y + reach >= pc.SH) return;
  uint plane = pc.SW * pc.SH;
  float z[M2];
  for (uint n = 0u; n < M2; ++n) z[n] = 0.0;
  for (uint m = 0u; m < M1; ++m)
    for (uint u = 0u; u < K2; ++u)
      for (uint v = 0u; v < K2; ++v) {
        float a = q[m * plane + (g.y + 2u * u) * pc.SW + g.x + 2u * v];
        for (uint n = 0u; n < M2; ++n) z[n] += a * weights[OW2 + ((n * M1 + m) * K2 + u) * K2 + v];
      }
  for (uint n = 0u; n < M2; ++n)
    t[n * plane + g.y * pc.SW + g.x] = 1.0 / (1.0 + exp(-(z[n] + weights[OB2 + n])));
}

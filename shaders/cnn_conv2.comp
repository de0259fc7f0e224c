// cnn_conv2: dense second CNN layer, dilated by 2 over the stride-1 pooled maps:
// T_n(y,x) = sigmoid(b2_n + sum_m sum_uv Q_m(y+2u, x+2v) k2_nm(u,v)); a patch at top-left (cx, cy)
// reads its conv2 output (a, b) at T(cy+2a, cx+2b): only outputs of cx's column parity and cy's row
// parity. So T is stored split by column parity, each row as [parity 0 | parity 1] halves of HP
// floats (output x at half x % 2, index x / 2), and the host lists exactly the runs of 4 outputs of
// one parity (x = 2 (4 bx + i) + p, i < 4) in one row y that some sample reads.
// Bindings: 0 Q (texel buffer, RGBA32F: M1 planes of SH rows of QP floats, each row split by column
//           parity as T's, cnn_conv1.comp), 1 weights: uniform
//           buffer (common/cnn.glsl), 2 T vec4[] (M2 planes of SH rows of TP = 2 HP floats; valid
//           (SW-1-2(K2-1)) x (SH-1-2(K2-1))), 3 blocks uint[] (bx | (2 y + p) << 16, from blockBase).
// Push: SW, SH (dense map extents), QP4 = QP/4, TP4 = TP/4 (row strides in vec4), blockBase, count.
// Specialization: 0 local size (32), 2 M1 (5), 3 K1 (5), 4 M2 (4), 5 K2 (4), 7 weight vec4s
// (common/cnn.glsl).
// One invocation per E listed entries: their 4 outputs of every map; per entry and Q row it fetches
// the 2 aligned vec4s of the row's parity-p half that hold the 7 values the taps read (reads past a
// row's end only feed outputs that are not valid), then accumulates NB maps at a time and stores one
// vec4 per entry and map. Per output the sums run over m, the tap row and the tap column in that
// order (the CPU reference's order).
// Dispatch: ceil(count / (E x local size)) workgroups.
#version 450
#extension GL_EXT_control_flow_attributes : require
#define CNN_WEIGHTS_BINDING 1
#include "cnn.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const uint M1 = 5;
layout(constant_id = 3) const uint K1 = 5;
layout(constant_id = 4) const uint M2 = 4;
layout(constant_id = 5) const uint K2 = 4;

const uint OW2 = M1 * K1 * K1 + M1;
const uint OB2 = OW2 + M2 * M1 * K2 * K2;

layout(binding = 0) uniform samplerBuffer Q;  // texel buffer (RGBA32F; common/texel.glsl)
layout(std430, binding = 2) writeonly buffer T { vec4 t[]; };
layout(std430, binding = 3) readonly buffer Blocks { uint blocks[]; };
layout(push_constant) uniform Push { uint SW, SH, QP4, TP4, blockBase, count; } pc;

const uint NT = 4u + K2 - 1u;                 // Q values of the output parity per Q row
const uint NV = (NT + 3u) / 4u;               // aligned vec4s holding them in the parity's half
const uint E = 4u;                            // listed entries per invocation (they share every weight)
const uint NB = 1u;                           // maps per block of accumulators

void main() {
  // No early return (uniform loads stay scalar on lavapipe: cnn_conv1.comp).
  uint reach = 1u + 2u * (K2 - 1u);
  uint qPlane4 = pc.QP4 * pc.SH, tPlane4 = pc.TP4 * pc.SH;
  uint out4[E];   // each entry's vec4 index in map 0 of T
  bool valid[E];
  // All inputs first, then the arithmetic in blocks of NB maps: on lavapipe a texel fetch is a call
  // that clobbers the vector registers, and E x NB x 4 accumulators with a weight fit the registers
  // (more spilled on every multiply-add); the inputs are memory operands, each weight load serves
  // E x 4 multiply-adds.
  float q[E * M1 * K2 * NT];
  [[unroll]] for (uint e = 0u; e < E; ++e) {
    uint i = gl_GlobalInvocationID.x * E + e;
    uint entry = blocks[pc.blockBase + min(i, pc.count - 1u)];
    uint bx = entry & 0xffffu, y = entry >> 17, p = (entry >> 16) & 1u;
    uint x0 = 8u * bx + p;  // the first output's column
    valid[e] = i < pc.count && x0 + reach < pc.SW && y + reach < pc.SH;
    out4[e] = y * pc.TP4 + p * (pc.TP4 / 2u) + bx;
    [[unroll]] for (uint m = 0u; m < M1; ++m)
      [[unroll]] for (uint u = 0u; u < K2; ++u) {
        // Q columns 8 bx + p + 2 j (j < 4 NV) of row y + 2 u: half p, index 4 bx + j.
        uint row = m * qPlane4 + (y + 2u * u) * pc.QP4 + p * (pc.QP4 / 2u) + bx;
        float a[4u * NV];
        [[unroll]] for (uint k = 0u; k < NV; ++k) {
          vec4 v4 = texelFetch(Q, int(row + k));
          [[unroll]] for (uint c = 0u; c < 4u; ++c) a[4u * k + c] = v4[c];
        }
        // Output r reads Q column x0 + 2 r + 2 v = 8 bx + p + 2 (r + v): q[r + v].
        [[unroll]] for (uint j = 0u; j < NT; ++j) q[((e * M1 + m) * K2 + u) * NT + j] = a[j];
      }
  }
  [[unroll]] for (uint n0 = 0u; n0 < M2; n0 += NB) {
    float z[E * NB * 4u];  // z[(e * NB + dn) * 4 + r]
    [[unroll]] for (uint k = 0u; k < E * NB * 4u; ++k) z[k] = 0.0;
    [[unroll]] for (uint m = 0u; m < M1; ++m)
      [[unroll]] for (uint u = 0u; u < K2; ++u)
        [[unroll]] for (uint v = 0u; v < K2; ++v)
          [[unroll]] for (uint dn = 0u; dn < NB; ++dn) {
            if (n0 + dn >= M2) break;
            float w = cnnWeight(OW2 + (((n0 + dn) * M1 + m) * K2 + u) * K2 + v);
            [[unroll]] for (uint e = 0u; e < E; ++e)
              [[unroll]] for (uint r = 0u; r < 4u; ++r)
                z[(e * NB + dn) * 4u + r] += q[((e * M1 + m) * K2 + u) * NT + r + v] * w;
          }
    [[unroll]] for (uint dn = 0u; dn < NB; ++dn) {
      uint n = n0 + dn;
      if (n >= M2) break;
      float b = cnnWeight(OB2 + n);
      [[unroll]] for (uint e = 0u; e < E; ++e) {
        vec4 o;
        [[unroll]] for (uint c = 0u; c < 4u; ++c) o[c] = 1.0 / (1.0 + exp(-(z[(e * NB + dn) * 4u + c] + b)));
        if (valid[e]) t[n * tPlane4 + out4[e]] = o;
      }
    }
  }
}

// cnn_conv2: dense second CNN layer, dilated by 2 over the stride-1 pooled maps:
// T_n(y,x) = sigmoid(b2_n + sum_m sum_uv Q_m(y+2u, x+2v) k2_nm(u,v)); a patch at top-left (cx, cy)
// reads its conv2 output (a, b) at T(cy+2a, cx+2b).
// Bindings: 0 Q vec4[] (M1 planes of SH rows of QP floats), 1 weights: uniform buffer
//           (common/cnn.glsl), 2 T vec4[] (M2 planes, same strides; valid (SW-1-2(K2-1)) x
//           (SH-1-2(K2-1))), 3 blocks uint[] (bx | (2 by + j) << 16: rows 4 by + j and 4 by + j + 2
//           of the 8x4 blocks of T some sample reads, from blockBase).
// Push: SW, SH (dense map extents), QP4 = QP/4 (row stride in vec4), blockBase, count (listed blocks).
// Specialization: 0 local size (32), 2 M1 (5), 3 K1 (5), 4 M2 (4), 5 K2 (4), 7 weight vec4s
// (common/cnn.glsl).
// One invocation per listed entry (x0 = 8 bx; y = 4 by + j): it
// computes R = 8 adjacent outputs of every map in rows y and y+2, which share K2-1 of their K2 Q
// rows (the dilation): per Q row it loads the R + 2(K2-1) values as aligned vec4s (reads past a
// row's end only feed outputs that are not valid) and stores two vec4s per map and row.
// Dispatch: ceil(count / local size) workgroups.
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
layout(push_constant) uniform Push { uint SW, SH, QP4, blockBase, count; } pc;

const uint R = 8u;
const uint ROWS = 2u;                            // output rows y and y + 2
const uint NV4 = (4u + 2u * (K2 - 1u) + 3u) / 4u;  // vec4s per Q row for 4 outputs

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  uint block = blocks[pc.blockBase + i];
  uint reach = 1u + 2u * (K2 - 1u);
  uint x0 = (block & 0xffffu) * R, y = (block >> 17) * 4u + (block >> 16) % 2u;
  if (x0 + reach >= pc.SW || y + reach >= pc.SH) return;
  bool second = y + 2u + reach < pc.SH;  // row y + 2 valid
  uint plane4 = pc.QP4 * pc.SH;
  // One output row and 4 columns at a time: M2 x 4 accumulators stay in registers (llvmpipe keeps
  // every lane's value of a local in a vector register: 128 of them would spill), the Q rows are
  // fetched again for each (texel fetches are cheap there). Per output the sums run over m, the tap
  // row and the tap column in that order.
  [[unroll]] for (uint j = 0u; j < ROWS; ++j) {
    if (j > 0u && !second) break;
    uint yj = y + 2u * j;
    [[unroll]] for (uint h = 0u; h < R / 4u; ++h) {
      float z[M2 * 4u];
      [[unroll]] for (uint i = 0u; i < M2 * 4u; ++i) z[i] = 0.0;
      [[unroll]] for (uint m = 0u; m < M1; ++m)
        [[unroll]] for (uint u = 0u; u < K2; ++u) {
          uint row = m * plane4 + (yj + 2u * u) * pc.QP4 + x0 / 4u + h;
          float a[4u * NV4];
          [[unroll]] for (uint k = 0u; k < NV4; ++k) {
            vec4 v4 = texelFetch(Q, int(row + k));
            [[unroll]] for (uint c = 0u; c < 4u; ++c) a[4u * k + c] = v4[c];
          }
          [[unroll]] for (uint v = 0u; v < K2; ++v)
            [[unroll]] for (uint n = 0u; n < M2; ++n) {
              float w = cnnWeight(OW2 + ((n * M1 + m) * K2 + u) * K2 + v);
              [[unroll]] for (uint r = 0u; r < 4u; ++r) z[n * 4u + r] += a[2u * v + r] * w;
            }
        }
      [[unroll]] for (uint n = 0u; n < M2; ++n) {
        float b = cnnWeight(OB2 + n);
        vec4 o;
        [[unroll]] for (uint c = 0u; c < 4u; ++c) o[c] = 1.0 / (1.0 + exp(-(z[n * 4u + c] + b)));
        t[n * plane4 + yj * pc.QP4 + x0 / 4u + h] = o;
      }
    }
  }
}

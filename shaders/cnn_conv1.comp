// cnn_conv1: dense first CNN layer and first pooling over the listed blocks (the shortcut of
// algorithms.md section 5), every patch position at once:
//   S_m(y,x) = sigmoid(b1_m + sum_uv G(y+u, x+v) k1_m(u,v)),
//   Q_m(y,x) = (S_m(y,x) + S_m(y,x+1) + S_m(y+1,x) + S_m(y+1,x+1)) / 4 (2x2 mean at stride 1).
// G is the padded gray image (cnn_pad.comp): a patch at top-left (cx, cy) reads its pooled map
// (r, c) at Q(cy+2r, cx+2c). S is never stored: each invocation computes 4 adjacent outputs in
// rows y .. y+3 of one listed 4x4 block (x0 = 4 bx, y = 4 by) from the 5 x 5 S values they pool,
// reading 9 rows of G as 3 aligned vec4s each. Q is stored split by column parity as cnn_conv2's
// T is (each row [parity 0 | parity 1], halves of QP/2 floats, x at half x % 2, index x / 2: a
// conv2 run reads 7 values of one parity as 2 vec4s), so each map row's 4 outputs are two vec2
// stores (x0, x0+2 and x0+1, x0+3 at index 2 bx of either half).
// Bindings: 0 G (texel buffer, RGBA32F: rows of GP floats), 1 weights: uniform buffer (common/cnn.glsl),
//           2 Q vec2[] (M1 planes of SH rows of QP floats; valid (SW-1) x (SH-1)),
//           3 blocks uint[] (bx | by << 16: the 4x4 blocks of Q some T run reads, from blockBase).
// Push: SW = W+P-K1, SH = H+P-K1 (the dense map extents), GP4 = GP/4 (row stride in vec4), QP2 =
//       QP/2 (in vec2), blockBase, count (listed blocks).
// Specialization: 0 local size (32), 2 M1 (5), 3 K1 (5), 7 weight vec4s (common/cnn.glsl).
// Dispatch: ceil(count / local size) workgroups, one invocation per listed block.
#version 450
#extension GL_EXT_control_flow_attributes : require
#define CNN_WEIGHTS_BINDING 1
#include "cnn.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 2) const uint M1 = 5;
layout(constant_id = 3) const uint K1 = 5;

layout(binding = 0) uniform samplerBuffer G;  // texel buffer (RGBA32F; common/texel.glsl)
layout(std430, binding = 2) writeonly buffer Q { vec2 q2[]; };
layout(std430, binding = 3) readonly buffer Blocks { uint blocks[]; };
layout(push_constant) uniform Push { uint SW, SH, GP4, QP2, blockBase, count; } pc;

const uint R = 4u;                       // outputs per invocation along x (one vec4)
const uint NV = (R + K1 + 3u) / 4u;      // vec4s per G row: R + 1 S columns need R + K1 values
const uint ROWS = 4u;                    // output rows per invocation (neighbours share an S row)
const uint SR = ROWS + 1u;               // S rows computed

void main() {
  // No early return: on lavapipe (Mesa 22.3) a load at a uniform offset (the weights, the push
  // constants) is one scalar load only outside control flow, and a gather of the 8 lanes after a
  // divergent return. Out-of-range invocations compute on a clamped entry and store nothing.
  uint block = blocks[pc.blockBase + min(gl_GlobalInvocationID.x, pc.count - 1u)];
  uint x0 = (block & 0xffffu) * R, y = (block >> 16) * ROWS;
  bool valid = gl_GlobalInvocationID.x < pc.count && x0 + 1u < pc.SW && y + 1u < pc.SH;
  // Rows y + r with y + r + 1 >= SH are not valid: their G rows are clamped and they are not stored.
  uint lastRow = pc.SH + K1 - 2u;  // the last row of G (cnn_pad: SH + K1 - 1 rows)
  float win[(K1 + SR - 1u) * 4u * NV];
  [[unroll]] for (uint u = 0u; u < K1 + SR - 1u; ++u)
    [[unroll]] for (uint k = 0u; k < NV; ++k) {
      vec4 t = texelFetch(G, int(min(y + u, lastRow) * pc.GP4 + x0 / 4u + k));
      [[unroll]] for (uint c = 0u; c < 4u; ++c) win[u * 4u * NV + 4u * k + c] = t[c];
    }
  uint plane2 = pc.QP2 * pc.SH;
  [[unroll]] for (uint m = 0u; m < M1; ++m) {
    float z[SR * (R + 1u)];
    [[unroll]] for (uint i = 0u; i < SR * (R + 1u); ++i) z[i] = 0.0;
    [[unroll]] for (uint u = 0u; u < K1; ++u)
      [[unroll]] for (uint v = 0u; v < K1; ++v) {
        float k = cnnWeight((m * K1 + u) * K1 + v);
        [[unroll]] for (uint r = 0u; r < SR; ++r)
          [[unroll]] for (uint i = 0u; i <= R; ++i) z[r * (R + 1u) + i] += win[(u + r) * 4u * NV + v + i] * k;
      }
    float b = cnnWeight(M1 * K1 * K1 + m);
    float sv[SR * (R + 1u)];
    [[unroll]] for (uint i = 0u; i < SR * (R + 1u); ++i) sv[i] = 1.0 / (1.0 + exp(-(z[i] + b)));
    [[unroll]] for (uint r = 0u; r < ROWS; ++r) {
      vec4 o;
      [[unroll]] for (uint i = 0u; i < R; ++i) {
        uint a = r * (R + 1u) + i;
        o[i] = 0.25 * (sv[a] + sv[a + 1u] + sv[a + R + 1u] + sv[a + R + 2u]);
      }
      uint at = m * plane2 + (y + r) * pc.QP2 + x0 / 4u;  // parity 0 at float x0 / 2 = 2 bx: vec2 bx
      if (valid && y + r + 1u < pc.SH) {
        q2[at] = o.xz;
        q2[at + pc.QP2 / 2u] = o.yw;
      }
    }
  }
}

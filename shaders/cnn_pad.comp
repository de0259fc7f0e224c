// cnn_pad: the padded gray image G that the dense CNN kernels read: G(y, x) = gray(clamp(y - P/2),
// clamp(x - P/2)), the edge replicated (the CnnSample border rule: a patch centred on (cx, cy) is
// the P x P window of G at top-left (cx, cy)). Rows of GP floats (a multiple of 4) so cnn_conv1
// reads aligned vec4s with no clamping; columns and rows past the pad repeat the edge.
// Only the part of G that cnn_conv1 reads for its listed blocks is written: the listed G blocks of
// one vec4 by 4 rows (the host lists every G block some listed conv1 block reads).
// Bindings: 0 gray (texel buffer, R32F: W*H), 1 G vec4[GH * GP/4], 2 blocks uint[] (x | y << 16: G blocks, vec4
//           column x, rows 4y..4y+3, from blockBase).
// Push: W, H, GP4 = GP/4, GH, blockBase, count (listed blocks). Specialization: 0 P (30).
// Dispatch: ceil(4 * count / 64) workgroups of 64; invocation i writes row i % 4 of block i / 4.
#version 450
#extension GL_EXT_control_flow_attributes : require
#include "texel.glsl"

layout(local_size_x = 64) in;
layout(constant_id = 0) const uint P = 30;

layout(binding = 0) uniform samplerBuffer Gray;  // texel buffer (R32F; common/texel.glsl)
layout(std430, binding = 1) writeonly buffer G { vec4 g[]; };
layout(std430, binding = 2) readonly buffer Blocks { uint blocks[]; };
layout(push_constant) uniform Push { uint W, H, GP4, GH, blockBase, count; } pc;

void main() {
  // No early return (uniform loads stay scalar on lavapipe: cnn_conv1.comp): an invocation past the
  // list or the image computes on a clamped entry and stores nothing.
  uint W = pc.W, H = pc.H, GP4 = pc.GP4, GH = pc.GH, count = pc.count;
  uint i = gl_GlobalInvocationID.x;
  uint block = blocks[pc.blockBase + min(i / 4u, count - 1u)];
  uint q = block & 0xffffu, y = (block >> 16) * 4u + i % 4u;
  bool valid = i / 4u < count && q < GP4 && y < GH;
  uint row = uint(clamp(int(y) - int(P / 2u), 0, int(H) - 1)) * W;
  vec4 v;
  [[unroll]] for (uint k = 0u; k < 4u; ++k) v[k] = texel1(Gray, row + uint(clamp(int(4u * q + k) - int(P / 2u), 0, int(W) - 1)));
  if (valid) g[y * GP4 + q] = v;
}

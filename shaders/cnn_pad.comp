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
#include "texel.glsl"

layout(local_size_x = 64) in;
layout(constant_id = 0) const uint P = 30;

layout(binding = 0) uniform samplerBuffer Gray;  // texel buffer (R32F; common/texel.glsl)
layout(std430, binding = 1) writeonly buffer G { vec4 g[]; };
layout(std430, binding = 2) readonly buffer Blocks { uint blocks[]; };
layout(push_constant) uniform Push { uint W, H, GP4, GH, blockBase, count; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i / 4u >= pc.count) return;
  uint block = blocks[pc.blockBase + i / 4u];
  uint q = block & 0xffffu, y = (block >> 16) * 4u + i % 4u;
  if (q >= pc.GP4 || y >= pc.GH) return;
  uint row = uint(clamp(int(y) - int(P / 2u), 0, int(pc.H) - 1)) * pc.W;
  vec4 v;
  for (uint i = 0u; i < 4u; ++i) v[i] = texel1(Gray, row + uint(clamp(int(4u * q + i) - int(P / 2u), 0, int(pc.W) - 1)));
  g[y * pc.GP4 + q] = v;
}

// cnn_pad: the padded gray image G that the dense CNN kernels read: G(y, x) = gray(clamp(y - P/2),
// clamp(x - P/2)), the edge replicated (the CnnSample border rule: a patch centred on (cx, cy) is
// the P x P window of G at top-left (cx, cy)). Rows of GP floats (a multiple of 4) so cnn_conv1
// reads aligned vec4s with no clamping; columns and rows past the pad repeat the edge.
// Only the part of G that cnn_conv1 reads for the listed Q tiles is written: per TW x TH tile, the
// TW/4 + 2 vec4 columns and TH + 5 rows from its top-left (neighbouring tiles write the same
// values).
// Bindings: 0 gray float[W*H], 1 G vec4[GH * GP/4], 2 tiles uint[] (x | y << 16: the Q tiles of
//           cnn_conv1, from tileBase).
// Push: W, H, GP4 = GP/4, GH, tileBase. Specialization: 0 P (30), 1 TW (32), 2 TH (8).
// Dispatch: listed tiles x ceil((TW/4 + 2)/8) x ceil((TH + 5)/8) workgroups of 8x8.
#version 450

layout(local_size_x = 8, local_size_y = 8) in;
layout(constant_id = 0) const uint P = 30;
layout(constant_id = 1) const uint TW = 32;
layout(constant_id = 2) const uint TH = 8;

layout(std430, binding = 0) readonly buffer Gray { float gray[]; };
layout(std430, binding = 1) writeonly buffer G { vec4 g[]; };
layout(std430, binding = 2) readonly buffer Tiles { uint tiles[]; };
layout(push_constant) uniform Push { uint W, H, GP4, GH, tileBase; } pc;

const uint kTileVec4s = TW / 4u + 2u, kTileRows = TH + 5u;  // the G region one Q tile reads (cnn_conv1)

void main() {
  uint tile = tiles[pc.tileBase + gl_WorkGroupID.x];
  uvec2 local = gl_WorkGroupID.yz * 8u + gl_LocalInvocationID.xy;
  if (local.x >= kTileVec4s || local.y >= kTileRows) return;
  uint q = (tile & 0xffffu) * (TW / 4u) + local.x, y = (tile >> 16) * TH + local.y;
  if (q >= pc.GP4 || y >= pc.GH) return;
  uint row = uint(clamp(int(y) - int(P / 2u), 0, int(pc.H) - 1)) * pc.W;
  vec4 v;
  for (uint i = 0u; i < 4u; ++i) v[i] = gray[row + uint(clamp(int(4u * q + i) - int(P / 2u), 0, int(pc.W) - 1))];
  g[y * pc.GP4 + q] = v;
}

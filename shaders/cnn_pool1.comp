// cnn_pool1: dense 2x2 mean of the conv1 maps at stride 1 (every patch alignment at once):
// Q_m(y,x) = (S(y,x) + S(y,x+1) + S(y+1,x) + S(y+1,x+1)) / 4. A patch at top-left (cx, cy) reads its
// pooled map (r, c) at Q(cy+2r, cx+2c).
// Bindings: 0 S float[M1][SH][SW], 1 Q float[M1][SH][SW] (same stride; valid (SW-1) x (SH-1)),
//           2 tiles uint[] (x | y << 16: 64x16 tiles of Q some sample reads, from tileBase).
// Push: SW, SH, tileBase. Specialization: 0 local X (16), 1 local Y (16), 2 M1 (5).
// Dispatch: listed tiles x 4 (workgroup y: which 16-column quarter of the 64-wide tile).
#version 450

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint M1 = 5;

layout(std430, binding = 0) readonly buffer S { float s[]; };
layout(std430, binding = 1) writeonly buffer Q { float q[]; };
layout(std430, binding = 2) readonly buffer Tiles { uint tiles[]; };
layout(push_constant) uniform Push { uint SW, SH, tileBase; } pc;

void main() {
  uint tile = tiles[pc.tileBase + gl_WorkGroupID.x];
  uvec2 g = uvec2(((tile & 0xffffu) * 4u + gl_WorkGroupID.y) * gl_WorkGroupSize.x, (tile >> 16) * gl_WorkGroupSize.y) +
            gl_LocalInvocationID.xy;
  if (g.x + 1u >= pc.SW || g.y + 1u >= pc.SH) return;
  uint plane = pc.SW * pc.SH;
  for (uint m = 0u; m < M1; ++m) {
    uint i = m * plane + g.y * pc.SW + g.x;
    q[i] = 0.25 * (s[i] + s[i + 1u] + s[i + pc.SW] + s[i + pc.SW + 1u]);
  }
}

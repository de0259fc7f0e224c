// cnn_patches: cuts the 30x30 gray patch around each CNN sample point out of the gray working image.
// Border rule (matched by ref::extractPatch): a centre outside the image is clamped into it; the
// patch spans [x-15, x+14] x [y-15, y+14]; pixels beyond the image edge replicate the edge.
// Bindings: 0 gray float[W*H] (row-major), 1 samples uvec2[N] (working px), 2 patches float[N*P*P]
//           (patch-major, then row-major).
// Push: W, H, N. Specialization: 0 local size X (256), 1 P patch side (30).
// Dispatch: ceil(N*P*P / local) x 1 x 1, one invocation per patch pixel.
#version 450

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint P = 30;

layout(std430, binding = 0) readonly buffer Gray { float gray[]; };
layout(std430, binding = 1) readonly buffer Samples { uvec2 samples[]; };
layout(std430, binding = 2) writeonly buffer Patches { float patches[]; };
layout(push_constant) uniform Push { uint W, H, N; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.N * P * P) return;
  uint s = i / (P * P), k = i % (P * P);
  uvec2 c = min(samples[s], uvec2(pc.W - 1u, pc.H - 1u));
  int x = clamp(int(c.x) - int(P / 2u) + int(k % P), 0, int(pc.W) - 1);
  int y = clamp(int(c.y) - int(P / 2u) + int(k / P), 0, int(pc.H) - 1);
  patches[i] = gray[uint(y) * pc.W + uint(x)];
}

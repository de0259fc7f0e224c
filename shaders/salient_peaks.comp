// salient_peaks: candidate salient points — 3x3 local maxima of the saliency map (ties: the
// earlier pixel wins) with value >= fraction * max — appended to a list the host sorts and thins.
// Bindings: 0 saliency float[] (W*H), 1 max: uniform buffer, uint (float bits, from salient_max; a
// uniform-buffer load at a constant offset is one scalar load on lavapipe, not a loop over the lanes),
// 2 candidates uvec2[] (x | y << 16, value bits; capacity maxCandidates), 3 counter uint[1] (zeroed).
// Push: W, H, fraction, maxCandidates. Dispatch: ceil(W/16) x ceil(H/16).
#version 450

layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer Saliency { float saliency[]; };
layout(std140, binding = 1) uniform Max { uint maxBits; };
layout(std430, binding = 2) writeonly buffer Candidates { uvec2 candidates[]; };
layout(std430, binding = 3) buffer Counter { uint found; };
layout(push_constant) uniform Push { uint W, H; float fraction; uint maxCandidates; } pc;

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= pc.W || p.y >= pc.H) return;
  uint i = p.y * pc.W + p.x;
  float v = saliency[i];
  float maxV = uintBitsToFloat(maxBits);
  if (v <= 0.0 || v < pc.fraction * maxV) return;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      int x = int(p.x) + dx, y = int(p.y) + dy;
      if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= int(pc.W) || y >= int(pc.H)) continue;
      uint j = uint(y) * pc.W + uint(x);
      float u = saliency[j];
      if (u > v || (u == v && j < i)) return;
    }
  }
  uint at = atomicAdd(found, 1u);
  if (at < pc.maxCandidates) candidates[at] = uvec2(p.x | (p.y << 16), floatBitsToUint(v));
}

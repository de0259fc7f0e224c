// salient_peaks: candidate salient points — 3x3 local maxima of the saliency map (ties: the
// earlier pixel wins) with value >= fraction * max — appended to a list the host sorts and thins.
// Bindings: 0 saliency (texel buffer, R32F: W*H), 1 max: uniform buffer, uint (float bits, from salient_max; a
// uniform-buffer load at a constant offset is one scalar load on lavapipe, not a loop over the lanes),
// 2 candidates uvec2[] (x | y << 16, value bits; capacity maxCandidates), 3 counter uint[1] (zeroed),
// 4 the same saliency as an RGBA32F texel buffer (ROW4's 4 middle pixels of a row: one fetch).
// Push: W, H, fraction, maxCandidates.
// Specialization: 0 ROW4 (W a multiple of 4: each invocation tests 4 adjacent pixels of a row,
// reading the 3 x 6 neighbourhood as one vec4 and two scalars per row: 9 buffer accesses instead
// of up to 36 (texel fetches; on lavapipe each a gather over the lanes).
// Dispatch: ceil(W/16) x ceil(H/16), or ceil(W/64) x ceil(H/16) with ROW4.
#version 450
#extension GL_EXT_control_flow_attributes : require
#include "texel.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(constant_id = 0) const bool ROW4 = false;
layout(binding = 0) uniform samplerBuffer Saliency;  // texel buffer (R32F)
layout(binding = 4) uniform samplerBuffer Saliency4;  // the same buffer, RGBA32F
layout(std140, binding = 1) uniform Max { uint maxBits; };
layout(std430, binding = 2) writeonly buffer Candidates { uvec2 candidates[]; };
layout(std430, binding = 3) buffer Counter { uint found; };
layout(push_constant) uniform Push { uint W, H; float fraction; uint maxCandidates; } pc;

// Columns x0-1 .. x0+4 of row y (clamped into the image; the caller ignores outside neighbours).
void row6(int x0, int y, out float v[6]) {
  uint base = uint(clamp(y, 0, int(pc.H) - 1)) * pc.W;
  vec4 c = texelFetch(Saliency4, int((base + uint(x0)) / 4u));
  v[0] = texel1(Saliency, base + uint(max(x0 - 1, 0)));
  v[1] = c.x;
  v[2] = c.y;
  v[3] = c.z;
  v[4] = c.w;
  v[5] = texel1(Saliency, base + uint(min(x0 + 4, int(pc.W) - 1)));
}

void emit(uvec2 p, float v, uint maxCandidates) {
  uint at = atomicAdd(found, 1u);
  if (at < maxCandidates) candidates[at] = uvec2(p.x | (p.y << 16), floatBitsToUint(v));
}

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  float maxV = uintBitsToFloat(maxBits);
  uint maxCandidates = pc.maxCandidates;  // read before any control flow (scalar on lavapipe)
  if (ROW4) {
    // No early return before the loads (on lavapipe a push constant read after a divergent return is
    // a gather of the lanes; frame_resize.comp): invocations outside the image test a clamped pixel
    // and emit nothing.
    bool inside = p.x * 4u < pc.W && p.y < pc.H;
    uvec2 q = min(p, uvec2(pc.W / 4u - 1u, pc.H - 1u));
    int x0 = int(q.x) * 4, y = int(q.y);
    float r[3][6];
    row6(x0, y - 1, r[0]);
    row6(x0, y, r[1]);
    row6(x0, y + 1, r[2]);
    bool peak[4];
    [[unroll]] for (int i = 0; i < 4; ++i) {
      float v = r[1][i + 1];
      peak[i] = inside && v > 0.0 && v >= pc.fraction * maxV;
      [[unroll]] for (int dy = -1; dy <= 1; ++dy)
        [[unroll]] for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          int x = x0 + i + dx, yy = y + dy;
          bool neighbour = x >= 0 && yy >= 0 && x < int(pc.W) && yy < int(pc.H);
          float u = r[dy + 1][i + 1 + dx];
          // Ties: the earlier pixel (row-major index) wins.
          peak[i] = peak[i] && !(neighbour && (u > v || (u == v && (dy < 0 || (dy == 0 && dx < 0)))));
        }
    }
    // One emit site in a loop over this invocation's peaks: the loop ends at once where no lane has
    // one (almost everywhere); on lavapipe an atomic or a store site is a loop over the lanes
    // whatever the mask, so four unrolled sites cost four passes. The host sorts the candidates.
    uint bits = 0u;
    [[unroll]] for (uint i = 0u; i < 4u; ++i) bits |= peak[i] ? 1u << i : 0u;
    while (bits != 0u) {
      uint i = uint(findLSB(bits));
      bits &= bits - 1u;
      float v = i == 0u ? r[1][1] : i == 1u ? r[1][2] : i == 2u ? r[1][3] : r[1][4];
      emit(uvec2(uint(x0) + i, q.y), v, maxCandidates);
    }
    return;
  }
  if (p.x >= pc.W || p.y >= pc.H) return;
  uint i = p.y * pc.W + p.x;
  float v = texel1(Saliency, i);
  if (v <= 0.0 || v < pc.fraction * maxV) return;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      int x = int(p.x) + dx, y = int(p.y) + dy;
      if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= int(pc.W) || y >= int(pc.H)) continue;
      uint j = uint(y) * pc.W + uint(x);
      float u = texel1(Saliency, j);
      if (u > v || (u == v && j < i)) return;
    }
  }
  emit(p, v, maxCandidates);
}

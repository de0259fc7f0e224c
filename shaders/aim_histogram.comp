// aim_histogram: first histogram stage. Scales feature n to v = (f - lo) / (hi - lo) (lo, hi of
// feature n, or over all features when `global` is set; v = 0 if hi == lo), bins it with
// bin = round(v*255), stores the bin for the lookup (aim_info) and counts it in a per-workgroup
// 256-bin histogram in shared memory (integer atomics), written out as one partial histogram.
// Bindings: 0 features (texel buffer, R32F: K*count), 1 minKeys, 2 maxKeys: uniform buffers of uvec4[kAimMaxKeyVecs]
// (key n at [n/4][n%4]; the global range's loop is unrolled: constant-offset loads), 3 bins uint[]
// (K*count), 4 partial uint[] (K*G*256: partial[(n*G + g)*256 + bin]).
// Push: count, G (= groups in x), global (0 per feature, 1 global). Spec: 0 K, 1 VEC4 (count a
// multiple of 4: 4 values per vec4 load and uvec4 bin store; on lavapipe every buffer access is a
// loop over the lanes; a run of equal bins among the 4 is counted with one atomic).
// Dispatch: G x K.
#version 450
#extension GL_EXT_control_flow_attributes : require
#include "aim.glsl"
#include "texel.glsl"

layout(local_size_x = 256) in;
layout(constant_id = 0) const uint K = 8u;
layout(constant_id = 1) const bool VEC4 = false;
layout(binding = 0) uniform samplerBuffer Features;  // texel buffer (R32F)
layout(std140, binding = 1) uniform MinKeys { uvec4 minKeys[kAimMaxKeyVecs]; };
layout(std140, binding = 2) uniform MaxKeys { uvec4 maxKeys[kAimMaxKeyVecs]; };
layout(std430, binding = 3) writeonly buffer Bins { uint bins[]; };
layout(std430, binding = 3) writeonly buffer Bins4 { uvec4 bins4[]; };  // the same buffer
layout(std430, binding = 4) writeonly buffer Partial { uint partial[]; };
layout(push_constant) uniform Push { uint count, G, global; } pc;

shared uint sHist[256];

void main() {
  uint t = gl_LocalInvocationID.x, g = gl_WorkGroupID.x, n = gl_WorkGroupID.y;
  sHist[t] = 0u;
  uint loKey = minKeys[n >> 2u][n & 3u], hiKey = maxKeys[n >> 2u][n & 3u];
  if (pc.global != 0u) {
    [[unroll]] for (uint m = 0u; m < K; ++m) {
      loKey = min(loKey, minKeys[m >> 2u][m & 3u]);
      hiKey = max(hiKey, maxKeys[m >> 2u][m & 3u]);
    }
  }
  float lo = keyFloat(loKey), hi = keyFloat(hiKey);
  float range = hi - lo;
  barrier();
  uint base = n * pc.count;
  if (VEC4) {
    for (uint q = g * 256u + t; q < pc.count / 4u; q += pc.G * 256u) {
      vec4 f = texel4(Features, base / 4u + q);
      uvec4 b;
      [[unroll]] for (uint c = 0u; c < 4u; ++c) b[c] = aimBin(range > 0.0 ? (f[c] - lo) / range : 0.0);
      // A run of equal bins among the 4 adds its length with one atomic (neighbouring pixels of
      // smooth features often share a bin; on lavapipe each atomic is a locked add per lane).
      uvec4 len = uvec4(1u);
      [[unroll]] for (uint i = 0u; i < 3u; ++i) {
        uint c = 2u - i;
        len[c] += b[c + 1u] == b[c] ? len[c + 1u] : 0u;
      }
      [[unroll]] for (uint c = 0u; c < 4u; ++c)
        if (c == 0u || b[c - 1u] != b[c]) atomicAdd(sHist[b[c]], len[c]);
      bins4[base / 4u + q] = b;
    }
  } else {
    for (uint i = g * 256u + t; i < pc.count; i += pc.G * 256u) {
      float v = range > 0.0 ? (texel1(Features, base + i) - lo) / range : 0.0;
      uint bin = aimBin(v);
      bins[base + i] = bin;
      atomicAdd(sHist[bin], 1u);
    }
  }
  barrier();
  partial[(n * pc.G + g) * 256u + t] = sHist[t];
}

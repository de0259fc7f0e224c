// aim_minmax: min and max of each of several maps (the K feature maps, or the one smoothed
// information map) as order-preserving uint keys (aim.glsl), reduced per subgroup and folded with
// one atomicMin/atomicMax per subgroup (no shared memory or barriers, which lavapipe runs as
// coroutine switches); deterministic.
// Bindings: 0 data (texel buffer, R32F: maps back to back, `count` each), 1 minKeys uint[maps] (host fills
// 0xFFFFFFFF), 2 maxKeys uint[maps] (host fills 0). Push: count.
// Dispatch: G x maps, any G >= 1 (grid-stride loop over the map).
#version 450
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "aim.glsl"
#include "texel.glsl"

layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer Data;  // texel buffer (R32F)
layout(std430, binding = 1) buffer MinKeys { uint minKeys[]; };
layout(std430, binding = 2) buffer MaxKeys { uint maxKeys[]; };
layout(push_constant) uniform Push { uint count; } pc;

void main() {
  uint t = gl_LocalInvocationID.x, map = gl_WorkGroupID.y;
  uint lo = 0xFFFFFFFFu, hi = 0u;
  uint base = map * pc.count;
  for (uint i = gl_WorkGroupID.x * 256u + t; i < pc.count; i += gl_NumWorkGroups.x * 256u) {
    uint k = floatKey(texel1(Data, base + i));
    lo = min(lo, k);
    hi = max(hi, k);
  }
  lo = subgroupMin(lo);
  hi = subgroupMax(hi);
  if (subgroupElect()) {
    atomicMin(minKeys[map], lo);
    atomicMax(maxKeys[map], hi);
  }
}

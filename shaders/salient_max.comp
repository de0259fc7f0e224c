// salient_max: the global maximum of the saliency map (values >= 0, so their float bits order as
// uints). A subgroup reduction, then one atomicMax per subgroup (no shared memory or barriers, which
// lavapipe runs as coroutine switches).
// Each thread reads 16 values as 4 texels of 4 (on lavapipe each fetch is a gather over the lanes).
// Bindings: 0 saliency (texel buffer, RGBA32F: n floats read as ceil(n/4) texels, values past n ignored), 1 result uint[1]
// (float bits; zeroed by the host). Push: n. Dispatch: ceil(n / 4096).
#version 450
#extension GL_KHR_shader_subgroup_arithmetic : require

layout(local_size_x = 256) in;
layout(binding = 0) uniform samplerBuffer Saliency4;  // texel buffer (RGBA32F; common/texel.glsl)
layout(std430, binding = 1) buffer Result { uint maxBits; };
layout(push_constant) uniform Push { uint n; } pc;

void main() {
  uint base = gl_WorkGroupID.x * 1024u + gl_LocalInvocationID.x;  // in vec4s
  float m = 0.0;
  for (uint k = 0u; k < 4u; ++k) {
    uint q = base + k * 256u;
    vec4 v = q * 4u < pc.n ? texelFetch(Saliency4, int(q)) : vec4(0.0);
    for (uint c = 0u; c < 4u; ++c)
      if (q * 4u + c < pc.n) m = max(m, v[c]);
  }
  m = subgroupMax(m);
  if (subgroupElect()) atomicMax(maxBits, floatBitsToUint(max(m, 0.0)));
}

// salient_max: the global maximum of the saliency map (values >= 0, so their float bits order as
// uints). A shared-memory reduction per workgroup, then one atomicMax.
// Each thread reads 16 values as 4 vec4s (on lavapipe every buffer access is a loop over the lanes).
// Bindings: 0 saliency float[] (n; read as vec4[ceil(n/4)], values past n ignored), 1 result uint[1]
// (float bits; zeroed by the host). Push: n. Dispatch: ceil(n / 4096).
#version 450

layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Saliency { vec4 saliency4[]; };
layout(std430, binding = 1) buffer Result { uint maxBits; };
layout(push_constant) uniform Push { uint n; } pc;

shared float partial[256];

void main() {
  uint base = gl_WorkGroupID.x * 1024u + gl_LocalInvocationID.x;  // in vec4s
  float m = 0.0;
  for (uint k = 0u; k < 4u; ++k) {
    uint q = base + k * 256u;
    vec4 v = q * 4u < pc.n ? saliency4[q] : vec4(0.0);
    for (uint c = 0u; c < 4u; ++c)
      if (q * 4u + c < pc.n) m = max(m, v[c]);
  }
  partial[gl_LocalInvocationID.x] = m;
  barrier();
  for (uint s = 128u; s > 0u; s >>= 1) {
    if (gl_LocalInvocationID.x < s) partial[gl_LocalInvocationID.x] = max(partial[gl_LocalInvocationID.x], partial[gl_LocalInvocationID.x + s]);
    barrier();
  }
  if (gl_LocalInvocationID.x == 0u) atomicMax(maxBits, floatBitsToUint(max(partial[0], 0.0)));
}

// aim_info: self-information of every valid pixel, sum over the K features of the tabulated
// -ln(p + 1e-6) of the pixel's bin (the bins aim_histogram counted, so lookup = counting).
// Bindings: 0 bins (texel buffer, R32UI: K*count), 1 table (texel buffer, R32F: K*256), 2 info float[] (count).
// Push: count. Spec: 0 K. Dispatch: ceil(count/256). Texel fetches and no early return or loop
// around them (on lavapipe a storage-buffer load is a loop over the lanes, a texel fetch a gather,
// and a push constant read after a divergent return a gather too); invocations past count read a
// clamped pixel and store nothing. Sums over n in order.
#version 450
#extension GL_EXT_control_flow_attributes : require

layout(local_size_x = 256) in;
layout(constant_id = 0) const uint K = 8u;
layout(binding = 0) uniform usamplerBuffer Bins;  // texel buffer (R32UI)
layout(binding = 1) uniform samplerBuffer Table;  // texel buffer (R32F)
layout(std430, binding = 2) writeonly buffer Info { float info[]; };
layout(push_constant) uniform Push { uint count; } pc;

void main() {
  uint count = pc.count;
  uint i = min(gl_GlobalInvocationID.x, count - 1u);
  float acc = 0.0;
  [[unroll]] for (uint n = 0u; n < K; ++n) acc += texelFetch(Table, int(n * 256u + texelFetch(Bins, int(n * count + i)).x)).x;
  if (gl_GlobalInvocationID.x < count) info[gl_GlobalInvocationID.x] = acc;
}

// aim_info: self-information of every valid pixel, sum over the K features of the tabulated
// -ln(p + 1e-6) of the pixel's bin (the bins aim_histogram counted, so lookup = counting).
// Bindings: 0 bins uint[] (K*count), 1 table float[] (K*256), 2 info float[] (count).
// Push: count. Spec: 0 K. Dispatch: ceil(count/256).
#version 450

layout(local_size_x = 256) in;
layout(constant_id = 0) const uint K = 8u;
layout(std430, binding = 0) readonly buffer Bins { uint bins[]; };
layout(std430, binding = 1) readonly buffer Table { float table[]; };
layout(std430, binding = 2) writeonly buffer Info { float info[]; };
layout(push_constant) uniform Push { uint count; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  float acc = 0.0;
  for (uint n = 0u; n < K; ++n) acc += table[n * 256u + bins[n * pc.count + i]];
  info[i] = acc;
}

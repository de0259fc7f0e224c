// aim_hist_sum: second histogram stage. Sums the G partial histograms of each feature and
// tabulates the self-information of every bin, -ln(count/count_total + 1e-6).
// Bindings: 0 partial uint[] (K*G*256), 1 hist uint[] (K*256), 2 table float[] (K*256).
// Push: count (pixels per feature), G. Dispatch: K workgroups of 256 (one invocation per bin).
#version 450

layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Partial { uint partial[]; };
layout(std430, binding = 1) writeonly buffer Hist { uint hist[]; };
layout(std430, binding = 2) writeonly buffer Table { float table[]; };
layout(push_constant) uniform Push { uint count, G; } pc;

void main() {
  uint t = gl_LocalInvocationID.x, n = gl_WorkGroupID.x;
  uint s = 0u;
  for (uint g = 0u; g < pc.G; ++g) s += partial[(n * pc.G + g) * 256u + t];
  hist[n * 256u + t] = s;
  table[n * 256u + t] = -log(float(s) / float(pc.count) + 1e-6);
}

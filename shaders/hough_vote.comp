// hough_vote: every (edge point, angle) pair votes once in the accumulator, for angles only in
// windows around 0 deg (vertical lines) and 90 deg (horizontal lines). rho = round(x cos t + y sin t)
// shifted by rhoOffset; the products are `precise` so every device rounds as the CPU reference does.
// Bindings: 0 points (texel buffer, R32UI: x | y << 16), 1 counter: uniform buffer, uint (edges found), 2 angles:
// uniform buffer of vec4[127] (cos, sin of angle a at [a/2].xy or .zw; nAngles <= 254), 3 accumulator
// uint[nAngles * nRho] (zeroed by the host). Uniform buffers: on lavapipe a storage-buffer load is a
// loop over the lanes, a uniform-buffer load a scalar load (constant offset) or a plain gather.
// Push: maxPoints, nAngles, nRho, rhoOffset. Dispatch: a fixed grid; threads stride over the points
// and each casts a point's votes for every angle (one point load per point, not per vote).
#version 450

layout(local_size_x = 256) in;
layout(binding = 0) uniform usamplerBuffer Points;  // texel buffer (R32UI; common/texel.glsl)
layout(std140, binding = 1) uniform Counter { uint total; };
layout(std140, binding = 2) uniform Angles { vec4 angles[127]; };
layout(std430, binding = 3) buffer Accumulator { uint acc[]; };
layout(push_constant) uniform Push { uint maxPoints, nAngles, nRho; int rhoOffset; } pc;

void main() {
  uint n = min(total, pc.maxPoints);
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint k = gl_GlobalInvocationID.x; k < n; k += stride) {
    uint p = texelFetch(Points, int(k)).x;
    float x = float(p & 0xffffu), y = float(p >> 16);
    for (uint a = 0u; a < pc.nAngles; ++a) {
      vec4 pair = angles[a >> 1u];
      vec2 cs = (a & 1u) == 0u ? pair.xy : pair.zw;
      precise float rho = x * cs.x + y * cs.y;
      int r = int(floor(rho + 0.5)) + pc.rhoOffset;
      if (r >= 0 && r < int(pc.nRho)) atomicAdd(acc[a * pc.nRho + uint(r)], 1u);
    }
  }
}

// hough_vote: every (edge point, angle) pair votes once in the accumulator, for angles only in
// windows around 0 deg (vertical lines) and 90 deg (horizontal lines). rho = round(x cos t + y sin t)
// shifted by rhoOffset; the products are `precise` so every device rounds as the CPU reference does.
// Bindings: 0 points uint[] (x | y << 16), 1 counter uint[1] (edges found), 2 angles vec2[]
// (cos, sin per angle), 3 accumulator uint[nAngles * nRho] (zeroed by the host).
// Push: maxPoints, nAngles, nRho, rhoOffset. Dispatch: a fixed grid; threads stride over the pairs.
#version 450

layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Points { uint points[]; };
layout(std430, binding = 1) readonly buffer Counter { uint total; };
layout(std430, binding = 2) readonly buffer Angles { vec2 angles[]; };
layout(std430, binding = 3) buffer Accumulator { uint acc[]; };
layout(push_constant) uniform Push { uint maxPoints, nAngles, nRho; int rhoOffset; } pc;

void main() {
  uint n = min(total, pc.maxPoints) * pc.nAngles;
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint k = gl_GlobalInvocationID.x; k < n; k += stride) {
    uint p = points[k / pc.nAngles];
    uint a = k % pc.nAngles;
    vec2 cs = angles[a];
    precise float rho = float(p & 0xffffu) * cs.x + float(p >> 16) * cs.y;
    int r = int(floor(rho + 0.5)) + pc.rhoOffset;
    if (r >= 0 && r < int(pc.nRho)) atomicAdd(acc[a * pc.nRho + uint(r)], 1u);
  }
}

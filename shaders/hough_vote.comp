// hough_vote: every (edge point, angle) pair votes once in the accumulator, for angles only in
// windows around 0 deg (vertical lines) and 90 deg (horizontal lines). rho = round(x cos t + y sin t)
// shifted by rhoOffset; the products are `precise` so every device rounds as the CPU reference does.
// Bindings: 0 points (texel buffer, R32UI: x | y << 16), 1 counter: uniform buffer, uint (edges found), 2 angles:
// uniform buffer of vec4[127] (cos, sin of angle a at [a/2].xy or .zw; nAngles <= 254), 3 accumulator
// uint[nAngles * nRho] (zeroed by the host).
// Push: maxPoints, nRho, rhoOffset. Specialization: 0 NA (nAngles: the angle loop is unrolled).
// Dispatch: indirect, ceil(min(count, maxPoints) / 256) groups (dispatch_args.comp): one point per
// invocation and no loop or early return, so on lavapipe the angles and push constants are scalar
// loads (in a loop or after a divergent branch each is a gather of the lanes); the votes are one
// atomic per lane and angle.
#version 450
#extension GL_EXT_control_flow_attributes : require

layout(local_size_x = 256) in;
layout(constant_id = 0) const uint NA = 18u;
layout(binding = 0) uniform usamplerBuffer Points;  // texel buffer (R32UI; common/texel.glsl)
layout(std140, binding = 1) uniform Counter { uint total; };
layout(std140, binding = 2) uniform Angles { vec4 angles[127]; };
layout(std430, binding = 3) buffer Accumulator { uint acc[]; };
layout(push_constant) uniform Push { uint maxPoints, nRho; int rhoOffset; } pc;

void main() {
  uint n = min(total, pc.maxPoints);  // >= 1: no group runs otherwise
  uint k = gl_GlobalInvocationID.x;
  uint p = texelFetch(Points, int(min(k, n - 1u))).x;
  float x = float(p & 0xffffu), y = float(p >> 16);
  [[unroll]] for (uint a = 0u; a < NA; ++a) {
    vec4 pair = angles[a >> 1u];
    vec2 cs = (a & 1u) == 0u ? pair.xy : pair.zw;
    precise float rho = x * cs.x + y * cs.y;
    int r = int(floor(rho + 0.5)) + pc.rhoOffset;
    if (k < n && r >= 0 && r < int(pc.nRho)) atomicAdd(acc[a * pc.nRho + uint(r)], 1u);
  }
}

// hough_vote: every (edge point, angle) pair votes once in the accumulator, for angles only in
// windows around 0 deg (vertical lines) and 90 deg (horizontal lines). rho = round(x cos t + y sin t)
// shifted by rhoOffset; the products are `precise` so every device rounds as the CPU reference does.
// Bindings: 0 points (texel buffer, R32UI: x | y << 16), 1 counter: uniform buffer, uint (edges found), 2 angles:
// uniform buffer of vec4[127] (cos, sin of angle a at [a/2].xy or .zw; nAngles <= 254), 3 accumulator
// uint[nAngles * nRho] (zeroed by the host).
// Push: maxPoints, nRho, rhoOffset. Specialization: 0 NA (nAngles: the angle loop is unrolled).
// Dispatch: indirect, ceil(min(count, maxPoints) / (PPI * 256)) groups (dispatch_args.comp): PPI = 4
// consecutive points per invocation and no loop or early return. Every angle and push constant is
// read first, before any atomic: on lavapipe a uniform load after a divergent branch (the atomics'
// ifs) or in a loop is a gather of the lanes, and one outside control flow a scalar load.
// Per angle, a run of consecutive points in one cell adds its length with one atomic: the list is in
// row order within each of hough_compact's subgroups, so at near-horizontal angles neighbouring
// points of a horizontal edge share a cell (an atomic is the dominant cost of this kernel on
// lavapipe: a locked add per lane; on GPUs fewer atomics on the same hot cells). Integer sums: the
// accumulator does not depend on how the votes are grouped.
#version 450
#extension GL_EXT_control_flow_attributes : require

layout(local_size_x = 256) in;
layout(constant_id = 0) const uint NA = 18u;
layout(binding = 0) uniform usamplerBuffer Points;  // texel buffer (R32UI; common/texel.glsl)
layout(std140, binding = 1) uniform Counter { uint total; };
layout(std140, binding = 2) uniform Angles { vec4 angles[127]; };
layout(std430, binding = 3) buffer Accumulator { uint acc[]; };
layout(push_constant) uniform Push { uint maxPoints, nRho; int rhoOffset; } pc;

const uint PPI = 4u;  // points per invocation (the host's dispatch_args perGroup is PPI x 256)

void main() {
  uint n = min(total, pc.maxPoints);  // >= 1: no group runs otherwise
  uint nRho = pc.nRho;
  int rhoOffset = pc.rhoOffset;
  vec2 cs[NA];
  [[unroll]] for (uint a = 0u; a < NA; ++a) {
    vec4 pair = angles[a >> 1u];
    cs[a] = (a & 1u) == 0u ? pair.xy : pair.zw;
  }
  uint k0 = gl_GlobalInvocationID.x * PPI;
  float x[PPI], y[PPI];
  [[unroll]] for (uint j = 0u; j < PPI; ++j) {
    uint p = texelFetch(Points, int(min(k0 + j, n - 1u))).x;
    x[j] = float(p & 0xffffu);
    y[j] = float(p >> 16);
  }
  [[unroll]] for (uint a = 0u; a < NA; ++a) {
    int r[PPI];
    bool valid[PPI];
    [[unroll]] for (uint j = 0u; j < PPI; ++j) {
      precise float rho = x[j] * cs[a].x + y[j] * cs[a].y;
      r[j] = int(floor(rho + 0.5)) + rhoOffset;
      valid[j] = k0 + j < n && r[j] >= 0 && r[j] < int(nRho);
    }
    // Runs of consecutive valid points in one cell: the first adds the run's length.
    uint len[PPI];
    [[unroll]] for (uint i = 0u; i < PPI; ++i) {
      uint j = PPI - 1u - i;
      len[j] = 1u;
      if (j + 1u < PPI) len[j] += valid[j + 1u] && r[j + 1u] == r[j] ? len[j + 1u] : 0u;
    }
    [[unroll]] for (uint j = 0u; j < PPI; ++j) {
      bool head = j == 0u || !(valid[j - 1u] && r[j - 1u] == r[j]);
      if (valid[j] && head) atomicAdd(acc[a * nRho + uint(r[j])], len[j]);
    }
  }
}

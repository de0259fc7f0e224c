// hough_peaks: local maxima of the accumulator (>= every neighbour in a 3x3 angle x rho window,
// angles of the same window only) with at least minVotes, appended to a candidate list.
// Bindings: 0 accumulator (texel buffer, R32UI: nAngles * nRho), 1 candidates uvec2[] (angle | rho << 8, votes;
// capacity maxCandidates), 2 counter uint[1] (candidates found; zeroed by the host).
// Push: nAngles, nRho, anglesPerWindow, minVotes, maxCandidates. Dispatch: ceil(nAngles*nRho / 256).
#version 450

layout(local_size_x = 256) in;
layout(binding = 0) uniform usamplerBuffer Accumulator;  // texel buffer (R32UI; common/texel.glsl)
uint acc(uint i) { return texelFetch(Accumulator, int(i)).x; }
layout(std430, binding = 1) writeonly buffer Candidates { uvec2 candidates[]; };
layout(std430, binding = 2) buffer Counter { uint found; };
layout(push_constant) uniform Push { uint nAngles, nRho, anglesPerWindow, minVotes, maxCandidates; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.nAngles * pc.nRho) return;
  uint a = i / pc.nRho, r = i % pc.nRho;
  uint v = acc(i);
  if (v < pc.minVotes) return;
  uint window = a / pc.anglesPerWindow;
  for (int da = -1; da <= 1; ++da) {
    int na = int(a) + da;
    if (na < 0 || na >= int(pc.nAngles) || uint(na) / pc.anglesPerWindow != window) continue;
    for (int dr = -1; dr <= 1; ++dr) {
      int nr = int(r) + dr;
      if (nr < 0 || nr >= int(pc.nRho) || (da == 0 && dr == 0)) continue;
      uint u = acc(uint(na) * pc.nRho + uint(nr));
      // Ties: the earlier cell (smaller index) wins, so a plateau yields one peak.
      if (u > v || (u == v && (uint(na) * pc.nRho + uint(nr)) < i)) return;
    }
  }
  uint at = atomicAdd(found, 1u);
  if (at < pc.maxCandidates) candidates[at] = uvec2(a | (r << 8), v);
}

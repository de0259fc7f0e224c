// hough_compact: edge mask -> list of edge-pixel coordinates (thesis 3.3.3: one kernel builds the
// coordinate array, the next votes). Each workgroup counts its edges in shared memory, reserves a
// range with one global atomic, then writes its points; the order across groups is arbitrary
// (votes are integer atomics, so the accumulator does not depend on it).
// Each invocation reads 4 consecutive mask pixels with one uvec4 load (on lavapipe every buffer
// access is a loop over the lanes) and reserves their slots with one shared atomic.
// Bindings: 0 mask uint[] (W*H, 0/1; read as uvec4[ceil(W*H/4)], pixels past W*H ignored),
// 1 points uint[] (x | y << 16, capacity maxPoints), 2 counter uint[1] (total edges found, may
// exceed maxPoints; zeroed by the host).
// Push: W, H, maxPoints. Dispatch: ceil(W*H / 1024).
#version 450

layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Mask { uvec4 mask4[]; };
layout(std430, binding = 1) writeonly buffer Points { uint points[]; };
layout(std430, binding = 2) buffer Counter { uint total; };
layout(push_constant) uniform Push { uint W, H, maxPoints; } pc;

shared uint groupCount;
shared uint groupBase;

void main() {
  if (gl_LocalInvocationIndex == 0u) groupCount = 0u;
  barrier();
  uint q = gl_GlobalInvocationID.x, n = pc.W * pc.H;
  uvec4 m = q * 4u < n ? mask4[q] : uvec4(0u);
  bvec4 edge;
  uint count = 0u;
  for (uint k = 0u; k < 4u; ++k) {
    edge[k] = q * 4u + k < n && m[k] != 0u;
    count += edge[k] ? 1u : 0u;
  }
  uint slot = 0u;
  if (count != 0u) slot = atomicAdd(groupCount, count);
  barrier();
  if (gl_LocalInvocationIndex == 0u && groupCount != 0u) groupBase = atomicAdd(total, groupCount);
  barrier();
  for (uint k = 0u; k < 4u; ++k) {
    if (!edge[k]) continue;
    uint at = groupBase + slot++, i = q * 4u + k;
    if (at < pc.maxPoints) points[at] = (i % pc.W) | ((i / pc.W) << 16);
  }
}

// hough_compact: edge mask -> list of edge-pixel coordinates (thesis 3.3.3: one kernel builds the
// coordinate array, the next votes). Each workgroup counts its edges in shared memory, reserves a
// range with one global atomic, then writes its points; the order across groups is arbitrary
// (votes are integer atomics, so the accumulator does not depend on it).
// Bindings: 0 mask uint[] (W*H, 0/1), 1 points uint[] (x | y << 16, capacity maxPoints),
// 2 counter uint[1] (total edges found, may exceed maxPoints; zeroed by the host).
// Push: W, H, maxPoints. Dispatch: ceil(W*H / 256).
#version 450

layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Mask { uint mask[]; };
layout(std430, binding = 1) writeonly buffer Points { uint points[]; };
layout(std430, binding = 2) buffer Counter { uint total; };
layout(push_constant) uniform Push { uint W, H, maxPoints; } pc;

shared uint groupCount;
shared uint groupBase;

void main() {
  if (gl_LocalInvocationIndex == 0u) groupCount = 0u;
  barrier();
  uint i = gl_GlobalInvocationID.x;
  bool edge = i < pc.W * pc.H && mask[i] != 0u;
  uint slot = 0u;
  if (edge) slot = atomicAdd(groupCount, 1u);
  barrier();
  if (gl_LocalInvocationIndex == 0u && groupCount != 0u) groupBase = atomicAdd(total, groupCount);
  barrier();
  if (edge) {
    uint at = groupBase + slot;
    if (at < pc.maxPoints) points[at] = (i % pc.W) | ((i / pc.W) << 16);
  }
}

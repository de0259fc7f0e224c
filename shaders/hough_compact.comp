// hough_compact: edge mask -> list of edge-pixel coordinates (thesis 3.3.3: one kernel builds the
// coordinate array, the next votes). Each subgroup counts its edges (subgroup prefix sums),
// reserves a range with one global atomic, then writes its points; the order across subgroups is
// arbitrary (votes are integer atomics, so the accumulator does not depend on it). No shared
// memory or barrier (lavapipe runs barriers as coroutine switches).
// Each invocation reads 4 consecutive mask pixels with one uvec4 load (on lavapipe every buffer
// access is a loop over the lanes) and stores its points in a loop over its edges (none in most).
// Bindings: 0 mask (texel buffer, RGBA32UI: W*H uints 0/1 read as ceil(W*H/4) texels, pixels past W*H ignored),
// 1 points uint[] (x | y << 16, capacity maxPoints), 2 counter uint[1] (total edges found, may
// exceed maxPoints; zeroed by the host).
// Push: W, H, maxPoints. Dispatch: ceil(W*H / 1024).
#version 450
#extension GL_EXT_control_flow_attributes : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_ballot : require

layout(local_size_x = 256) in;
layout(binding = 0) uniform usamplerBuffer Mask4;  // texel buffer (RGBA32UI; common/texel.glsl)
layout(std430, binding = 1) writeonly buffer Points { uint points[]; };
layout(std430, binding = 2) buffer Counter { uint total; };
layout(push_constant) uniform Push { uint W, H, maxPoints; } pc;

void main() {
  uint q = gl_GlobalInvocationID.x, n = pc.W * pc.H;
  uint W = pc.W, maxPoints = pc.maxPoints;  // read before any control flow (scalar loads on lavapipe)
  uvec4 m = texelFetch(Mask4, int(min(q, (n - 1u) / 4u)));
  uint bits = 0u;  // bit k: pixel 4 q + k is an edge
  [[unroll]] for (uint k = 0u; k < 4u; ++k) bits |= q * 4u + k < n && m[k] != 0u ? 1u << k : 0u;
  uint count = bitCount(bits);
  uint slot = subgroupExclusiveAdd(count), sum = subgroupAdd(count), base = 0u;
  if (subgroupElect() && sum != 0u) base = atomicAdd(total, sum);
  base = subgroupBroadcastFirst(base);
  // One store site in a loop over this invocation's edges: the loop ends when every lane is done,
  // so the usual subgroup without edges stores nothing (on lavapipe a store site is a loop over the
  // lanes whatever the mask: four unrolled sites cost four passes).
  while (bits != 0u) {
    uint k = uint(findLSB(bits));
    bits &= bits - 1u;
    uint at = base + slot++, i = q * 4u + k;
    if (at < maxPoints) points[at] = (i % W) | ((i / W) << 16);
  }
}

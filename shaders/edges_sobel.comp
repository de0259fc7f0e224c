// edges_sobel: 3x3 Sobel gradient magnitude sqrt(gx^2 + gy^2) of the gray image (BORDER_REFLECT_101,
// as cv::Sobel), the edge mask magnitude > threshold, and the edge count (a subgroup sum, one atomic
// per subgroup: no shared memory or barrier, which lavapipe runs as coroutine switches).
// Bindings: 0 gray (texel buffer, R32F: W*H), 1 magnitude float[] (W*H), 2 mask uint[] (W*H, 0 or 1),
//           4 the same gray as an RGBA32F texel buffer (ROW4's 4 middle pixels of a row: one fetch,
//           on lavapipe one call instead of 4),
// 3 counter uint[1] (zeroed by the host). Push: W, H, threshold.
// Specialization: 0 ROW4 (W is a multiple of 4: each invocation computes 4 adjacent pixels of a row
// from one vec4 and two scalar loads per image row and stores one vec4 of each output, 11 buffer
// accesses instead of 40 for 4 pixels: on lavapipe a store is a loop over the lanes, a fetch a gather).
// 1 MAGNITUDE (false: the magnitude is not stored; only tests read it, and on lavapipe each store is
// a loop over the lanes).
// Dispatch: ceil(W/16) x ceil(H/16), or ceil(W/64) x ceil(H/16) with ROW4.
#version 450
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_EXT_control_flow_attributes : require
#include "image.glsl"
#include "texel.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(constant_id = 0) const bool ROW4 = false;
layout(constant_id = 1) const bool MAGNITUDE = true;
layout(binding = 0) uniform samplerBuffer Gray;  // texel buffer (R32F)
layout(binding = 4) uniform samplerBuffer Gray4;  // the same buffer, RGBA32F
layout(std430, binding = 1) writeonly buffer Mag { float mag[]; };
layout(std430, binding = 1) writeonly buffer Mag4 { vec4 mag4[]; };
layout(std430, binding = 2) writeonly buffer Mask { uint mask[]; };
layout(std430, binding = 2) writeonly buffer Mask4 { uvec4 mask4[]; };
layout(std430, binding = 3) buffer Counter { uint edgeCount; };
layout(push_constant) uniform Push { uint W, H; float threshold; } pc;

float g(int x, int y) {
  return texel1(Gray, uint(reflect101(y, int(pc.H))) * pc.W + uint(reflect101(x, int(pc.W))));
}

// Columns x0-1 .. x0+4 of row y (reflected), x0 a multiple of 4 (ROW4).
void row6(int x0, int y, out float v[6]) {
  uint base = uint(reflect101(y, int(pc.H))) * pc.W;
  vec4 c = texelFetch(Gray4, int((base + uint(x0)) / 4u));
  v[0] = texel1(Gray, base + uint(reflect101(x0 - 1, int(pc.W))));
  v[1] = c.x;
  v[2] = c.y;
  v[3] = c.z;
  v[4] = c.w;
  v[5] = texel1(Gray, base + uint(reflect101(x0 + 4, int(pc.W))));
}

void main() {
  // No early exit around the work: on lavapipe (Mesa 22.3) a load at a uniform offset (the push
  // constants) is one scalar load only outside control flow; invocations outside the image compute
  // a clamped pixel and store nothing.
  uint edges = 0u;
  uvec2 g0 = gl_GlobalInvocationID.xy;
  if (ROW4) {
    bool inside = g0.x * 4u < pc.W && g0.y < pc.H;
    uvec2 p = min(g0, uvec2(pc.W / 4u - 1u, pc.H - 1u));
    int x0 = int(p.x) * 4, y = int(p.y);
    float t[6], c[6], b[6];
    row6(x0, y - 1, t);
    row6(x0, y, c);
    row6(x0, y + 1, b);
    vec4 m;
    [[unroll]] for (uint i = 0u; i < 4u; ++i) {
      float gx = (t[i + 2u] - t[i]) + 2.0 * (c[i + 2u] - c[i]) + (b[i + 2u] - b[i]);
      float gy = (b[i] - t[i]) + 2.0 * (b[i + 1u] - t[i + 1u]) + (b[i + 2u] - t[i + 2u]);
      m[i] = sqrt(gx * gx + gy * gy);
    }
    uint i4 = (uint(y) * pc.W + uint(x0)) / 4u;
    uvec4 e = uvec4(greaterThan(m, vec4(pc.threshold)));
    if (inside) {
      if (MAGNITUDE) mag4[i4] = m;
      mask4[i4] = e;
      edges = e.x + e.y + e.z + e.w;
    }
  } else {
    bool inside = g0.x < pc.W && g0.y < pc.H;
    uvec2 p = min(g0, uvec2(pc.W - 1u, pc.H - 1u));
    int x = int(p.x), y = int(p.y);
    float gx = (g(x + 1, y - 1) - g(x - 1, y - 1)) + 2.0 * (g(x + 1, y) - g(x - 1, y)) + (g(x + 1, y + 1) - g(x - 1, y + 1));
    float gy = (g(x - 1, y + 1) - g(x - 1, y - 1)) + 2.0 * (g(x, y + 1) - g(x, y - 1)) + (g(x + 1, y + 1) - g(x + 1, y - 1));
    float m = sqrt(gx * gx + gy * gy);
    uint i = p.y * pc.W + p.x;
    uint e = m > pc.threshold ? 1u : 0u;
    if (inside) {
      if (MAGNITUDE) mag[i] = m;
      mask[i] = e;
      edges = e;
    }
  }
  uint sum = subgroupAdd(edges);
  if (subgroupElect() && sum != 0u) atomicAdd(edgeCount, sum);
}

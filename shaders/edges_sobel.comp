// edges_sobel: 3x3 Sobel gradient magnitude sqrt(gx^2 + gy^2) of the gray image (BORDER_REFLECT_101,
// as cv::Sobel), the edge mask magnitude > threshold, and the edge count (one atomic per workgroup).
// Bindings: 0 gray float[] (W*H), 1 magnitude float[] (W*H), 2 mask uint[] (W*H, 0 or 1),
// 3 counter uint[1] (zeroed by the host). Push: W, H, threshold. Dispatch: ceil(W/16) x ceil(H/16).
#version 450
#include "image.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer Gray { float gray[]; };
layout(std430, binding = 1) writeonly buffer Mag { float mag[]; };
layout(std430, binding = 2) writeonly buffer Mask { uint mask[]; };
layout(std430, binding = 3) buffer Counter { uint edgeCount; };
layout(push_constant) uniform Push { uint W, H; float threshold; } pc;

shared uint groupCount;

float g(int x, int y) {
  return gray[uint(reflect101(y, int(pc.H))) * pc.W + uint(reflect101(x, int(pc.W)))];
}

void main() {
  if (gl_LocalInvocationIndex == 0u) groupCount = 0u;
  barrier();
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x < pc.W && p.y < pc.H) {
    int x = int(p.x), y = int(p.y);
    float gx = (g(x + 1, y - 1) - g(x - 1, y - 1)) + 2.0 * (g(x + 1, y) - g(x - 1, y)) + (g(x + 1, y + 1) - g(x - 1, y + 1));
    float gy = (g(x - 1, y + 1) - g(x - 1, y - 1)) + 2.0 * (g(x, y + 1) - g(x, y - 1)) + (g(x + 1, y + 1) - g(x + 1, y - 1));
    float m = sqrt(gx * gx + gy * gy);
    uint i = p.y * pc.W + p.x;
    mag[i] = m;
    uint e = m > pc.threshold ? 1u : 0u;
    mask[i] = e;
    if (e != 0u) atomicAdd(groupCount, 1u);
  }
  barrier();
  if (gl_LocalInvocationIndex == 0u && groupCount != 0u) atomicAdd(edgeCount, groupCount);
}

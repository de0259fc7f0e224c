// aim_blur: one pass (horizontal or vertical) of the separable Gaussian blur of the information
// map on the valid region, taps exp(-i^2/(2 sigma^2)) for i = -radius..radius normalized to sum 1,
// border BORDER_REFLECT_101 (as cv::sepFilter2D in the reference). Run twice: x then y.
// Bindings: 0 src float[] (vw*vh), 1 dst float[] (vw*vh).
// Push: vw, vh, radius, sigma (AIM px), horizontal (1 = along x, 0 = along y).
// Dispatch: ceil(vw/16) x ceil(vh/16).
#version 450
#include "aim.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uint vw, vh; int radius; float sigma; uint horizontal; } pc;

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= pc.vw || p.y >= pc.vh) return;
  float inv2s2 = 1.0 / (2.0 * pc.sigma * pc.sigma);
  float sum = 0.0;
  for (int i = -pc.radius; i <= pc.radius; ++i) sum += exp(-float(i * i) * inv2s2);
  float acc = 0.0;
  for (int i = -pc.radius; i <= pc.radius; ++i) {
    float wgt = exp(-float(i * i) * inv2s2) / sum;
    uint idx = pc.horizontal != 0u
                   ? p.y * pc.vw + uint(reflect101Any(int(p.x) + i, int(pc.vw)))
                   : uint(reflect101Any(int(p.y) + i, int(pc.vh))) * pc.vw + p.x;
    acc += wgt * src[idx];
  }
  dst[p.y * pc.vw + p.x] = acc;
}

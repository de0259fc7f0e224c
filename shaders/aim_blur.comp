// aim_blur: one pass (horizontal or vertical) of the separable Gaussian blur of the information
// map on the valid region, taps exp(-i^2/(2 sigma^2)) for i = -radius..radius normalized to sum 1,
// border BORDER_REFLECT_101 (as cv::sepFilter2D in the reference). Run twice: x then y.
// Bindings: 0 src (texel buffer, R32F: vw*vh), 1 dst float[] (vw*vh).
// Push: vw, vh, radius, sigma (AIM px).
// Specialization: 0 HORIZONTAL (along x, else along y), 1 ROW4 (vw a multiple of 4: each
// invocation computes 4 adjacent outputs of a row, loading each source value once for all 4
// (horizontal: 2*radius + 4 loads instead of 4*(2*radius + 1); vertical: one vec4 per tap) and
// storing one vec4; on lavapipe each store is a loop over the lanes, each fetch a gather). Each output sums its
// taps in the same order either way.
// Dispatch: ceil(vw/16) x ceil(vh/16), or ceil(vw/64) x ceil(vh/16) with ROW4.
#version 450
#extension GL_EXT_control_flow_attributes : require
#include "aim.glsl"
#include "texel.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(constant_id = 0) const bool HORIZONTAL = true;
layout(constant_id = 1) const bool ROW4 = false;
layout(binding = 0) uniform samplerBuffer Src;  // texel buffer (R32F)
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(std430, binding = 1) writeonly buffer Dst4 { vec4 dst4[]; };  // the same buffer
layout(push_constant) uniform Push { uint vw, vh; int radius; float sigma; } pc;

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  float inv2s2 = 1.0 / (2.0 * pc.sigma * pc.sigma);
  if (ROW4) {
    uint x0 = p.x * 4u;
    if (x0 >= pc.vw || p.y >= pc.vh) return;
    float sum = 0.0;
    for (int i = -pc.radius; i <= pc.radius; ++i) sum += exp(-float(i * i) * inv2s2);
    vec4 acc = vec4(0.0);
    if (HORIZONTAL) {
      // Source column x0 + j feeds output k with tap j - k.
      for (int j = -pc.radius; j <= pc.radius + 3; ++j) {
        float v = texel1(Src, p.y * pc.vw + uint(reflect101Any(int(x0) + j, int(pc.vw))));
        [[unroll]] for (int k = 0; k < 4; ++k) {
          int t = j - k;
          if (t >= -pc.radius && t <= pc.radius) acc[k] += exp(-float(t * t) * inv2s2) / sum * v;
        }
      }
    } else {
      for (int i = -pc.radius; i <= pc.radius; ++i) {
        float wgt = exp(-float(i * i) * inv2s2) / sum;
        acc += wgt * texel4(Src, (uint(reflect101Any(int(p.y) + i, int(pc.vh))) * pc.vw + x0) / 4u);
      }
    }
    dst4[(p.y * pc.vw + x0) / 4u] = acc;
    return;
  }
  if (p.x >= pc.vw || p.y >= pc.vh) return;
  float sum = 0.0;
  for (int i = -pc.radius; i <= pc.radius; ++i) sum += exp(-float(i * i) * inv2s2);
  float acc = 0.0;
  for (int i = -pc.radius; i <= pc.radius; ++i) {
    float wgt = exp(-float(i * i) * inv2s2) / sum;
    uint idx = HORIZONTAL ? p.y * pc.vw + uint(reflect101Any(int(p.x) + i, int(pc.vw)))
                          : uint(reflect101Any(int(p.y) + i, int(pc.vh))) * pc.vw + p.x;
    acc += wgt * texel1(Src, idx);
  }
  dst[p.y * pc.vw + p.x] = acc;
}

// foveate_downsample: builds pyramid level l+1 from level l by linear 2x downsampling (a 2x2 box
// for even sizes, thesis 3.3.3). All levels share one buffer, level 0 first (thesis Fig. 8a).
// Bindings: 0 pyramid vec4[] (read at srcOffset, written at dstOffset; the ranges do not overlap).
// Push: srcOffset, srcW, srcH, dstOffset, dstW, dstH. Dispatch: ceil(dstW/16) x ceil(dstH/16).
#version 450
#include "image.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) buffer Pyramid { vec4 pyr[]; };
layout(push_constant) uniform Push { uint srcOffset, srcW, srcH, dstOffset, dstW, dstH; } pc;

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= pc.dstW || p.y >= pc.dstH) return;
  uint x0, x1, y0, y1;
  float wx, wy;
  linearTaps(srcCoord(p.x, pc.srcW, pc.dstW), pc.srcW, x0, x1, wx);
  linearTaps(srcCoord(p.y, pc.srcH, pc.dstH), pc.srcH, y0, y1, wy);
  uint s = pc.srcOffset;
  vec4 top = pyr[s + y0 * pc.srcW + x0] * (1.0 - wx) + pyr[s + y0 * pc.srcW + x1] * wx;
  vec4 bottom = pyr[s + y1 * pc.srcW + x0] * (1.0 - wx) + pyr[s + y1 * pc.srcW + x1] * wx;
  pyr[pc.dstOffset + p.y * pc.dstW + p.x] = top * (1.0 - wy) + bottom * wy;
}

// foveate_downsample: builds pyramid level l+1 from level l by linear 2x downsampling (a 2x2 box
// for even sizes, thesis 3.3.3). All levels share one buffer, level 0 first (thesis Fig. 8a).
// Bindings: 0 the pyramid as a texel buffer (RGBA32F; read at srcOffset), 1 the same pyramid
//           vec4[] (written at dstOffset; the ranges do not overlap).
// Push: srcOffset, srcW, srcH, dstOffset, dstW, dstH. Dispatch: ceil(dstW/16) x ceil(dstH/16).
// No early return (uniform loads stay scalar on lavapipe: frame_resize.comp); invocations outside
// the level compute a clamped pixel and store nothing.
#version 450
#include "image.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform samplerBuffer Src;  // texel buffer (RGBA32F; common/texel.glsl)
layout(std430, binding = 1) writeonly buffer Pyramid { vec4 pyr[]; };
vec4 src(uint i) { return texelFetch(Src, int(i)); }
layout(push_constant) uniform Push { uint srcOffset, srcW, srcH, dstOffset, dstW, dstH; } pc;

void main() {
  bool inside = gl_GlobalInvocationID.x < pc.dstW && gl_GlobalInvocationID.y < pc.dstH;
  uvec2 p = min(gl_GlobalInvocationID.xy, uvec2(pc.dstW - 1u, pc.dstH - 1u));
  uint x0, x1, y0, y1;
  float wx, wy;
  linearTaps(srcCoord(p.x, pc.srcW, pc.dstW), pc.srcW, x0, x1, wx);
  linearTaps(srcCoord(p.y, pc.srcH, pc.dstH), pc.srcH, y0, y1, wy);
  uint s = pc.srcOffset;
  vec4 top = src(s + y0 * pc.srcW + x0) * (1.0 - wx) + src(s + y0 * pc.srcW + x1) * wx;
  vec4 bottom = src(s + y1 * pc.srcW + x0) * (1.0 - wx) + src(s + y1 * pc.srcW + x1) * wx;
  vec4 v = top * (1.0 - wy) + bottom * wy;
  if (inside) pyr[pc.dstOffset + p.y * pc.dstW + p.x] = v;
}

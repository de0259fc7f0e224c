// frame_resize: an RGBA8 frame of any size -> the working image (RGBA float in [0,1]) by bilinear
// resampling with cv::resize's pixel-centre mapping. First stage of the vision pipeline.
// Bindings: 0 src uint[] (packed RGBA8, R in the low byte, srcW*srcH), 1 dst vec4[] (dstW*dstH).
// Push: srcW, srcH, dstW, dstH. Dispatch: ceil(dstW/16) x ceil(dstH/16).
#version 450
#include "image.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer Src { uint src[]; };
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
layout(push_constant) uniform Push { uint srcW, srcH, dstW, dstH; } pc;

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= pc.dstW || p.y >= pc.dstH) return;
  uint x0, x1, y0, y1;
  float wx, wy;
  linearTaps(srcCoord(p.x, pc.srcW, pc.dstW), pc.srcW, x0, x1, wx);
  linearTaps(srcCoord(p.y, pc.srcH, pc.dstH), pc.srcH, y0, y1, wy);
  vec4 a = unpackRgba8(src[y0 * pc.srcW + x0]), b = unpackRgba8(src[y0 * pc.srcW + x1]);
  vec4 c = unpackRgba8(src[y1 * pc.srcW + x0]), d = unpackRgba8(src[y1 * pc.srcW + x1]);
  vec4 top = a * (1.0 - wx) + b * wx;
  vec4 bottom = c * (1.0 - wx) + d * wx;
  dst[p.y * pc.dstW + p.x] = top * (1.0 - wy) + bottom * wy;
}

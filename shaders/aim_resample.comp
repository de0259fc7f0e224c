// aim_resample: the saliency map (w x h) resampled to the working image (W x H) for the
// salient-point stage: bilinear with cv::resize's pixel-centre mapping and clamp-to-edge
// (image.glsl). Last AIM step.
// Bindings: 0 map float[] (w*h), 1 out float[] (W*H). Push: w, h, W, H.
// Dispatch: ceil(W/16) x ceil(H/16).
#version 450
#include "image.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer Map { float map[]; };
layout(std430, binding = 1) writeonly buffer Out { float outMap[]; };
layout(push_constant) uniform Push { uint w, h, W, H; } pc;

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= pc.W || p.y >= pc.H) return;
  uint x0, x1, y0, y1;
  float wx, wy;
  linearTaps(srcCoord(p.x, pc.w, pc.W), pc.w, x0, x1, wx);
  linearTaps(srcCoord(p.y, pc.h, pc.H), pc.h, y0, y1, wy);
  float top = map[y0 * pc.w + x0] * (1.0 - wx) + map[y0 * pc.w + x1] * wx;
  float bottom = map[y1 * pc.w + x0] * (1.0 - wx) + map[y1 * pc.w + x1] * wx;
  outMap[p.y * pc.W + p.x] = top * (1.0 - wy) + bottom * wy;
}

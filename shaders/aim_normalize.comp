// aim_normalize: the saliency map at the AIM resolution: the (smoothed) information map scaled to
// [0,1] by its min/max and placed at offset (p/2, p/2), the border padded with the minimum (0),
// as AIM.m pads the valid region back to the image size.
// Bindings: 0 src (texel buffer, R32F: vw*vh), 1 minKey, 2 maxKey: uniform buffers of one uint key
// each, 3 map float[] (w*h).
// Push: w, h, vw, vh, border (= p/2). Dispatch: ceil(w/16) x ceil(h/16).
#version 450
#include "aim.glsl"
#include "texel.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform samplerBuffer Src;  // texel buffer (R32F)
layout(std140, binding = 1) uniform MinKey { uint minKey; };
layout(std140, binding = 2) uniform MaxKey { uint maxKey; };
layout(std430, binding = 3) writeonly buffer Map { float map[]; };
layout(push_constant) uniform Push { uint w, h, vw, vh, border; } pc;

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= pc.w || p.y >= pc.h) return;
  float v = 0.0;
  if (p.x >= pc.border && p.y >= pc.border && p.x - pc.border < pc.vw && p.y - pc.border < pc.vh) {
    float lo = keyFloat(minKey), hi = keyFloat(maxKey);
    float s = texel1(Src, (p.y - pc.border) * pc.vw + (p.x - pc.border));
    v = hi > lo ? (s - lo) / (hi - lo) : 0.0;
  }
  map[p.y * pc.w + p.x] = v;
}

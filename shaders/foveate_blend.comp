// foveate_blend: the foveated image. Per pixel lod = max(0, log2(dist(gaze, p) / r)) (thesis
// Listing 2), clamped to the last level; blends the two nearest pyramid levels, each sampled
// bilinearly at the pixel's position (level l is W>>l x H>>l, at least 1).
// Bindings: 0 pyramid vec4[] (levels back to back from offset 0), 1 dst vec4[] (W*H).
// Push: W, H, levels, gazeX, gazeY (working-image px), invRadius (1/px). Dispatch: ceil(W/16) x ceil(H/16).
#version 450
#include "image.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer Pyramid { vec4 pyr[]; };
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
layout(push_constant) uniform Push { uint W, H, levels; float gazeX, gazeY, invRadius; } pc;

vec4 sampleLevel(uint level, uvec2 p) {
  uint offset = 0u;
  for (uint l = 0u; l < level; ++l) offset += max(1u, pc.W >> l) * max(1u, pc.H >> l);
  uint w = max(1u, pc.W >> level), h = max(1u, pc.H >> level);
  uint x0, x1, y0, y1;
  float wx, wy;
  linearTaps(srcCoord(p.x, w, pc.W), w, x0, x1, wx);
  linearTaps(srcCoord(p.y, h, pc.H), h, y0, y1, wy);
  vec4 top = pyr[offset + y0 * w + x0] * (1.0 - wx) + pyr[offset + y0 * w + x1] * wx;
  vec4 bottom = pyr[offset + y1 * w + x0] * (1.0 - wx) + pyr[offset + y1 * w + x1] * wx;
  return top * (1.0 - wy) + bottom * wy;
}

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= pc.W || p.y >= pc.H) return;
  float dist = distance(vec2(p), vec2(pc.gazeX, pc.gazeY));
  float maxLod = float(pc.levels - 1u);
  float lod = dist > 0.0 ? clamp(log2(dist * pc.invRadius), 0.0, maxLod) : 0.0;
  uint l1 = uint(floor(lod));
  uint l2 = min(l1 + 1u, pc.levels - 1u);
  float m = lod - float(l1);
  vec4 pix = sampleLevel(l1, p);
  if (m > 0.0) pix = pix * (1.0 - m) + sampleLevel(l2, p) * m;
  dst[p.y * pc.W + p.x] = pix;
}

// aim_resample: the saliency map (w x h) resampled to the working image (W x H) for the
// salient-point stage: bilinear with cv::resize's pixel-centre mapping and clamp-to-edge
// (image.glsl). Last AIM step.
// Bindings: 0 map (texel buffer, R32F: w*h), 1 out float[] (W*H). Push: w, h, W, H.
// Specialization: 0 ROW4 (W a multiple of 4 and w <= W): each invocation computes 4 adjacent
// outputs of a row, whose taps lie in 5 source columns (the map is not wider than the output):
// 10 loads and one vec4 store instead of 16 loads and 4 stores (on lavapipe every buffer access
// is a loop over the lanes).
// Dispatch: ceil(W/16) x ceil(H/16), or ceil(W/64) x ceil(H/16) with ROW4.
#version 450
#extension GL_EXT_control_flow_attributes : require
#include "image.glsl"
#include "texel.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(constant_id = 0) const bool ROW4 = false;
layout(binding = 0) uniform samplerBuffer Map;  // texel buffer (R32F)
layout(std430, binding = 1) writeonly buffer Out { float outMap[]; };
layout(std430, binding = 1) writeonly buffer Out4 { vec4 outMap4[]; };  // the same buffer
layout(push_constant) uniform Push { uint w, h, W, H; } pc;

// v[j] for j in 0..4 without indexing a local array by a per-lane value.
float pick5(float v[5], uint j) {
  return j == 0u ? v[0] : j == 1u ? v[1] : j == 2u ? v[2] : j == 3u ? v[3] : v[4];
}

void main() {
  // No early return (on lavapipe a push constant read after a divergent return is a gather of the
  // lanes; frame_resize.comp): invocations outside the map compute a clamped pixel, store nothing.
  uvec2 g0 = gl_GlobalInvocationID.xy;
  if (ROW4) {
    bool inside = g0.x * 4u < pc.W && g0.y < pc.H;
    uvec2 p = min(g0, uvec2(pc.W / 4u - 1u, pc.H - 1u));
    uint x0 = p.x * 4u;
    uint y0, y1;
    float wy;
    linearTaps(srcCoord(p.y, pc.h, pc.H), pc.h, y0, y1, wy);
    uint a[4], b[4];
    float wx[4];
    [[unroll]] for (uint i = 0u; i < 4u; ++i) linearTaps(srcCoord(x0 + i, pc.w, pc.W), pc.w, a[i], b[i], wx[i]);
    float top[5], bot[5];
    [[unroll]] for (uint k = 0u; k < 5u; ++k) {
      uint c = min(a[0] + k, pc.w - 1u);
      top[k] = texel1(Map, y0 * pc.w + c);
      bot[k] = texel1(Map, y1 * pc.w + c);
    }
    vec4 o;
    [[unroll]] for (uint i = 0u; i < 4u; ++i) {
      float t = pick5(top, a[i] - a[0]) * (1.0 - wx[i]) + pick5(top, b[i] - a[0]) * wx[i];
      float bt = pick5(bot, a[i] - a[0]) * (1.0 - wx[i]) + pick5(bot, b[i] - a[0]) * wx[i];
      o[i] = t * (1.0 - wy) + bt * wy;
    }
    if (inside) outMap4[(p.y * pc.W + x0) / 4u] = o;
    return;
  }
  bool inside = g0.x < pc.W && g0.y < pc.H;
  uvec2 p = min(g0, uvec2(pc.W - 1u, pc.H - 1u));
  uint x0, x1, y0, y1;
  float wx, wy;
  linearTaps(srcCoord(p.x, pc.w, pc.W), pc.w, x0, x1, wx);
  linearTaps(srcCoord(p.y, pc.h, pc.H), pc.h, y0, y1, wy);
  float top = texel1(Map, y0 * pc.w + x0) * (1.0 - wx) + texel1(Map, y0 * pc.w + x1) * wx;
  float bottom = texel1(Map, y1 * pc.w + x0) * (1.0 - wx) + texel1(Map, y1 * pc.w + x1) * wx;
  if (inside) outMap[p.y * pc.W + p.x] = top * (1.0 - wy) + bottom * wy;
}

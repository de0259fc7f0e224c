// frame_resize: an RGBA8 frame of any size -> the working image (RGBA float in [0,1]) by bilinear
// resampling with cv::resize's pixel-centre mapping, and its gray 0.299 R + 0.587 G + 0.114 B
// (cv::COLOR_RGBA2GRAY: the CNN's sharp input). First stage of the vision pipeline.
// Bindings: 0 src (texel buffer, R32UI: packed RGBA8, R in the low byte, srcW*srcH), 1 dst vec4[] (dstW*dstH),
//           2 gray float[] (dstW*dstH; ROW4 stores it as vec4s).
// Push: srcW, srcH, dstW, dstH.
// Specialization: 0 ROW4 (dstW a multiple of 4 and srcW <= dstW; the host picks this pipeline per
// frame): each invocation computes 4 adjacent pixels of a row, whose taps lie in 5 source columns:
// 10 fetches instead of 16, one gray store instead of 4 (on lavapipe a store is a loop over the
// lanes, a texel fetch a gather).
// Dispatch: ceil(dstW/16) x ceil(dstH/16), or ceil(dstW/64) x ceil(dstH/16) with ROW4.
#version 450
#extension GL_EXT_control_flow_attributes : require
#include "image.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(constant_id = 0) const bool ROW4 = false;
layout(binding = 0) uniform usamplerBuffer Src;  // texel buffer (R32UI; common/texel.glsl)
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
layout(std430, binding = 2) writeonly buffer Gray { float gray[]; };
layout(std430, binding = 2) writeonly buffer Gray4 { vec4 gray4[]; };  // the same buffer, 4 pixels per element
layout(push_constant) uniform Push { uint srcW, srcH, dstW, dstH; } pc;

// v[j] for j in 0..4 without indexing a local array by a per-lane value.
vec4 pick5(vec4 v[5], uint j) {
  return j == 0u ? v[0] : j == 1u ? v[1] : j == 2u ? v[2] : j == 3u ? v[3] : v[4];
}

void main() {
  // No early return: on lavapipe (Mesa 22.3) a load at a uniform offset (a push constant) is one
  // scalar load only outside control flow, a gather of the lanes after a divergent return. So
  // invocations outside the image compute a clamped pixel and store nothing.
  uvec2 g0 = gl_GlobalInvocationID.xy;
  if (ROW4) {
    bool inside = g0.x * 4u < pc.dstW && g0.y < pc.dstH;
    uvec2 p = min(g0, uvec2(pc.dstW / 4u - 1u, pc.dstH - 1u));
    uint x0 = p.x * 4u;
    uint y0, y1;
    float wy;
    linearTaps(srcCoord(p.y, pc.srcH, pc.dstH), pc.srcH, y0, y1, wy);
    uint a[4], b[4];
    float wx[4];
    [[unroll]] for (uint i = 0u; i < 4u; ++i) linearTaps(srcCoord(x0 + i, pc.srcW, pc.dstW), pc.srcW, a[i], b[i], wx[i]);
    vec4 top[5], bot[5];
    [[unroll]] for (uint k = 0u; k < 5u; ++k) {
      uint c = min(a[0] + k, pc.srcW - 1u);
      top[k] = unpackRgba8(texelFetch(Src, int(y0 * pc.srcW + c)).x);
      bot[k] = unpackRgba8(texelFetch(Src, int(y1 * pc.srcW + c)).x);
    }
    vec4 g;
    [[unroll]] for (uint i = 0u; i < 4u; ++i) {
      vec4 t = pick5(top, a[i] - a[0]) * (1.0 - wx[i]) + pick5(top, b[i] - a[0]) * wx[i];
      vec4 bt = pick5(bot, a[i] - a[0]) * (1.0 - wx[i]) + pick5(bot, b[i] - a[0]) * wx[i];
      vec4 pix = t * (1.0 - wy) + bt * wy;
      if (inside) dst[p.y * pc.dstW + x0 + i] = pix;
      g[i] = grayOf(pix);
    }
    if (inside) gray4[(p.y * pc.dstW + x0) / 4u] = g;
    return;
  }
  bool inside = g0.x < pc.dstW && g0.y < pc.dstH;
  uvec2 p = min(g0, uvec2(pc.dstW - 1u, pc.dstH - 1u));
  uint x0, x1, y0, y1;
  float wx, wy;
  linearTaps(srcCoord(p.x, pc.srcW, pc.dstW), pc.srcW, x0, x1, wx);
  linearTaps(srcCoord(p.y, pc.srcH, pc.dstH), pc.srcH, y0, y1, wy);
  vec4 a = unpackRgba8(texelFetch(Src, int(y0 * pc.srcW + x0)).x), b = unpackRgba8(texelFetch(Src, int(y0 * pc.srcW + x1)).x);
  vec4 c = unpackRgba8(texelFetch(Src, int(y1 * pc.srcW + x0)).x), d = unpackRgba8(texelFetch(Src, int(y1 * pc.srcW + x1)).x);
  vec4 top = a * (1.0 - wx) + b * wx;
  vec4 bottom = c * (1.0 - wx) + d * wx;
  vec4 pix = top * (1.0 - wy) + bottom * wy;
  if (!inside) return;
  dst[p.y * pc.dstW + p.x] = pix;
  gray[p.y * pc.dstW + p.x] = grayOf(pix);
}

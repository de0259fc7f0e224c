// aim_downscale: the foveated working image (W x H, RGBA float) -> the AIM image (w x h) as three
// float planes R, G, B, by area averaging (destination pixel d covers source [d*s, (d+1)*s),
// s = W/w; weight = overlap / s per axis, overlaps exact in integers). Identity when w = W, h = H.
// Bindings: 0 src vec4[] (W*H), 1 planes float[] (3 planes of pitch*h, plane c at c*pitch*h; rows
//           padded to `pitch` floats for the vec4 loads of aim_project_unrolled).
// Push: W, H, w, h, pitch (>= w). Dispatch: ceil(w/16) x ceil(h/16).
#version 450

layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer Src { vec4 src[]; };
layout(std430, binding = 1) writeonly buffer Planes { float planes[]; };
layout(push_constant) uniform Push { uint W, H, w, h, pitch; } pc;

void main() {
  uvec2 d = gl_GlobalInvocationID.xy;
  if (d.x >= pc.w || d.y >= pc.h) return;
  // Exact integer overlaps in units of 1/w (x) and 1/h (y) source px, as ref::areaTaps.
  int ax0 = int(d.x * pc.W), ax1 = int((d.x + 1u) * pc.W);
  int ay0 = int(d.y * pc.H), ay1 = int((d.y + 1u) * pc.H);
  int w = int(pc.w), h = int(pc.h);
  int ix1 = min(int(pc.W), (ax1 + w - 1) / w), iy1 = min(int(pc.H), (ay1 + h - 1) / h);
  vec3 acc = vec3(0.0);
  for (int iy = ay0 / h; iy < iy1; ++iy) {
    int oy = min(ay1, (iy + 1) * h) - max(ay0, iy * h);
    if (oy <= 0) continue;
    float wy = float(oy) / float(pc.H);
    for (int ix = ax0 / w; ix < ix1; ++ix) {
      int ox = min(ax1, (ix + 1) * w) - max(ax0, ix * w);
      if (ox <= 0) continue;
      float wx = float(ox) / float(pc.W);
      acc += (wy * wx) * src[uint(iy) * pc.W + uint(ix)].rgb;
    }
  }
  uint plane = pc.pitch * pc.h, i = d.y * pc.pitch + d.x;
  planes[i] = acc.r;
  planes[plane + i] = acc.g;
  planes[2u * plane + i] = acc.b;
}

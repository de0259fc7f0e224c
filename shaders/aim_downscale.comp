// aim_downscale: the foveated working image (W x H, RGBA float) -> the AIM image (w x h) as three
// float planes R, G, B, by area averaging (destination pixel d covers source [d*s, (d+1)*s),
// s = W/w; weight = overlap / s per axis). Identity when w = W, h = H. First AIM step.
// Bindings: 0 src vec4[] (W*H), 1 planes float[] (3*w*h, plane c at c*w*h).
// Push: W, H, w, h. Dispatch: ceil(w/16) x ceil(h/16).
#version 450

layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer Src { vec4 src[]; };
layout(std430, binding = 1) writeonly buffer Planes { float planes[]; };
layout(push_constant) uniform Push { uint W, H, w, h; } pc;

void main() {
  uvec2 d = gl_GlobalInvocationID.xy;
  if (d.x >= pc.w || d.y >= pc.h) return;
  float sx = float(pc.W) / float(pc.w), sy = float(pc.H) / float(pc.h);
  float x0 = float(d.x) * sx, x1 = float(d.x + 1u) * sx;
  float y0 = float(d.y) * sy, y1 = float(d.y + 1u) * sy;
  int ix0 = int(floor(x0)), ix1 = min(int(pc.W), int(ceil(x1)));
  int iy0 = int(floor(y0)), iy1 = min(int(pc.H), int(ceil(y1)));
  vec3 acc = vec3(0.0);
  for (int iy = iy0; iy < iy1; ++iy) {
    float wy = (min(y1, float(iy + 1)) - max(y0, float(iy))) / sy;
    if (wy <= 0.0) continue;
    for (int ix = ix0; ix < ix1; ++ix) {
      float wx = (min(x1, float(ix + 1)) - max(x0, float(ix))) / sx;
      if (wx <= 0.0) continue;
      acc += (wy * wx) * src[uint(iy) * pc.W + uint(ix)].rgb;
    }
  }
  uint plane = pc.w * pc.h, i = d.y * pc.w + d.x;
  planes[i] = acc.r;
  planes[plane + i] = acc.g;
  planes[2u * plane + i] = acc.b;
}

// edges_gray: luminance of an RGBA image (the foveated one; pyramid level 0 for the CNN), 0.299 R + 0.587 G + 0.114 B (cv::COLOR_RGBA2GRAY).
// Bindings: 0 src vec4[] (n), 1 dst float[] (n). Push: n. Dispatch: ceil(n/256).
#version 450

layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Src { vec4 src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uint n; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n) return;
  vec4 c = src[i];
  dst[i] = c.r * 0.299 + c.g * 0.587 + c.b * 0.114;
}

// edges_gray: luminance of an RGBA image (the foveated one; pyramid level 0 for the CNN), 0.299 R + 0.587 G + 0.114 B (cv::COLOR_RGBA2GRAY).
// Each invocation converts 4 consecutive pixels and stores them as one vec4 (on lavapipe every
// buffer access is a loop over the lanes: 5 accesses for 4 pixels instead of 8).
// Bindings: 0 src vec4[] (n), 1 dst vec4[] (ceil(n/4); past pixel n-1 a copy of it).
// Push: n. Dispatch: ceil(n/1024).
#version 450

layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Src { vec4 src[]; };
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
layout(push_constant) uniform Push { uint n; } pc;

void main() {
  uint q = gl_GlobalInvocationID.x;
  if (q * 4u >= pc.n) return;
  vec4 gray;
  for (uint k = 0u; k < 4u; ++k) {
    vec4 c = src[min(q * 4u + k, pc.n - 1u)];
    gray[k] = c.r * 0.299 + c.g * 0.587 + c.b * 0.114;
  }
  dst[q] = gray;
}

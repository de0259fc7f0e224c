// Shared image helpers for kernels that keep images in storage buffers (row-major, one element per
// pixel). Sampling conventions match OpenCV so the CPU references agree: pixel centres at +0.5,
// bilinear with clamp-to-edge (cv::resize INTER_LINEAR), BORDER_REFLECT_101 for filters.
#ifndef SACCADE_IMAGE_GLSL
#define SACCADE_IMAGE_GLSL

// Source coordinate of destination pixel d when resizing n_src -> n_dst (cv::resize mapping).
float srcCoord(uint d, uint nSrc, uint nDst) {
  return (float(d) + 0.5) * (float(nSrc) / float(nDst)) - 0.5;
}

// Bilinear taps along one axis with clamp-to-edge: indices i0, i1 and weight w of i1.
void linearTaps(float x, uint n, out uint i0, out uint i1, out float w) {
  float f = floor(x);
  w = x - f;
  int i = int(f);
  if (i < 0) { i = 0; w = 0.0; }
  if (i >= int(n) - 1) { i = int(n) - 1; w = 0.0; }
  i0 = uint(i);
  i1 = min(uint(i) + 1u, n - 1u);
}

// BORDER_REFLECT_101 index for filters: -1 -> 1, n -> n-2 (n >= 2).
int reflect101(int i, int n) {
  if (n == 1) return 0;
  if (i < 0) i = -i;
  if (i >= n) i = 2 * n - 2 - i;
  return i;
}

// Luminance, cv::COLOR_RGBA2GRAY's weights in its order (the CPU reference's grayOf).
float grayOf(vec4 c) { return c.r * 0.299 + c.g * 0.587 + c.b * 0.114; }

vec4 unpackRgba8(uint p) {
  return vec4(float(p & 0xffu), float((p >> 8) & 0xffu), float((p >> 16) & 0xffu), float(p >> 24)) * (1.0 / 255.0);
}

#endif

// foveate_blend: the foveated image and its gray. Per pixel lod = max(0, log2(dist(gaze, p) / r))
// (thesis Listing 2), clamped to the last level; blends the two nearest pyramid levels, each sampled
// bilinearly at the pixel's position (level l is W>>l x H>>l, at least 1); gray = 0.299 R + 0.587 G
// + 0.114 B of the result (cv::COLOR_RGBA2GRAY, the Sobel stage's input).
// Bindings: 0 pyramid (texel buffer, RGBA32F: levels back to back from offset 0), 1 dst vec4[] (W*H),
//           2 gray float[] (W*H; BLOCK4 stores it as vec4s), 3 planes float[] (PLANES: AIM's
//           input, 3 planes R, G, B of planePitch * H/4 floats; otherwise unused).
// Push: W, H, levels, gazeX, gazeY (working-image px), invRadius (1/px), planePitch (floats).
// Specialization: 0 BLOCK4 (W a multiple of 4 and r >= 6 px; the host picks this pipeline per
// frame): each invocation computes a 4x4 block. Its pixels lie within 4.25 px of each other, so with
// r > 4.25 their lower levels are L or L+1 (L the block's lowest): the block reads a 4x4 window of
// level L, 4x4 of level L+1 and 3x3 of level L+2 (the taps of 4 columns span at most 4 columns of
// level 0 or 1, 3 of level 2 and up; level 0's fifth is a zero-weight tap), 41 loads for 16 pixels
// instead of 128 (texel fetches: on lavapipe each a gather over the lanes), and interpolates each
// pixel from the windows with the same weights and in the same order as the per-pixel path.
// 1 PLANES (with BLOCK4, when the AIM image is W/4 x H/4: the host decides): each block also writes
// its RGB area mean, the AIM image pixel (bx/4, by/4), summed in aim_downscale.comp's order with its
// weight (1/4 * 1/4, exact), so the planes are those aim_downscale makes from dst: one dispatch
// and W*H vec4 loads less per frame. 2 FOVEA (false only with PLANES): dst is not written (nothing
// reads it then but the debug taps; on lavapipe each store is a loop over the lanes).
// Dispatch: ceil(W/16) x ceil(H/16), or ceil(W/64) x ceil(H/64) with BLOCK4.
#version 450
#extension GL_EXT_control_flow_attributes : require
#include "image.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(constant_id = 0) const bool BLOCK4 = false;
layout(constant_id = 1) const bool PLANES = false;
layout(constant_id = 2) const bool FOVEA = true;
layout(binding = 0) uniform samplerBuffer Pyramid;  // texel buffer (RGBA32F; common/texel.glsl)
vec4 pyr(uint i) { return texelFetch(Pyramid, int(i)); }
layout(std430, binding = 1) writeonly buffer Dst { vec4 dst[]; };
layout(std430, binding = 2) writeonly buffer Gray { float gray[]; };
layout(std430, binding = 2) writeonly buffer Gray4 { vec4 gray4[]; };  // the same buffer, 4 pixels per element
layout(std430, binding = 3) writeonly buffer Planes { float planes[]; };
layout(push_constant) uniform Push { uint W, H, levels; float gazeX, gazeY, invRadius; uint planePitch; } pc;

const uint kMaxLevels = 8u;  // fovea.levels' upper bound
// Offset of a per-lane level: a sum over every level without a loop of per-lane length (on lavapipe
// a push constant read inside divergent control flow is a gather of the lanes).
uint levelOffset(uint level) {
  uint offset = 0u;
  [[unroll]] for (uint l = 0u; l + 1u < kMaxLevels; ++l) offset += l < level ? max(1u, pc.W >> l) * max(1u, pc.H >> l) : 0u;
  return offset;
}

float pixelLod(uvec2 p) {
  float dist = distance(vec2(p), vec2(pc.gazeX, pc.gazeY));
  return dist > 0.0 ? clamp(log2(dist * pc.invRadius), 0.0, float(pc.levels - 1u)) : 0.0;
}

vec4 sampleLevel(uint level, uvec2 p) {
  uint offset = levelOffset(level);
  uint w = max(1u, pc.W >> level), h = max(1u, pc.H >> level);
  uint x0, x1, y0, y1;
  float wx, wy;
  linearTaps(srcCoord(p.x, w, pc.W), w, x0, x1, wx);
  linearTaps(srcCoord(p.y, h, pc.H), h, y0, y1, wy);
  vec4 top = pyr(offset + y0 * w + x0) * (1.0 - wx) + pyr(offset + y0 * w + x1) * wx;
  vec4 bottom = pyr(offset + y1 * w + x0) * (1.0 - wx) + pyr(offset + y1 * w + x1) * wx;
  return top * (1.0 - wy) + bottom * wy;
}

// v[min(j, n-1)] for a per-lane j without indexing a local array by it (n <= 4).
vec4 pick(vec4 v[4], uint j, uint n) {
  j = min(j, n - 1u);
  return j == 0u ? v[0] : j == 1u ? v[1] : j == 2u ? v[2] : v[3];
}

// BLOCK4: level `level` sampled bilinearly at the 16 pixels of the block at (bx, by), from an n x n
// window of the level (n = 4 or 3, a constant after inlining). s[j * 4 + i] is pixel (bx+i, by+j).
void sampleBlock(uint level, uint bx, uint by, uint n, out vec4 s[16]) {
  uint offset = levelOffset(level);
  uint w = max(1u, pc.W >> level), h = max(1u, pc.H >> level);
  uint ax[4], bxs[4], ay[4], bys[4];
  float wx[4], wy[4];
  [[unroll]] for (uint i = 0u; i < 4u; ++i) {
    linearTaps(srcCoord(bx + i, w, pc.W), w, ax[i], bxs[i], wx[i]);
    linearTaps(srcCoord(by + i, h, pc.H), h, ay[i], bys[i], wy[i]);
  }
  // Rows of the window interpolated horizontally at the block's 4 columns.
  vec4 rows[4][4];  // rows[r][i]
  [[unroll]] for (uint r = 0u; r < 4u; ++r) {
    if (r < n) {
      uint row = offset + min(ay[0] + r, h - 1u) * w;
      vec4 win[4];
      [[unroll]] for (uint c = 0u; c < 4u; ++c) win[c] = c < n ? pyr(row + min(ax[0] + c, w - 1u)) : vec4(0.0);
      [[unroll]] for (uint i = 0u; i < 4u; ++i)
        rows[r][i] = pick(win, ax[i] - ax[0], n) * (1.0 - wx[i]) + pick(win, bxs[i] - ax[0], n) * wx[i];
    } else {
      [[unroll]] for (uint i = 0u; i < 4u; ++i) rows[r][i] = vec4(0.0);
    }
  }
  [[unroll]] for (uint i = 0u; i < 4u; ++i) {
    vec4 col[4] = vec4[4](rows[0][i], rows[1][i], rows[2][i], rows[3][i]);
    [[unroll]] for (uint j = 0u; j < 4u; ++j)
      s[j * 4u + i] = pick(col, ay[j] - ay[0], n) * (1.0 - wy[j]) + pick(col, bys[j] - ay[0], n) * wy[j];
  }
}

void main() {
  // No early return (uniform loads stay scalar on lavapipe: frame_resize.comp): invocations outside
  // the image compute a clamped pixel or block and store nothing.
  uvec2 g0 = gl_GlobalInvocationID.xy;
  if (BLOCK4) {
    bool inside = g0.x * 4u < pc.W && g0.y * 4u < pc.H;
    uvec2 p = min(g0, uvec2(pc.W / 4u - 1u, (pc.H - 1u) / 4u));
    uint bx = p.x * 4u, by = p.y * 4u;
    float lod[16];
    uint low = pc.levels - 1u;
    [[unroll]] for (uint k = 0u; k < 16u; ++k) {
      lod[k] = pixelLod(uvec2(bx + (k & 3u), by + (k >> 2u)));
      low = min(low, uint(floor(lod[k])));
    }
    uint last = pc.levels - 1u;
    vec4 out_[16], s[16];
    sampleBlock(low, bx, by, 4u, out_);
    sampleBlock(min(low + 1u, last), bx, by, 4u, s);
    [[unroll]] for (uint k = 0u; k < 16u; ++k) {
      float m = lod[k] - floor(lod[k]);
      bool lower = uint(floor(lod[k])) == low;
      out_[k] = lower ? (m > 0.0 ? out_[k] * (1.0 - m) + s[k] * m : out_[k]) : s[k];
    }
    sampleBlock(min(low + 2u, last), bx, by, 3u, s);
    [[unroll]] for (uint k = 0u; k < 16u; ++k) {
      float m = lod[k] - floor(lod[k]);
      out_[k] = uint(floor(lod[k])) != low && m > 0.0 ? out_[k] * (1.0 - m) + s[k] * m : out_[k];
    }
    [[unroll]] for (uint j = 0u; j < 4u; ++j) {
      vec4 g;
      [[unroll]] for (uint i = 0u; i < 4u; ++i) {
        g[i] = grayOf(out_[j * 4u + i]);
        if (FOVEA && inside && by + j < pc.H) dst[(by + j) * pc.W + bx + i] = out_[j * 4u + i];
      }
      if (inside && by + j < pc.H) gray4[((by + j) * pc.W + bx) / 4u] = g;
    }
    if (PLANES) {
      vec3 acc = vec3(0.0);
      [[unroll]] for (uint k = 0u; k < 16u; ++k) acc += (0.25 * 0.25) * out_[k].rgb;
      uint plane = pc.planePitch * (pc.H / 4u), i = (by / 4u) * pc.planePitch + bx / 4u;
      if (inside) {
        planes[i] = acc.r;
        planes[plane + i] = acc.g;
        planes[2u * plane + i] = acc.b;
      }
    }
    return;
  }
  bool inside = g0.x < pc.W && g0.y < pc.H;
  uvec2 p = min(g0, uvec2(pc.W - 1u, pc.H - 1u));
  float lod = pixelLod(p);
  uint l1 = uint(floor(lod));
  uint l2 = min(l1 + 1u, pc.levels - 1u);
  float m = lod - float(l1);
  vec4 pix = sampleLevel(l1, p);
  if (m > 0.0) pix = pix * (1.0 - m) + sampleLevel(l2, p) * m;
  if (!inside) return;
  dst[p.y * pc.W + p.x] = pix;
  gray[p.y * pc.W + p.x] = grayOf(pix);
}

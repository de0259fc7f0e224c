// cnn_classify: per sample, pools the dense conv2 maps into the 100 features (2x2 mean; taps 2 apart
// in the dense maps) and runs the fully connected sigmoid layer: scores and argmax class.
// Border rule: the centre is clamped into the image; the patch's top-left in the padded maps is then
// the centre itself (see cnn_conv1).
// Bindings: 0 T (texel buffer, R32F: M2 planes of SH rows of TP floats, each row split by column
//           parity into halves of TP/2, cnn_conv2.comp), 1 samples uvec2[N], 2 weights: uniform buffer (common/cnn.glsl), 3 scores float[N*CLS],
//           4 classes uint[N] (first maximum wins).
// Push: W, H, TP, SH, N. Specialization: 0 local X (64), 1 M1 (5), 2 K1 (5), 3 M2 (4), 4 K2 (4),
//       5 CLS (4), 6 P2 final map side (5), 7 weight vec4s (common/cnn.glsl).
// Dispatch: ceil(N/64).
#version 450
#extension GL_EXT_control_flow_attributes : require
#define CNN_WEIGHTS_BINDING 2
#include "cnn.glsl"
#include "texel.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint M1 = 5;
layout(constant_id = 2) const uint K1 = 5;
layout(constant_id = 3) const uint M2 = 4;
layout(constant_id = 4) const uint K2 = 4;
layout(constant_id = 5) const uint CLS = 4;
layout(constant_id = 6) const uint P2 = 5;

const uint NF = M2 * P2 * P2;
const uint OWF = M1 * K1 * K1 + M1 + M2 * M1 * K2 * K2 + M2;
const uint OBF = OWF + CLS * NF;

layout(binding = 0) uniform samplerBuffer T;  // texel buffer (R32F; common/texel.glsl)
layout(std430, binding = 1) readonly buffer Samples { uvec2 samples[]; };
layout(std430, binding = 3) writeonly buffer Scores { float scores[]; };
layout(std430, binding = 4) writeonly buffer Classes { uint classes[]; };
layout(push_constant) uniform Push { uint W, H, TP, SH, N; } pc;

void main() {
  // No early return (uniform loads stay scalar on lavapipe: cnn_conv1.comp); invocations past N
  // classify the last sample and store nothing.
  uint s = gl_GlobalInvocationID.x;
  uvec2 c = min(samples[min(s, pc.N - 1u)], uvec2(pc.W - 1u, pc.H - 1u));
  uint plane = pc.TP * pc.SH;
  uint half0 = (c.x % 2u) * (pc.TP / 2u) + c.x / 2u;  // T(y, c.x + 2 k) at y * TP + half0 + k
  float z[CLS];
  [[unroll]] for (uint j = 0u; j < CLS; ++j) z[j] = 0.0;
  // Feature order f = n*25 + col*5 + row (DeepLearnToolbox), accumulated in that order.
  [[unroll]] for (uint n = 0u; n < M2; ++n)
    [[unroll]] for (uint col = 0u; col < P2; ++col)
      [[unroll]] for (uint row = 0u; row < P2; ++row) {
        uint i = n * plane + (c.y + 4u * row) * pc.TP + half0 + 2u * col;
        float f = 0.25 * (texel1(T, i) + texel1(T, i + 1u) + texel1(T, i + 2u * pc.TP) + texel1(T, i + 2u * pc.TP + 1u));
        uint fi = (n * P2 + col) * P2 + row;
        [[unroll]] for (uint j = 0u; j < CLS; ++j) z[j] += cnnWeight(OWF + j * NF + fi) * f;
      }
  uint best = 0u;
  float bestScore = -1.0, o[CLS];
  [[unroll]] for (uint j = 0u; j < CLS; ++j) {
    o[j] = 1.0 / (1.0 + exp(-(z[j] + cnnWeight(OBF + j))));
    if (o[j] > bestScore) { bestScore = o[j]; best = j; }
  }
  if (s >= pc.N) return;
  [[unroll]] for (uint j = 0u; j < CLS; ++j) scores[s * CLS + j] = o[j];
  classes[s] = best;
}

// cnn_forward: the whole thesis network for one 30x30 patch per workgroup (DeepLearnToolbox
// semantics: valid correlation with pre-flipped kernels, sigmoid, 2x2 mean pooling without bias or
// nonlinearity, fully connected sigmoid outputs). Weights and activations live in shared memory.
// Bindings: 0 patches float[N*P*P], 1 weights float[NPARAM] (CnnWeights.h flat layout; 858 for 5/4 maps), 2 scores
//           float[N*CLS] (sigmoid outputs), 3 classes uint[N] (argmax, first maximum wins).
// Push: N. Specialization: 0 local size X (64), 1 P (30), 2 M1 conv1 maps (5), 3 K1 (5),
//       4 M2 conv2 maps (4), 5 K2 (4), 6 CLS classes (4). Pooling is fixed at 2.
// Dispatch: N x 1 x 1 (one workgroup per patch; N <= maxComputeWorkGroupCount[0]).
#version 450

layout(local_size_x_id = 0) in;
layout(constant_id = 0) const uint LOCAL = 64;
layout(constant_id = 1) const uint P = 30;
layout(constant_id = 2) const uint M1 = 5;
layout(constant_id = 3) const uint K1 = 5;
layout(constant_id = 4) const uint M2 = 4;
layout(constant_id = 5) const uint K2 = 4;
layout(constant_id = 6) const uint CLS = 4;

const uint C1 = P - K1 + 1u;         // 26
const uint P1 = C1 / 2u;             // 13
const uint C2 = P1 - K2 + 1u;        // 10
const uint P2 = C2 / 2u;             // 5
const uint NF = M2 * P2 * P2;        // 100 features
const uint OW1 = 0u;
const uint OB1 = OW1 + M1 * K1 * K1;
const uint OW2 = OB1 + M1;
const uint OB2 = OW2 + M2 * M1 * K2 * K2;
const uint OWF = OB2 + M2;
const uint OBF = OWF + CLS * NF;
const uint NPARAM = OBF + CLS;       // 858

layout(std430, binding = 0) readonly buffer Patches { float patches[]; };
layout(std430, binding = 1) readonly buffer Weights { float weights[]; };
layout(std430, binding = 2) writeonly buffer Scores { float scores[]; };
layout(std430, binding = 3) writeonly buffer Classes { uint classes[]; };
layout(push_constant) uniform Push { uint N; } pc;

shared float sx[P * P];
shared float sw[NPARAM];
shared float sp1[M1 * P1 * P1];
shared float sfv[NF];
shared float so[CLS];

float sigm(float z) { return 1.0 / (1.0 + exp(-z)); }

void main() {
  uint s = gl_WorkGroupID.x;
  if (s >= pc.N) return;  // uniform over the workgroup
  uint lid = gl_LocalInvocationID.x;
  for (uint i = lid; i < P * P; i += LOCAL) sx[i] = patches[s * P * P + i];
  for (uint i = lid; i < NPARAM; i += LOCAL) sw[i] = weights[i];
  barrier();

  // conv1 + sigmoid + pool1: one pooled value per iteration (4 conv outputs).
  for (uint i = lid; i < M1 * P1 * P1; i += LOCAL) {
    uint m = i / (P1 * P1), r = (i / P1) % P1, c = i % P1;
    float acc = 0.0;
    for (uint d = 0u; d < 4u; ++d) {
      uint y = 2u * r + d / 2u, x = 2u * c + d % 2u;
      float z = 0.0;
      for (uint u = 0u; u < K1; ++u)
        for (uint v = 0u; v < K1; ++v) z += sx[(y + u) * P + x + v] * sw[OW1 + (m * K1 + u) * K1 + v];
      acc += sigm(z + sw[OB1 + m]);
    }
    sp1[i] = 0.25 * acc;
  }
  barrier();

  // conv2 (all input maps) + sigmoid + pool2 into the feature vector (map-major, column-major).
  for (uint i = lid; i < NF; i += LOCAL) {
    uint n = i / (P2 * P2), r = (i / P2) % P2, c = i % P2;
    float acc = 0.0;
    for (uint d = 0u; d < 4u; ++d) {
      uint y = 2u * r + d / 2u, x = 2u * c + d % 2u;
      float z = 0.0;
      for (uint m = 0u; m < M1; ++m)
        for (uint u = 0u; u < K2; ++u)
          for (uint v = 0u; v < K2; ++v)
            z += sp1[(m * P1 + y + u) * P1 + x + v] * sw[OW2 + ((n * M1 + m) * K2 + u) * K2 + v];
      acc += sigm(z + sw[OB2 + n]);
    }
    sfv[n * P2 * P2 + c * P2 + r] = 0.25 * acc;
  }
  barrier();

  if (lid < CLS) {
    float z = 0.0;
    for (uint f = 0u; f < NF; ++f) z += sw[OWF + lid * NF + f] * sfv[f];
    float o = sigm(z + sw[OBF + lid]);
    so[lid] = o;
    scores[s * CLS + lid] = o;
  }
  barrier();
  if (lid == 0u) {
    uint best = 0u;
    for (uint j = 1u; j < CLS; ++j)
      if (so[j] > so[best]) best = j;
    classes[s] = best;
  }
}

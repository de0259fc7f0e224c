// Shared declarations of the dense cnn_*.comp kernels: the weights as a uniform buffer (std140:
// vec4 elements, the CnnWeights.h flat layout packed 4 per vec4). On lavapipe a uniform-buffer load
// at a constant offset (loops over the fixed shapes fully unrolled) is one scalar load and a
// broadcast outside control flow (no early return before it: after one, and in a loop or a
// per-lane `if`, it is a gather of the lanes), where a storage-buffer load is a loop over the 8
// lanes; on GPUs it is constant memory.
// The including kernel defines CNN_WEIGHTS_BINDING first. The array length is specialization
// constant 7 (ceil(parameter count / 4); 215 for the thesis net's 858), set by CnnStage.
#ifndef SACCADE_CNN_GLSL
#define SACCADE_CNN_GLSL

layout(constant_id = 7) const uint kCnnWeightVec4s = 215u;  // ceil(CnnLayout::count() / 4)
layout(std140, binding = CNN_WEIGHTS_BINDING) uniform Weights { vec4 weightVecs[kCnnWeightVec4s]; };
float cnnWeight(uint i) { return weightVecs[i >> 2u][i & 3u]; }

#endif

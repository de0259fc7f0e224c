// Shared declarations of the dense cnn_*.comp kernels: the weights as a uniform buffer (std140:
// vec4 elements, the CnnWeights.h flat layout packed 4 per vec4). On lavapipe a uniform-buffer load
// at a constant offset (loops over the fixed shapes fully unrolled) is one scalar load and a
// broadcast, where a storage-buffer load is a loop over the 8 lanes; on GPUs it is constant memory.
// The including kernel defines CNN_WEIGHTS_BINDING first.
#ifndef SACCADE_CNN_GLSL
#define SACCADE_CNN_GLSL

const uint kCnnWeightVec4s = 215u;  // ceil(858 / 4): CnnLayout::kCount floats, 4 per vec4
layout(std140, binding = CNN_WEIGHTS_BINDING) uniform Weights { vec4 weightVecs[kCnnWeightVec4s]; };
float cnnWeight(uint i) { return weightVecs[i >> 2u][i & 3u]; }

#endif

// CPU reference of the CNN recognition stage (CnnStage.h): patch extraction with the border rule,
// the per-patch forward pass (the oracle the GPU kernels are tested against), and a fast dense
// classifier the cpu backend uses for whole sample lists. Gray images are CV_32FC1 in [0,1].
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/CnnWeights.h"

namespace saccade::vision::ref {

// The 30x30 patch centred on `s` (CnnSample's border rule), row-major, into out[900].
void extractPatch(const float* gray, int width, int height, CnnSample s, float* out);
void extractPatch(const cv::Mat& gray, CnnSample s, float* out);

// Sigmoid scores of one patch (900 floats, row-major).
std::array<float, kCnnClasses> cnnForward(const CnnWeights& w, const float* patch);
// n patches back to back (n*900 floats) -> n*4 scores.
void cnnForwardBatch(const CnnWeights& w, std::span<const float> patches, std::span<float> scores);
uint32_t argmaxClass(const float* scores4);

struct CnnClassification {
  std::vector<float> scores;     // N*4 sigmoid scores
  std::vector<uint32_t> classes; // N argmax classes (CnnClass)
};
// Classifies every sample of `gray` (CV_32FC1). Equivalent to extractPatch + cnnForward per sample
// (within float rounding) but shares conv1/pool1 and conv2/pool2 between overlapping patches by
// computing them densely, only on the rows and column runs some sample's patch covers; rows split
// over cv::parallel_for_, AVX2 row loops where the CPU has them. Per-thread scratch is reused.
CnnClassification classifyPoints(const CnnWeights& w, const cv::Mat& gray, std::span<const CnnSample> samples);

}  // namespace saccade::vision::ref

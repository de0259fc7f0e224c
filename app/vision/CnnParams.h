// Parameters of the CNN recognition stage (declared from declareVisionParams) and the settings
// struct the stage is built from.
#pragma once

#include <cstdint>

#include "core/Params.h"

namespace saccade::vision {

core::Status declareCnnParams(core::ParamRegistry& registry);

struct CnnSettings {
  uint32_t maxSamples = 5000;    // thesis: 100 salient peaks x 50 samples
  uint32_t mode = 0;             // CnnMode: 0 dense, 1 per_patch
  uint32_t workgroupSize = 64;   // cnn_forward local size
  bool sharpInput = true;        // classify patches of the unfoveated gray image (cnn.input = sharp) or of the foveated one
  static CnnSettings from(const core::ParamRegistry& registry);
};

}  // namespace saccade::vision

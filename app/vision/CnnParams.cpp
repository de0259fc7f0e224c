// Implementation of the CNN parameter declarations (CnnParams.h).
#include "vision/CnnParams.h"

namespace saccade::vision {

using core::ParamApply;

core::Status declareCnnParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareInt("cnn.max_samples", 5000, 1, 65535, "", "Most sample points (patches) classified per frame; sizes the CNN buffers.", ParamApply::Rebuild));
  SACCADE_TRY(r.declareInt("cnn.workgroup_size", 64, 1, 256, "", "Local size of the cnn_forward kernel (one workgroup per patch).", ParamApply::Rebuild));
  return {};
}

CnnSettings CnnSettings::from(const core::ParamRegistry& r) {
  CnnSettings s;
  s.maxSamples = static_cast<uint32_t>(r.integer("cnn.max_samples"));
  s.workgroupSize = static_cast<uint32_t>(r.integer("cnn.workgroup_size"));
  return s;
}

}  // namespace saccade::vision

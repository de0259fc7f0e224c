// Implementation of the CNN parameter declarations (CnnParams.h).
#include "vision/CnnParams.h"

namespace saccade::vision {

using core::ParamApply;

core::Status declareCnnParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareInt("cnn.max_samples", 5000, 1, 65535, "", "Most sample points (patches) classified per frame; sizes the CNN buffers.", ParamApply::Rebuild));
  SACCADE_TRY(r.declareChoice("cnn.mode", {"dense", "per_patch"}, "dense", "dense: conv layers once over the image tiles the samples read, then per sample (fast on lavapipe); per_patch: the whole network per patch, one workgroup each.", ParamApply::Rebuild));
  SACCADE_TRY(r.declareInt("cnn.workgroup_size", 64, 1, 256, "", "Local size of the cnn_forward kernel (per_patch mode; one workgroup per patch).", ParamApply::Rebuild));
  SACCADE_TRY(r.declareChoice("cnn.input", {"sharp", "fovea"}, "sharp", "Image the CNN's patches are cut from: sharp = gray of the unfoveated working image (what the shipped weights were trained on; the thesis trained on screenshot patches), fovea = gray of the foveated image (the one the edges and saliency see)."));
  return {};
}

CnnSettings CnnSettings::from(const core::ParamRegistry& r) {
  CnnSettings s;
  s.maxSamples = static_cast<uint32_t>(r.integer("cnn.max_samples"));
  s.mode = r.choice("cnn.mode") == "per_patch" ? 1u : 0u;
  s.workgroupSize = static_cast<uint32_t>(r.integer("cnn.workgroup_size"));
  s.sharpInput = r.choice("cnn.input") == "sharp";
  return s;
}

}  // namespace saccade::vision

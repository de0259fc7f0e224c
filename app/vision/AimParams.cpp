// Implementation of the AIM parameter declarations and geometry (AimParams.h).
#include "vision/AimParams.h"

#include <algorithm>
#include <cmath>

namespace saccade::vision {

using core::ParamApply;

core::Status declareAimParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareFloat("aim.scale", 0.25, 0.1, 1.0, "",
                             "AIM runs on the working image resized by this factor (area average); the map is resampled back.",
                             ParamApply::Rebuild));
  SACCADE_TRY(r.declareChoice("aim.scaling", {"global", "per_feature"}, "global",
                              "Min/max scaling of the feature maps: one range over all features (thesis, SMILER) or one per feature (AIM.m)."));
  SACCADE_TRY(r.declareBool("aim.blur", true, "Gaussian blur of the self-information map before normalization."));
  SACCADE_TRY(r.declareFloat("aim.blur_sigma", 3.0, 0.5, 64.0, "px",
                             "Blur sigma in working px (AIM px = sigma * aim.scale); kernel 2*ceil(2 sigma)+1 taps. 3 (not 8): "
                             "a wider blur merges small crates into their neighbours' maxima (assets/rooftop/cnn.md, 2026-12-15 06:00)."));
  return {};
}

AimSettings AimSettings::from(const core::ParamRegistry& r) {
  AimSettings s;
  s.scale = r.real("aim.scale");
  s.scaling = r.choice("aim.scaling") == "per_feature" ? AimScaling::PerFeature : AimScaling::Global;
  s.blur = r.flag("aim.blur");
  s.blurSigmaPx = r.real("aim.blur_sigma");
  return s;
}

AimGeometry aimGeometry(int W, int H, float scale, int patch) {
  AimGeometry g;
  g.W = W;
  g.H = H;
  g.w = std::max(1, static_cast<int>(std::lround(static_cast<double>(W) * static_cast<double>(scale))));
  g.h = std::max(1, static_cast<int>(std::lround(static_cast<double>(H) * static_cast<double>(scale))));
  g.p = patch;
  g.vw = g.w - patch + 1;
  g.vh = g.h - patch + 1;
  return g;
}

int aimBlurRadius(float sigmaAimPx) {
  return std::max(1, static_cast<int>(std::ceil(2.0f * sigmaAimPx)));
}

}  // namespace saccade::vision

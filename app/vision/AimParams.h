// Parameters of the AIM saliency stage (Aim.h, ref/AimRef.h) and the geometry both backends derive
// from them: working image (W x H) -> AIM image (w x h, `aim.scale`) -> valid region of the p x p
// correlation (vw x vh) -> saliency map padded back to w x h and resampled to W x H.
#pragma once

#include "core/Params.h"

namespace saccade::vision {

// Declares every aim.* parameter in `registry` (idempotent); called from declareVisionParams.
core::Status declareAimParams(core::ParamRegistry& registry);

inline constexpr int kAimBins = 256;         // histogram bins per feature (thesis); bin = round(v*(n-1))
inline constexpr int kAimMaxFeatures = 64;   // K limit of the basis file and the kernels
inline constexpr int kAimMaxPatch = 31;      // p limit (odd)

enum class AimScaling { Global, PerFeature };

struct AimSettings {
  float scale = 0.25f;                  // AIM image = working image * scale (rebuild)
  AimScaling scaling = AimScaling::Global;  // min/max over all features, or per feature (live)
  bool blur = true;                     // Gaussian blur of the self-information map (live)
  float blurSigmaPx = 3.0f;             // blur sigma in working px; AIM px = sigma * scale (live)
  static AimSettings from(const core::ParamRegistry& registry);
};

struct AimGeometry {
  int W = 0, H = 0;    // working image (input), px
  int w = 0, h = 0;    // AIM image: max(1, round(W*scale)) x max(1, round(H*scale))
  int p = 0;           // patch side (odd)
  int vw = 0, vh = 0;  // valid region: w-p+1 x h-p+1; valid pixel (x,y) is centred at (x+p/2, y+p/2)
  bool ok() const { return vw >= 1 && vh >= 1; }
  int validCount() const { return vw * vh; }
};
AimGeometry aimGeometry(int W, int H, float scale, int patch);

// Blur radius in AIM px for a sigma in AIM px: ceil(2*sigma), so the kernel is 2r+1 ~ 4 sigma (odd).
int aimBlurRadius(float sigmaAimPx);

}  // namespace saccade::vision

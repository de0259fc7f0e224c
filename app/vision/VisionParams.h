// Declarations of the vision pipeline's parameters (working size, foveation, edges) and the
// derived values computed from them (fovea radius). Every default lives here, in one place.
#pragma once

#include "core/Params.h"

namespace saccade::vision {

// Declares every vision parameter in `registry` (idempotent).
core::Status declareVisionParams(core::ParamRegistry& registry);

// Fovea radius in working-image pixels from the viewing geometry (thesis 3.3.3): the fovea spans
// `fovea.angle_deg` of visual angle at `fovea.view_distance_cm` from a monitor of the given
// diagonal and resolution: r = d * tan(angle/2) * ppi. The thesis's numbers give 37.5 px.
double fovealRadiusPx(const core::ParamRegistry& registry);
double fovealRadiusPx(double angleDeg, double viewDistanceCm, double diagonalIn, double widthPx, double heightPx);

// The values the early-vision kernels need, read from the registry once per frame.
struct EarlyVisionSettings {
  int width = 1024;           // working image, px (thesis: 920x320 screen -> 1024x256)
  int height = 256;
  int levels = 6;             // pyramid levels (level 0 = full resolution)
  float radiusPx = 37.5f;     // fovea radius, working px
  float sobelThreshold = 0.08f;  // gradient magnitude (gray in [0,1]) above which a pixel is an edge
  static EarlyVisionSettings from(const core::ParamRegistry& registry);
};

}  // namespace saccade::vision

// Implementation of the vision parameter declarations (VisionParams.h).
#include "vision/VisionParams.h"

#include <cmath>

#include "vision/HoughLines.h"
#include "vision/MeanShift.h"
#include "vision/RunnerTrack.h"
#include "vision/SalientPoints.h"
#include "vision/CnnParams.h"
#include "vision/AimParams.h"

namespace saccade::vision {

using core::ParamApply;

core::Status declareVisionParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareInt("vision.width", 1024, 16, 4096, "px", "Width of the working image every frame is resized to.", ParamApply::Rebuild));
  SACCADE_TRY(r.declareInt("vision.height", 256, 16, 4096, "px", "Height of the working image every frame is resized to.", ParamApply::Rebuild));
  SACCADE_TRY(r.declareInt("fovea.levels", 6, 1, 8, "", "Levels of the foveation pyramid, full resolution included.", ParamApply::Rebuild));
  SACCADE_TRY(r.declareFloat("fovea.angle_deg", 2.0, 0.1, 30.0, "deg", "Visual angle spanned by the fovea (its diameter)."));
  SACCADE_TRY(r.declareFloat("fovea.view_distance_cm", 57.0, 10.0, 300.0, "cm", "Distance from the eye to the monitor."));
  SACCADE_TRY(r.declareFloat("fovea.monitor_diagonal_in", 23.0, 5.0, 100.0, "in", "Monitor diagonal."));
  SACCADE_TRY(r.declareInt("fovea.monitor_width_px", 1920, 320, 16384, "px", "Monitor horizontal resolution."));
  SACCADE_TRY(r.declareInt("fovea.monitor_height_px", 1080, 200, 16384, "px", "Monitor vertical resolution."));
  SACCADE_TRY(declareHoughParams(r));
  SACCADE_TRY(declareSalientParams(r));
  SACCADE_TRY(declareMeanShiftParams(r));
  SACCADE_TRY(declareTrackParams(r));
  SACCADE_TRY(declareCnnParams(r));
  SACCADE_TRY(declareAimParams(r));
  SACCADE_TRY(r.declareFloat("edges.sobel_threshold", 0.08, 0.0, 8.0, "", "Sobel magnitude (gray in [0,1]) above which a pixel is an edge."));
  return {};
}

double fovealRadiusPx(double angleDeg, double viewDistanceCm, double diagonalIn, double widthPx, double heightPx) {
  constexpr double kPi = 3.14159265358979323846;
  const double ppi = std::sqrt(widthPx * widthPx + heightPx * heightPx) / diagonalIn;
  const double distanceIn = viewDistanceCm / 2.54;
  return distanceIn * std::tan(angleDeg * 0.5 * kPi / 180.0) * ppi;
}

double fovealRadiusPx(const core::ParamRegistry& r) {
  return fovealRadiusPx(r.number("fovea.angle_deg"), r.number("fovea.view_distance_cm"),
                        r.number("fovea.monitor_diagonal_in"), r.number("fovea.monitor_width_px"),
                        r.number("fovea.monitor_height_px"));
}

EarlyVisionSettings EarlyVisionSettings::from(const core::ParamRegistry& r) {
  EarlyVisionSettings s;
  s.width = r.integer32("vision.width");
  s.height = r.integer32("vision.height");
  s.levels = r.integer32("fovea.levels");
  s.radiusPx = static_cast<float>(fovealRadiusPx(r));
  s.sobelThreshold = r.real("edges.sobel_threshold");
  return s;
}

}  // namespace saccade::vision

// Localization by mean-shift (thesis 3.3.3): the classified sample points of each object class are
// clustered separately with a flat kernel (bandwidth 20 px); a cluster is dropped when "other"
// points make up more than half of the points around it. Centroids become Blackboard objects.
// CPU only (the thesis did it on the CPU too); shared by both backends.
#pragma once

#include <vector>

#include "core/Blackboard.h"
#include "core/Params.h"

namespace saccade::vision {

core::Status declareMeanShiftParams(core::ParamRegistry& registry);

struct MeanShiftSettings {
  float bandwidthPx = 20.0f;       // flat-kernel radius, working px
  float maxOtherFraction = 0.5f;   // drop a cluster if other points exceed this share around it
  int minSupport = 3;              // clusters with fewer points of their class are noise
  int maxIterations = 30;
  static MeanShiftSettings from(const core::ParamRegistry& registry);
};

// Modes of `points` (flat kernel) and, per point, the index of the mode it converged to.
struct MeanShiftResult {
  std::vector<core::Point2f> modes;
  std::vector<int> label;
};
MeanShiftResult meanShift(const std::vector<core::Point2f>& points, float bandwidth, int maxIterations);

std::vector<core::DetectedObject> localizeObjects(const std::vector<core::SamplePoint>& samples,
                                                  const MeanShiftSettings& settings);

}  // namespace saccade::vision

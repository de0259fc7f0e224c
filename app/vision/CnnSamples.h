// Glue between the salient-point sampler's SamplePoints (core/Blackboard.h, float working px) and
// the CNN stage's integer sample list, and back: class and winning score per sample.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "core/Blackboard.h"
#include "vision/CnnWeights.h"

namespace saccade::vision {

// Rounds each point to the nearest pixel (negative -> 0; the stage clamps the far edges).
inline std::vector<CnnSample> toCnnSamples(std::span<const core::SamplePoint> points) {
  std::vector<CnnSample> out;
  out.reserve(points.size());
  for (const auto& p : points)
    out.push_back({static_cast<uint32_t>(std::max(0.0f, std::round(p.x))),
                   static_cast<uint32_t>(std::max(0.0f, std::round(p.y)))});
  return out;
}

// Writes cls (CnnClass == core::ObjectClass index) and the winning sigmoid score into `points`.
inline void applyCnnResults(std::span<core::SamplePoint> points, std::span<const float> scores,
                            std::span<const uint32_t> classes) {
  const size_t n = std::min({points.size(), classes.size(), scores.size() / kCnnClasses});
  for (size_t i = 0; i < n; ++i) {
    points[i].cls = static_cast<core::ObjectClass>(classes[i]);
    points[i].score = scores[i * kCnnClasses + classes[i]];
  }
}

}  // namespace saccade::vision

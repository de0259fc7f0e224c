// Hough line finding shared by both backends: the angle table (windows around 0 and 90 deg), the
// peak ordering and the CPU segment walk over the edge mask (thesis 3.3.3: at most 10 segments of
// >= 100 px whose gaps total <= 15% of their length). The GPU (Hough.h) and the CPU reference
// (ref/HoughRef.h) produce the same accumulator and peaks; this turns peaks into segments.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/Blackboard.h"
#include "core/Params.h"

namespace saccade::vision {

core::Status declareHoughParams(core::ParamRegistry& registry);

struct HoughSettings {
  float windowDeg = 2.0f;       // half-width of each angle window around 0 and 90 deg
  float stepDeg = 0.5f;         // angle step inside a window
  int minLengthPx = 100;        // shortest segment kept
  float maxGapFraction = 0.15f; // total gaps / length above which a segment is discarded
  int splitGapPx = 12;          // a gap longer than this ends a segment
  int tolerancePx = 1;          // the walk accepts edge pixels this far off the line
  int maxSegments = 10;
  int maxPoints = 65536;        // edge-point list capacity (rebuild)
  int maxCandidates = 512;      // peak list capacity (rebuild)
  static HoughSettings from(const core::ParamRegistry& registry);
};

// Angles and rho binning for a W x H image.
struct HoughGeometry {
  std::vector<float> cosSin;    // 2 per angle: cos, sin (the exact floats both backends use)
  std::vector<float> angleDeg;
  int anglesPerWindow = 0;      // window 0 = around 0 deg (vertical lines), window 1 = around 90 deg
  int nAngles = 0;
  int nRho = 0;
  int rhoOffset = 0;            // bin = round(rho) + rhoOffset
  uint32_t minVotes = 0;        // peaks need at least this many votes
  static HoughGeometry make(int width, int height, const HoughSettings& settings);
};

struct HoughPeak {
  uint32_t angle = 0;  // index into the angle table
  uint32_t rhoBin = 0;
  uint32_t votes = 0;
};

// Decodes the kernels' candidate words (angle | rhoBin << 8, votes) and orders them strongest first
// (ties by angle, then rho), so both backends agree whatever order the atomics produced.
std::vector<HoughPeak> orderPeaks(std::span<const uint32_t> candidateWords, uint32_t count);

// Walks each peak's line over the mask (W*H, nonzero = edge), strongest peak first, and returns at
// most settings.maxSegments segments, dropping duplicates of already accepted ones.
std::vector<core::LineSegment> extractSegments(const std::vector<HoughPeak>& peaks, const HoughGeometry& geometry,
                                               std::span<const uint32_t> mask, int width, int height,
                                               const HoughSettings& settings);

}  // namespace saccade::vision

// Salient points (thesis 3.3.3): local maxima of the AIM saliency map above a fraction of its
// maximum, thinned by greedy 20x20 inhibition to at most 100, and 50 normally distributed sample
// points around each — the centres of the 30x30 patches the CNN classifies. Candidates come from
// the GPU (SalientPeaks) or the CPU reference; selection and sampling are shared host code, and so
// are the roof samples along the horizontal Hough segments (where crates stand).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/Blackboard.h"
#include "core/Params.h"
#include "core/Rng.h"
#include "gpu/Buffer.h"
#include "gpu/ComputeBatch.h"
#include "gpu/Context.h"
#include "gpu/Kernel.h"

namespace saccade::vision {

core::Status declareSalientParams(core::ParamRegistry& registry);

struct SalientSettings {
  float fraction = 0.5f;      // candidates need saliency >= fraction * max
  int inhibitPx = 20;         // side of the square suppressed around an accepted point
  int maxPoints = 100;        // salient points kept
  int samplesPerPoint = 50;   // CNN samples drawn around each
  float sampleSigmaPx = 6.0f; // standard deviation of the samples, working px
  float roofStepPx = 10.0f;   // roof samples: one every this many px along each horizontal Hough segment (0 = none)
  float roofExtendPx = 96.0f; // ... and this far past both ends of the segment, on its line, working px (0 = the segment only)
  float roofDyPx = 12.0f;     // ... this far above the segment, working px (where a crate's middle stands)
  float roofBottomPx = 4.0f;  // ... and along a roof across the whole width this far above the image's bottom edge (0 = none)
  int maxCandidates = 8192;   // candidate list capacity (rebuild)
  static SalientSettings from(const core::ParamRegistry& registry);
};

struct SalientCandidate {
  uint32_t x = 0, y = 0;
  float value = 0;
};

// Orders candidates by value (ties: row-major position) and applies greedy inhibition.
std::vector<core::SalientPoint> selectSalientPoints(std::vector<SalientCandidate> candidates, float maxValue,
                                                    const SalientSettings& settings);
// samplesPerPoint points from N(point, sigma^2) per salient point, clamped to the image.
std::vector<core::SamplePoint> drawSamples(const std::vector<core::SalientPoint>& points, int width, int height,
                                           const SalientSettings& settings, core::Rng& rng);

// The roof samples: crates stand on the building tops that the horizontal Hough segments find, and
// a low-contrast crate (a filing cabinet in front of a hut) may hold no salient point. A point every
// roofStepPx along each horizontal segment and on its line roofExtendPx past both ends (the walk
// stops where the edge breaks, often at the crate standing on it), roofDyPx above it (points off
// the image skipped); with roofBottomPx, along the whole width too as if a building top lay
// roofBottomPx above the image's bottom edge (the roof the camera keeps the runner on, at the bottom
// rows, gives no segment). Deterministic; the pipeline puts them before the salient points' samples
// (both backends), so cnn.max_samples never cuts them.
std::vector<core::SamplePoint> roofSamples(const std::vector<core::LineSegment>& lines, int width, int height,
                                           const SalientSettings& settings);

// CPU reference of the candidate search (same rule as salient_peaks.comp).
namespace ref {
std::vector<SalientCandidate> salientCandidatesRef(std::span<const float> saliency, int width, int height,
                                                   float fraction, float& maxValue);
}  // namespace ref

// GPU candidate search over a saliency buffer (float, W*H; the buffer holds ceil(W*H/4)*4 floats:
// salient_max reads vec4s).
class SalientPeaks {
 public:
  static core::Result<SalientPeaks> create(const gpu::GpuContext& ctx, int width, int height, const SalientSettings& settings);
  void record(gpu::ComputeBatch& batch, const gpu::Buffer& saliency, const SalientSettings& settings);
  // After the batch completed.
  std::vector<SalientCandidate> candidates() const;
  float maxValue() const;

 private:
  int m_width = 0, m_height = 0, m_capacity = 0;
  gpu::Kernel m_maxKernel, m_peaksKernel;
  gpu::Buffer m_max, m_candidates, m_count;
};

}  // namespace saccade::vision

// Blackboard (visual working memory, vWM): what the vision pipeline saw in one frame — line
// segments, recognized objects, salient points and classified samples, the runner track — plus
// timing. Produced by VisionPipeline::run, read by the agent host, the UI and the evaluator.
// Coordinates are working-image px (1024x256 by default; see workScaleX/Y to convert to
// source-frame px).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/Frame.h"

namespace saccade::core {

// CNN classes (thesis 3.3.3), in output order.
enum class ObjectClass : uint8_t { Runner = 0, NonLethal = 1, Lethal = 2, Other = 3 };
constexpr int kObjectClassCount = 4;
const char* objectClassName(ObjectClass c);

struct LineSegment {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // endpoints, working px (x0 <= x1 for horizontal, y0 <= y1 vertical)
  bool horizontal = true;                // from the window around 90 deg (else around 0 deg)
  float angleDeg = 90.0f;                // Hough normal angle
  int lengthPx = 0;                      // along the walk axis
  int gapPx = 0;                         // total gap length inside the segment
  uint32_t votes = 0;                    // accumulator votes of its peak
};

struct SalientPoint {
  float x = 0, y = 0;     // working px
  float saliency = 0;     // [0,1]
};

struct SamplePoint {
  float x = 0, y = 0;                 // working px (patch centre)
  ObjectClass cls = ObjectClass::Other;
  float score = 0;                    // sigmoid output of the winning class
};

struct DetectedObject {
  ObjectClass cls = ObjectClass::Other;
  float x = 0, y = 0;   // centroid of the cluster's points of this class, working px
  int support = 0;      // points of this class in the cluster
  int clusterSize = 0;  // all points in the cluster
};

// The runner carried across frames (vision/RunnerTrack.h): the runner object it follows this frame,
// or, while none is found, its constant-velocity prediction (`predicted`, support 0).
struct RunnerTrack {
  bool valid = false;         // a track exists this frame
  bool predicted = false;     // not seen this frame: x, y are the prediction
  float x = 0, y = 0;         // working px
  float vx = 0, vy = 0;       // working px per Frame::index unit (per game tick headless)
  int64_t lastSeenFrame = 0;  // Frame::index of the last frame with its runner object
  int unseenFrames = 0;       // frames since then (0 when seen)
  int support = 0;            // the followed runner object's support (0 when predicted)
};

struct StageTiming {
  std::string name;
  double gpuMs = 0;  // GPU timestamps (0 for the cpu backend)
  double wallMs = 0; // host wall time of the stage where it is measured separately
};

struct Blackboard {
  int64_t frameIndex = 0;
  int64_t tCaptureNs = 0;
  int workWidth = 0, workHeight = 0;   // working image size
  int frameWidth = 0, frameHeight = 0; // source frame size
  Point2f gaze;                        // working px, the gaze this frame was foveated at
  uint32_t edgeCount = 0;
  std::vector<LineSegment> lines;
  std::vector<SalientPoint> salient;
  std::vector<SamplePoint> samples;
  std::vector<DetectedObject> objects;
  RunnerTrack runnerTrack;
  std::vector<StageTiming> stages;
  std::vector<StageTiming> kernels;  // GPU time per kernel over the frame (VisionPipeline::setKernelTiming)
  double totalGpuMs = 0, totalWallMs = 0;

  // Working px -> source-frame px (pixel-centre mapping, the inverse of the resize).
  Point2f toFrame(Point2f w) const {
    const float sx = static_cast<float>(frameWidth) / static_cast<float>(workWidth);
    const float sy = static_cast<float>(frameHeight) / static_cast<float>(workHeight);
    return {(w.x + 0.5f) * sx - 0.5f, (w.y + 0.5f) * sy - 0.5f};
  }
};

inline const char* objectClassName(ObjectClass c) {
  switch (c) {
    case ObjectClass::Runner: return "runner";
    case ObjectClass::NonLethal: return "non-lethal";
    case ObjectClass::Lethal: return "lethal";
    case ObjectClass::Other: return "other";
  }
  return "?";
}

}  // namespace saccade::core

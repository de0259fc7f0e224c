// The runner track (thesis 3.3.3, "track"): the runner carried from frame to frame. The pipeline
// feeds it each frame's runner objects after mean-shift (both backends, on the host); while the
// frame has none (the runner behind a girder drawn in front of it, or missed), it holds a
// constant-velocity prediction on the Blackboard for up to track.max_unseen_frames frames, marked
// `predicted`, and is dropped after that. CPU only, deterministic: the same objects give the same
// track on both backends.
#pragma once

#include <vector>

#include "core/Blackboard.h"
#include "core/Params.h"

namespace saccade::vision {

core::Status declareTrackParams(core::ParamRegistry& registry);

struct RunnerTrackSettings {
  int maxUnseenFrames = 3;  // frames in a row predicted before the track is dropped (0: never predicted)
  float gatePx = 24.0f;     // a runner object this close to the prediction continues the track's velocity, working px
  static RunnerTrackSettings from(const core::ParamRegistry& registry);
};

class RunnerTracker {
 public:
  // One frame: `objects` are its Blackboard objects, `frameIndex` its Frame::index (velocity is
  // per index unit: per game tick headless). The runner object nearest the prediction (the
  // largest-support one without a track) updates the track: within gatePx of the prediction its
  // velocity becomes (position - last seen position) / index difference, farther it starts a new
  // track at rest. With no runner object the track is predicted, and dropped once it has been
  // unseen for more than maxUnseenFrames frames or its prediction leaves the image (W x H). A
  // frame index not after the previous one (a seek, a rerun of the same frame) restarts it.
  const core::RunnerTrack& update(const std::vector<core::DetectedObject>& objects, int64_t frameIndex, int W, int H,
                                  const RunnerTrackSettings& settings);
  void reset() { m_track = {}, m_havePrevious = false; }
  const core::RunnerTrack& track() const { return m_track; }

 private:
  core::RunnerTrack m_track;
  core::Point2f m_lastSeen;   // position at m_track.lastSeenFrame
  int64_t m_previousIndex = 0;
  bool m_havePrevious = false;
};

}  // namespace saccade::vision

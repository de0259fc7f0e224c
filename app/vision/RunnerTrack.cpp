// Implementation of the runner track (RunnerTrack.h).
#include "vision/RunnerTrack.h"

#include <cmath>

namespace saccade::vision {

core::Status declareTrackParams(core::ParamRegistry& r) {
  SACCADE_TRY(r.declareInt("track.max_unseen_frames", 3, 0, 1000, "frames", "The runner track is predicted (constant velocity) on at most this many frames in a row without a runner object, then dropped (0: dropped at once)."));
  SACCADE_TRY(r.declareFloat("track.gate_px", 24.0, 0.0, 1024.0, "px", "A runner object within this distance of the track's prediction continues the track (its velocity is updated); a farther one starts a new track at rest (working px)."));
  return {};
}

RunnerTrackSettings RunnerTrackSettings::from(const core::ParamRegistry& r) {
  RunnerTrackSettings s;
  s.maxUnseenFrames = r.integer32("track.max_unseen_frames");
  s.gatePx = r.real("track.gate_px");
  return s;
}

const core::RunnerTrack& RunnerTracker::update(const std::vector<core::DetectedObject>& objects, int64_t frameIndex, int W,
                                               int H, const RunnerTrackSettings& s) {
  if (m_havePrevious && frameIndex <= m_previousIndex) m_track = {};
  m_previousIndex = frameIndex;
  m_havePrevious = true;
  core::RunnerTrack& t = m_track;
  const float dt = t.valid ? static_cast<float>(frameIndex - t.lastSeenFrame) : 0.0f;
  const core::Point2f predicted{m_lastSeen.x + t.vx * dt, m_lastSeen.y + t.vy * dt};
  const core::DetectedObject* best = nullptr;
  float bestDist = 0;
  for (const auto& o : objects) {
    if (o.cls != core::ObjectClass::Runner) continue;
    const float d = std::hypot(o.x - predicted.x, o.y - predicted.y);
    const bool better = !best || (t.valid ? d < bestDist : o.support > best->support);
    if (better) best = &o, bestDist = d;
  }
  if (best) {
    const bool continues = t.valid && bestDist <= s.gatePx;
    t.vx = continues ? (best->x - m_lastSeen.x) / dt : 0.0f;
    t.vy = continues ? (best->y - m_lastSeen.y) / dt : 0.0f;
    t.valid = true;
    t.predicted = false;
    t.x = best->x, t.y = best->y;
    t.lastSeenFrame = frameIndex;
    t.unseenFrames = 0;
    t.support = best->support;
    m_lastSeen = {best->x, best->y};
    return t;
  }
  if (!t.valid) return t;
  ++t.unseenFrames;
  const bool onImage = predicted.x >= 0 && predicted.y >= 0 && predicted.x < static_cast<float>(W) && predicted.y < static_cast<float>(H);
  if (t.unseenFrames > s.maxUnseenFrames || !onImage) {
    t = {};
    return t;
  }
  t.predicted = true;
  t.x = predicted.x, t.y = predicted.y;
  t.support = 0;
  return t;
}

}  // namespace saccade::vision

// FrameSource: the head of the data flow (FrameSource -> VisionPipeline). An X11 window or screen
// rectangle (X11WindowSource), a recording (RecordingSource), or the in-process reference game.
#pragma once

#include <string>

#include "core/Frame.h"
#include "core/Result.h"

namespace saccade::capture {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Fills `out` with the next frame, reusing its buffer (no allocation when the size is unchanged):
  //   true  - a frame (RGBA8, tCaptureNs on core::monotonicNs's clock, index counting from 0);
  //   false - the source has ended for good (window closed, X server gone, recording finished);
  //           endReason() says why in one line;
  //   Error - this capture failed but a later one may work (window unmapped or off-screen).
  // Never throws; meant for the frame loop.
  virtual core::Result<bool> next(core::Frame& out) = 0;
  virtual const std::string& endReason() const = 0;
  // One line naming the source: "window 0x400001 'Rooftop' 960x320 (XShm)".
  virtual std::string describe() const = 0;
};

}  // namespace saccade::capture

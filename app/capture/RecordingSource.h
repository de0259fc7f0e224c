// RecordingSource: a FrameSource replaying a .srec recording frame-exact (pixels, index and
// tCaptureNs as captured), optionally paced to the recorded timestamps; the recorded key events and
// percepts stay available for comparison. A damaged tail ends the replay with the reader's message.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "capture/FrameSource.h"
#include "record/RecordingReader.h"

namespace saccade::capture {

class RecordingSource final : public FrameSource {
 public:
  // paced: next() sleeps so that frames come at their recorded intervals; else as fast as asked.
  static core::Result<std::unique_ptr<RecordingSource>> open(const std::string& path, bool paced = false);

  core::Result<bool> next(core::Frame& out) override;
  const std::string& endReason() const override { return m_end; }
  std::string describe() const override;

  const record::RecordingReader& reader() const { return *m_reader; }
  // Key events recorded up to and including the last frame returned, not returned before.
  std::span<const core::KeyEvent> newKeyEvents();

 private:
  RecordingSource(std::unique_ptr<record::RecordingReader> reader, bool paced);
  std::unique_ptr<record::RecordingReader> m_reader;
  bool m_paced;
  size_t m_next = 0;
  size_t m_nextKey = 0;
  int64_t m_lastTNs = INT64_MIN;
  int64_t m_startWallNs = 0;
  std::string m_end;
};

}  // namespace saccade::capture

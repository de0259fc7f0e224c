// RecordingReader: opens a .srec file (RecordingFormat.h), validates every chunk's CRC once and
// indexes the frames; frames are decoded on demand. Reading stops at the first damaged or truncated
// chunk: everything before it is returned and damage() says in one line where and what was lost.
// Feeds RecordingSource (capture) and `saccade export`.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/Frame.h"
#include "core/Key.h"
#include "core/Result.h"
#include "record/RecordingFormat.h"

namespace saccade::record {

struct FrameInfo {
  int64_t index = 0;       // Frame::index as captured
  int64_t tCaptureNs = 0;
  int width = 0;
  int height = 0;
  uint64_t offset = 0;     // file offset of the chunk
  uint32_t length = 0;     // payload length
};

struct PerceptRecord {
  int64_t tNs = 0;
  int64_t frameIndex = 0;
  std::string text;
};

class RecordingReader {
 public:
  // Errors (BadInput): missing/unreadable file, not a recording, damaged header. Damage after the
  // header is not an error: see damage().
  static core::Result<std::unique_ptr<RecordingReader>> open(const std::string& path);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  const RecordingHeader& header() const { return m_header; }
  const std::vector<FrameInfo>& frames() const { return m_frames; }
  const std::vector<core::KeyEvent>& keys() const { return m_keys; }
  const std::vector<PerceptRecord>& percepts() const { return m_percepts; }
  // "" for an intact, closed recording; else one line, e.g.
  // "rec.srec: damaged at byte 123456 (frame 812): read 811 intact frames".
  const std::string& damage() const { return m_damage; }
  bool complete() const { return m_damage.empty(); }
  const std::string& path() const { return m_path; }

  // Decodes frame i (0-based position in frames()) into out, reusing its buffer.
  core::Status readFrame(size_t i, core::Frame& out);

 private:
  RecordingReader() = default;
  core::Status scan();

  std::string m_path;
  int m_fd = -1;
  RecordingHeader m_header;
  std::vector<FrameInfo> m_frames;
  std::vector<core::KeyEvent> m_keys;
  std::vector<PerceptRecord> m_percepts;
  std::string m_damage;
  std::vector<uint8_t> m_buffer;
};

}  // namespace saccade::record

// Replay of .srec recordings as a FrameSource (RecordingSource.h).
#include "capture/RecordingSource.h"

#include <thread>

#include "core/Clock.h"

namespace saccade::capture {

RecordingSource::RecordingSource(std::unique_ptr<record::RecordingReader> reader, bool paced)
    : m_reader(std::move(reader)), m_paced(paced) {}

core::Result<std::unique_ptr<RecordingSource>> RecordingSource::open(const std::string& path, bool paced) {
  auto reader = record::RecordingReader::open(path);
  if (!reader) return reader.error();
  return std::unique_ptr<RecordingSource>(new RecordingSource(std::move(reader.value()), paced));
}

core::Result<bool> RecordingSource::next(core::Frame& out) {
  const auto& frames = m_reader->frames();
  if (m_next >= frames.size()) {
    if (m_end.empty())
      m_end = !m_reader->damage().empty()
                  ? m_reader->damage()
                  : m_reader->path() + ": end of recording (" + std::to_string(frames.size()) + " frames)";
    return false;
  }
  if (m_paced) {
    if (m_next == 0) m_startWallNs = core::monotonicNs();
    const int64_t due = m_startWallNs + (frames[m_next].tCaptureNs - frames[0].tCaptureNs);
    const int64_t wait = due - core::monotonicNs();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
  }
  if (auto st = m_reader->readFrame(m_next, out); !st) {
    m_end = st.error().message;
    return false;
  }
  m_lastTNs = out.tCaptureNs;
  ++m_next;
  return true;
}

std::span<const core::KeyEvent> RecordingSource::newKeyEvents() {
  const auto& keys = m_reader->keys();
  const size_t first = m_nextKey;
  while (m_nextKey < keys.size() && keys[m_nextKey].tNs <= m_lastTNs) ++m_nextKey;
  return std::span<const core::KeyEvent>(keys).subspan(first, m_nextKey - first);
}

std::string RecordingSource::describe() const {
  const auto& h = m_reader->header();
  return "recording " + m_reader->path() + " (" + std::to_string(m_reader->frames().size()) + " frames" +
         (h.game.empty() ? "" : ", game " + h.game) + ")";
}

}  // namespace saccade::capture

// Headless key sink (KeySink.h).
#include "core/Clock.h"
#include "input/KeySink.h"

namespace saccade::input {

core::Status NullKeySink::press(core::Key key) {
  if (!m_down[static_cast<size_t>(key)]) emit({core::monotonicNs(), key, true});
  m_down[static_cast<size_t>(key)] = true;
  return {};
}

core::Status NullKeySink::release(core::Key key) {
  if (m_down[static_cast<size_t>(key)]) emit({core::monotonicNs(), key, false});
  m_down[static_cast<size_t>(key)] = false;
  return {};
}

core::Status NullKeySink::hold(core::Key key, int64_t durationNs) {
  const int64_t now = core::monotonicNs();
  if (!m_down[static_cast<size_t>(key)]) emit({now, key, true});
  emit({now + durationNs, key, false});
  m_down[static_cast<size_t>(key)] = false;
  return {};
}

void NullKeySink::releaseAll() {
  for (int k = 0; k < core::kKeyCount; ++k) (void)release(static_cast<core::Key>(k));
}

}  // namespace saccade::input

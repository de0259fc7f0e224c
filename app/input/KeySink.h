// KeySink: the tail of the data flow (Agent -> KeySink). Presses logical keys; a timed press
// (hold) is released by the sink itself at the exact time, not at the next frame. Implementations:
// XTestKeySink (a live X11 game, with safety rules), NullKeySink (headless, tests).
// Every event actually sent is reported to the listener (e.g. RecordingWriter::addKey) from the thread
// that sent it (the caller's, or the sink's timer thread).
#pragma once

#include <functional>
#include <string>

#include "core/Key.h"
#include "core/Result.h"

namespace saccade::input {

using KeyListener = std::function<void(const core::KeyEvent&)>;

class KeySink {
 public:
  virtual ~KeySink() = default;
  // All of these are cheap and never throw; errors are values (autopilot stopped, key not mapped).
  virtual core::Status press(core::Key key) = 0;    // down now, until release()
  virtual core::Status release(core::Key key) = 0;  // up now (no-op when not down)
  // Down now, up durationNs later by the sink's timer. A hold of a key already down re-times it.
  virtual core::Status hold(core::Key key, int64_t durationNs) = 0;
  virtual void releaseAll() = 0;
  virtual bool isDown(core::Key key) const = 0;

  // True once the sink refuses keys (focus lost, panic key, signal, lost X connection). The reason is
  // one line; resume() re-arms the autopilot (the operator's decision; fails without focus).
  virtual bool autopilotStopped() const = 0;
  virtual std::string stopReason() const = 0;
  virtual core::Status resume() = 0;

  // Set before use; not thread-safe against concurrent key calls.
  void setListener(KeyListener listener) { m_listener = std::move(listener); }

 protected:
  void emit(const core::KeyEvent& e) const {
    if (m_listener) m_listener(e);
  }

 private:
  KeyListener m_listener;
};

// Headless sink: tracks key state and reports events; a hold reports its release immediately with the
// future timestamp (the headless loop runs on a virtual clock). Never stops on its own.
class NullKeySink final : public KeySink {
 public:
  core::Status press(core::Key key) override;
  core::Status release(core::Key key) override;
  core::Status hold(core::Key key, int64_t durationNs) override;
  void releaseAll() override;
  bool isDown(core::Key key) const override { return m_down[static_cast<size_t>(key)]; }
  bool autopilotStopped() const override { return false; }
  std::string stopReason() const override { return {}; }
  core::Status resume() override { return {}; }

 private:
  bool m_down[core::kKeyCount] = {};
};

}  // namespace saccade::input

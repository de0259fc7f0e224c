// XTestKeySink: sends a game's keys to a live X11 window with XTest, under the safety rules:
// keys go out only while the target window has input focus (before every press: the FocusOut events
// already sent by the server, and a query unless one found the focus on the target since the last
// FocusOut; and every 20 ms by the timer thread; on loss everything is released and the autopilot
// stops); a panic hotkey
// (XGrabKey on the root, default F12) stops the autopilot and releases keys; the KeyGuard releases
// keys on signals, crashes, exit() and a lost X connection; the destructor releases everything.
// Threads: key calls from any one thread (the frame loop); a timer thread owned by the sink releases
// holds on time and watches focus and the panic key. It has its own X connection.
#pragma once

#include <memory>
#include <string>

#include "input/KeySink.h"
#include "input/Keymap.h"

namespace saccade::input {

struct XTestOptions {
  std::string display;               // "" = $DISPLAY
  unsigned long targetWindow = 0;    // keys only while this window (or a child of it) has focus
  std::string panicKey = "F12";      // keysym name; "" = no panic key
  int64_t focusPollNs = 20'000'000;  // focus re-check period of the timer thread
};

class XTestKeySink final : public KeySink {
 public:
  // Errors: NoDevice (no X server, no XTEST extension), BadInput (no target window, a keymap keysym
  // or panic key that does not exist on this keyboard).
  static core::Result<std::unique_ptr<XTestKeySink>> create(const Keymap& keymap, const XTestOptions& options);
  ~XTestKeySink() override;  // releases every key

  core::Status press(core::Key key) override;
  core::Status release(core::Key key) override;
  core::Status hold(core::Key key, int64_t durationNs) override;
  void releaseAll() override;
  bool isDown(core::Key key) const override;
  bool autopilotStopped() const override;
  std::string stopReason() const override;
  core::Status resume() override;

  // Release lateness of the timed holds so far: (actual - scheduled) in ns, max and sum, for reports.
  struct HoldTiming { int64_t count = 0, sumLateNs = 0, maxLateNs = 0; };
  HoldTiming holdTiming() const;

 private:
  struct State;
  explicit XTestKeySink(std::unique_ptr<State> state);
  std::unique_ptr<State> m_state;
};

}  // namespace saccade::input

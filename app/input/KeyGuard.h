// KeyGuard: the process-wide promise that no key stays pressed. Every XTestKeySink notes the keycodes
// it holds down here; on SIGINT/SIGTERM/SIGHUP, on a crash signal (SEGV, ABRT, BUS, FPE, ILL), on
// exit() and when a sink loses its X connection, a guard thread releases them all through its own
// emergency X connection (signal handlers only write to a self-pipe; Xlib never runs in a handler).
// kill -9 cannot be caught: nothing can release keys then.
#pragma once

#include <string>

namespace saccade::input {

class KeyGuard {
 public:
  // Opens the emergency connection to `display` and installs the handlers (idempotent). Called by
  // XTestKeySink::create; a program calls it itself only to make SIGINT/SIGTERM cooperative.
  static void install(const std::string& display);
  // Cooperative: SIGINT/SIGTERM release keys and set stopRequested(); the frame loop then exits
  // normally (a second signal kills). Not cooperative (default): release keys, then die by the signal.
  static void setCooperative(bool cooperative);
  static bool stopRequested();
  static std::string stopReason();  // "SIGTERM received" or ""

  // Sinks: bracket every key-down send with beginPress()/endPress(). beginPress() returns false once a
  // signal or exit() began (then nothing may be pressed); the guard waits for presses in flight to
  // finish before releasing, so no press can reach the server after the release.
  static bool beginPress();
  static void endPress();
  // Sinks: keycode bookkeeping (lock-free; safe from any thread).
  static void noteDown(int keycode);
  static void noteUp(int keycode);
  // Releases every noted key through the emergency connection, from the guard thread; returns at once.
  static void requestEmergencyRelease();
  // The same, synchronously, on the calling (normal) thread.
  static void emergencyReleaseNow();
};

}  // namespace saccade::input

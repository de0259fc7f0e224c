// X11WindowSource: live FrameSource over an X11 window (found by title substring or id) or a
// rectangle of the root window. Captures with MIT-SHM (XShmGetImage, ~0.1 ms for 960x320) or
// XGetImage when SHM is unavailable; follows moves and resizes (ConfigureNotify) and ends cleanly when
// the window is destroyed or the X connection is lost. Pixels are converted BGRX -> RGBA.
// Thread ownership: one thread (the frame loop) calls next(); the source owns its own Display.
#pragma once

#include <memory>
#include <string>

#include "capture/FrameSource.h"

namespace saccade::capture {

struct CaptureTarget {
  std::string windowName;      // substring of _NET_WM_NAME or WM_NAME; first viewable match wins
  unsigned long windowId = 0;  // an X window id (as xwininfo prints it)
  bool useRect = false;        // else: a window
  int x = 0, y = 0, width = 0, height = 0;  // root-window pixels, with useRect

  // "--rect X,Y,W,H" text.
  static core::Result<CaptureTarget> parseRect(const std::string& text);
  static core::Result<unsigned long> parseWindowId(const std::string& text);  // "0x400001" or decimal
};

struct CaptureOptions {
  std::string display;  // "" = $DISPLAY
  bool useShm = true;   // false forces XGetImage (benchmarks, tests)
};

class X11WindowSource final : public FrameSource {
 public:
  // Errors: NoDevice (no X server), BadInput (no such window, rectangle off the screen, unsupported
  // visual). All messages are one line.
  static core::Result<std::unique_ptr<X11WindowSource>> open(const CaptureTarget& target,
                                                             const CaptureOptions& options = {});
  ~X11WindowSource() override;

  core::Result<bool> next(core::Frame& out) override;
  const std::string& endReason() const override;
  std::string describe() const override;
  // "window 0x... 'Title'" or "screen rectangle": how end reasons name the source.
  std::string name() const;

  bool usingShm() const;
  // Cost of the last successful next(): the X request (server copy + round trip) and the
  // BGRX -> RGBA conversion, in ns.
  struct Timing { int64_t requestNs = 0, convertNs = 0; };
  Timing lastTiming() const;
  // Pixels of the last frame with all of R, G, B >= 250 (host::countWhitePixels of it), counted
  // during the conversion at no extra pass.
  uint32_t lastWhitePixels() const;
  unsigned long windowId() const;  // the window captured (the root for a rectangle)

 private:
  struct State;
  explicit X11WindowSource(std::unique_ptr<State> state);
  std::unique_ptr<State> m_state;
};

}  // namespace saccade::capture

// The --window NAME | --window-id ID | --rect X,Y,W,H and --display options shared by the commands
// that capture from X11 (record, capture-bench), and their translation to a capture::CaptureTarget.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "capture/X11WindowSource.h"

namespace saccade::host {

struct CaptureTargetOptions {
  std::string window, windowId, rect, display;

  void addTo(CLI::App& cmd) {
    auto* w = cmd.add_option("--window", window, "Capture the first visible window whose title contains NAME");
    auto* i = cmd.add_option("--window-id", windowId, "Capture the window with this X id (0x... as xwininfo prints)");
    auto* r = cmd.add_option("--rect", rect, "Capture a screen rectangle X,Y,W,H (root-window pixels)");
    w->excludes(i)->excludes(r);
    i->excludes(r);
    cmd.add_option("--display", display, "X display (default: $DISPLAY)");
  }
  core::Result<capture::CaptureTarget> target() const {
    if (!rect.empty()) return capture::CaptureTarget::parseRect(rect);
    capture::CaptureTarget t;
    if (!windowId.empty()) {
      auto id = capture::CaptureTarget::parseWindowId(windowId);
      if (!id) return id.error();
      t.windowId = id.value();
    } else if (!window.empty()) {
      t.windowName = window;
    } else {
      return core::makeError(core::ErrorCode::Usage, "say what to capture: --window NAME, --window-id ID or --rect X,Y,W,H");
    }
    return t;
  }
};

}  // namespace saccade::host

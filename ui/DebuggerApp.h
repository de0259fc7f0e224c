// DebuggerApp: the `saccade` desktop tool (issue 6). Opens a GLFW window with an OpenGL 3 context,
// runs Dear ImGui, steps the Session once per UI frame on this thread and draws the panels.
#pragma once

#include <string>
#include <vector>

#include "host/Session.h"

namespace saccade::ui {

struct DebuggerOptions {
  host::SessionOptions session;
  std::string preset;
  std::vector<std::string> sets;
  std::string screenshot;   // non-empty: after `frames` UI frames save the window as PNG and exit
  int frames = 120;
  std::string recording;    // open this .srec recording at start
  int64_t seek = 0;         // with `recording`: start on this frame position
  std::string window;       // or play this live X11 window (title substring)
  int width = 1600, height = 900;
  int view = 0;             // initial Frame view tab: 0 frame, 1 fovea, 2 edges, 3 hough, 4 saliency, 5 patches
  bool allOverlays = false; // every layer on (the frame-time benchmark)
};

// Returns the process exit code. With `screenshot` it also writes <screenshot minus .png>.json:
// {"frames", "processed_frames", "ui_ms_mean", "ui_ms_p50", "ui_ms_max", "draw_ms_mean", "draw_ms_p50",
//  "source_kind" (game|recording|window), "source", "source_index", "frame_index", "frame_fnv1a32" (the
//  shown frame's RGBA bytes), "image_box":[x,y,w,h] (the frame in window px), "truth_valid",
//  "runner_window_box":[x,y,w,h], "presses", "autopilot" (on|armed|off), "error"}.
int runDebugger(const DebuggerOptions& options);

}  // namespace saccade::ui

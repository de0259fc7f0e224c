// The debugger's panels: one function per panel, each taking the shared context and bool* p_open
// (the ImGui demo's shape), dispatched one line each from DebuggerApp. Panels read the session's
// latest immutable Snapshot and write only through Session::post (commands applied between frames).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <imgui.h>

#include "host/Session.h"
#include "ui/UiState.h"

namespace saccade::ui {

// One sample of the time plots, taken per processed frame.
struct HistorySample {
  double tS = 0;              // real time, s since start
  float speedEst = -1;        // agent's speed estimate, frame px/s (<0 unknown)
  float speedTrue = -1;       // ground truth, frame px/s (<0 unknown)
  float fps = 0;              // processed frames per second
  float latencyMs = 0;        // capture -> key decision
  float pipelineMs = 0;
  std::vector<float> stageMs; // per stage (GPU ms where the backend measures it, else wall ms)
};

// Shared, per-run data of the panels (not toggles: those are UiState).
struct UiContext {
  host::Session* session = nullptr;
  UiState* state = nullptr;
  std::shared_ptr<const host::Snapshot> snap;
  std::deque<HistorySample> history;
  std::vector<std::string> stageNames;
  double nowS = 0;
  double uiMs = 0, uiMsAvg = 0;      // whole UI frame (update + ImGui + render + swap), ms
  double updateMs = 0;               // Session::update of this frame
  double procFps = 0;                // processed pipeline frames per second
  // Where FrameView drew the frame this UI frame (screen px), for the screenshot's truth JSON.
  float imageX = 0, imageY = 0, imageScale = 1;
  bool imageDrawn = false;
  bool inspectorHovered = false;     // the pixel inspector showed this frame (it reads the taps)
  int viewTabShown = -1;             // the Frame view tab selected last frame
  std::string message;               // last UI-side info (dump-frames result, ...)
};

void drawFrameView(UiContext& c, bool* p_open);
void drawControls(UiContext& c, bool* p_open);
void drawParamPanel(UiContext& c, bool* p_open);
void drawPlots(UiContext& c, bool* p_open);
void drawInspector(UiContext& c, bool* p_open);
void drawTimeline(UiContext& c, bool* p_open);

// Frees the GL textures FrameView created (before the GL context goes).
void releaseFrameViewTextures();

}  // namespace saccade::ui

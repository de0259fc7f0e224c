// UiState: every toggle of the debugger in one plain struct (Tracy style: no function-local
// statics). Owned by DebuggerApp, read and written by the panels on the UI thread only.
#pragma once

namespace saccade::ui {

enum class FrameViewKind { Frame, Fovea, Edges, Hough, Saliency, Patches };

struct UiState {
  // Panels (View menu)
  bool showFrameView = true;
  bool showControls = true;
  bool showParams = true;
  bool showPlots = true;
  bool showInspector = true;
  bool showTimeline = true;
  bool showImGuiDemo = false;

  // Frame view layers (thesis Fig. 20 + ours)
  bool layerSamples = true;       // CNN sample points coloured by class
  bool layerObjects = true;       // crosses at object centroids
  bool layerRoofs = true;         // the agent's rooftop lines (group 1)
  bool layerAgentObjects = true;  // the agent's obstacle marks (group 2)
  bool layerPlan = true;          // planned jump trajectory (group 3)
  bool layerGaze = true;          // gaze + fovea circle (group 4 and the Blackboard gaze)
  bool layerHoughLines = false;   // every Hough segment of the Blackboard
  bool layerSalient = false;      // salient points
  bool layerHud = true;           // speed, fps, key-held pink cross
  bool layerTruth = false;        // ground-truth runner box (when the source has it)
  FrameViewKind view = FrameViewKind::Frame;
  float zoom = 1.0f;              // screen px per frame px
  bool inspector = true;          // pixel inspector tooltip

  // Plots
  float plotSeconds = 10.0f;      // window of the time plots

  // Parameters
  char paramFilter[64] = "";
  bool changedOnly = false;
  char presetPath[256] = "saccade-preset.toml";

  // Source / recording
  char recordingPath[256] = "frames.srec";
  char windowTitle[128] = "Saccade rooftop";  // the title of `saccade-game rooftop`
  int dumpFrames = 300;
  int seed = 1;
};

}  // namespace saccade::ui

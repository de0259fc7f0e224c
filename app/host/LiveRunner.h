// LiveRunner: the live frame loop on a real X11 window (DESIGN.md timing model, "Live: the real
// clock"): X11WindowSource capture -> VisionPipeline -> agent plugin tick -> XTestKeySink (timed holds
// released by the sink's timer), with the agent's restart request turned into the keymap's RESTART
// key, each game's result read from the screen (the HUD distance, vision/HudReader.h), the
// capture-to-key latency measured, and an optional .srec recording written by the recorder's
// background thread. No game header: the game is pixels in and keys out.
// Used by `saccade live`; a UI can own one and call step() from its loop (one frame per call).
// Threading: one owner thread calls step()/finish(); the key sink reports events from its own timer
// thread to the recording. Safety: the sink sends keys only while the target has the focus; every
// exit path releases keys (sink destructor, KeyGuard for signals, exit() and crashes).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "capture/X11WindowSource.h"
#include "core/Params.h"
#include "core/Result.h"
#include "vision/VisionPipeline.h"

namespace saccade::host {

struct LiveOptions {
  capture::CaptureTarget target;
  std::string display;                 // "" = $DISPLAY
  bool useShm = true;
  std::string agent = "rooftop";       // plugin name or path
  vision::Backend backend = vision::Backend::Cpu;
  std::string aimBasis, cnnWeights;    // "" = the shipped models
  std::string keymapPath;              // "" = assets/keymaps/<the plugin's game>.toml
  std::string hudFontPath;             // "" = assets/<the plugin's game>/hud_font.txt
  std::string panicKey = "F12";
  uint64_t seed = 1;                   // plugin and pipeline sampling seed (stored in the recording)
  std::string recordPath;              // "" = no recording
  std::string hashLogPath;             // "" = none; else one line per recorded frame: index t_capture_ns fnv1a32
  int64_t restartRetryNs = 400'000'000;  // while a game-over screen stays, press RESTART again this often
  int64_t restartHoldNs = 60'000'000;
};

// One game as seen on the screen.
struct LiveGame {
  int index = 0;                  // 1, 2, ... in this run
  std::optional<int> distanceM;   // read from the HUD on the game-over screen (else the last reading)
  std::optional<int> startM;      // the first HUD reading (0 when the run saw the start of the game)
  double durationS = 0;           // first to last frame of the game, real clock
  int jumps = 0;                  // holds sent
  bool gameOverSeen = false;      // ended on a game-over screen (else: the number dropped, a missed game over)
};

struct LiveStats {
  int64_t frames = 0;             // frames processed
  int64_t keysSent = 0;           // key-down events that reached the server
  int64_t recordedFrames = 0, droppedFrames = 0;
  std::vector<double> captureMs;  // FrameSource::next()
  std::vector<double> pipelineMs; // VisionPipeline::run
  std::vector<double> perceptMs;  // Blackboard + frame -> saccade_percept (the white count after capture + PerceptBuilder)
  std::vector<double> agentMs;    // plugin tick
  std::vector<double> latencyMs;  // capture time -> the key-down acknowledged by the server (frames that pressed)
  std::vector<double> keyOverheadMs;  // of that: pipeline done -> key acknowledged (percept build + tick + key send)
  std::vector<double> keySendMs;  // of that: the sink calls (focus check, XTest event, XSync round trip)
  std::vector<double> keyFrameAgentMs;  // white count + percept build + tick on the frames that pressed
  // Per frame with a key: its latency minus its own pipeline time (the capture after its timestamp,
  // percept, tick, key send): what the target "latency <= pipeline + 1 ms" leaves to everything else.
  std::vector<double> latencyOverPipelineMs;
  // Of that: capture timestamp -> next() returned, on the frames that pressed. These are not a
  // random sample: the frame that presses is the first one past the take-off moment, so a frame
  // after a long interval (a slow capture) is more likely to be it, and the rooftop agent adds each
  // frame's own latency to its take-off point.
  std::vector<double> keyFrameCaptureTailMs;
  std::vector<LiveGame> games;    // finished games
  std::optional<LiveGame> current;  // the game on screen when the run ended
  double seconds = 0;             // wall time of the loop
};

class LiveRunner {
 public:
  // Opens the window, the key sink, the pipeline and the plugin; applies the preset and --set
  // overrides after the plugin declared its parameters. Errors are one line (unknown window, no
  // display, bad keymap, missing HUD font...).
  static core::Result<std::unique_ptr<LiveRunner>> create(const LiveOptions& options, core::ParamRegistry& params,
                                                          const std::string& presetPath = "",
                                                          const std::vector<std::string>& sets = {});
  ~LiveRunner();  // keys released, recording closed (errors only logged; call finish() to see them)
  LiveRunner(const LiveRunner&) = delete;
  LiveRunner& operator=(const LiveRunner&) = delete;

  // Processes one frame. true: go on; false: the run ended for good: endReason() says why
  // (window closed, signal, focus lost, panic key, lost X connection, recording failed). An Error is
  // a pipeline or plugin failure (the keys are released).
  core::Result<bool> step();
  // Stops: releases keys, closes the recording (its failure, e.g. disk full, is returned).
  core::Status finish();

  // Called for each game as it finishes (from step()).
  void setGameListener(std::function<void(const LiveGame&)> listener);
  const LiveStats& stats() const;
  const std::string& endReason() const;
  // True when the run ended on a failure (lost X connection, recording failed) rather than a stop.
  bool endedOnFailure() const;
  std::string describeSource() const;
  std::string deviceName() const;

 private:
  struct State;
  explicit LiveRunner(std::unique_ptr<State> state);
  std::unique_ptr<State> m_state;
};

}  // namespace saccade::host

// Session: the live frame loop of the debugger, with no UI code (Tracy's data model). A source
// (the built-in rooftop game stepping at 60 Hz on the real clock, a .srec recording stepped frame by
// frame, or a live X11 window captured with XShm and played through XTest), the vision pipeline, the
// agent plugin and a key sink; it publishes one immutable Snapshot per processed frame that the UI
// (or a test) reads, and takes edits through a command queue applied between frames.
//
// Threading: the Session is stepped from its owner's loop (the UI thread calls update() once per
// UI frame; tests call it directly). Commands posted during a UI frame run at the start of the next
// update(), so a parameter edit never lands mid-frame. Nothing here blocks on the display.
//
// Clocks: the game clock is a virtual clock advanced by real elapsed time x speed (0 while
// paused), so the game steps at exactly 60 Hz of game time; key HOLDs are released at their exact
// game-clock time, between ticks if need be (the logic of HeadlessAgent::play). A live window runs
// on the real clock: one capture per update(), keys through XTestKeySink (released by its timer).
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "core/Blackboard.h"
#include "core/Frame.h"
#include "core/Params.h"
#include "core/Result.h"
#include "gpu/Context.h"
#include "host/AgentPlugin.h"
#include "host/HeadlessAgent.h"
#include "saccade/agent.h"
#include "vision/VisionPipeline.h"

namespace saccade::games::rooftop { class RooftopGame; }
namespace saccade::capture { class FrameSource; }
namespace saccade::input { class KeySink; }

namespace saccade::host {

// [SECTION] Sources
enum class SourceKind { Game, Recording, Window };

// Steps the built-in rooftop game from `seed` with no key pressed and writes `frames` frames (one
// per 60 Hz tick) to a .srec recording at `path`: header game "rooftop" + seed, frame i with index i
// and tCaptureNs = i/60 s, and per frame a PERCEPT chunk carrying the ground truth (frame px):
//   {"truth":{"runner":[x,y,w,h],"speed_px_s":v,"distance_m":d}}
// Written by `saccade dump-frames` and the debugger's "Record game frames"; read back by the Session.
core::Status dumpRooftopFrames(const std::string& path, int frames, uint64_t seed);

// The shipped models (or the given files); when the shipped files are missing (not yet on main),
// a clearly labelled fallback: randomAimBasis + CnnWeights::randomInit, with synthetic = true.
core::Result<vision::PipelineModels> loadModelsOrSynthetic(const std::string& aimPath, const std::string& cnnPath,
                                                            uint64_t seed, bool& synthetic);

// [SECTION] Snapshot (immutable, one per processed frame)
struct GroundTruth {
  bool valid = false;
  float runnerX = 0, runnerY = 0, runnerW = 0, runnerH = 0;  // frame px
  float speedPxS = 0;        // true speed, frame px/s
  int distanceM = 0;
};
struct GameStat { uint64_t seed = 0; int distanceM = 0; std::string cause; double durationS = 0; int jumps = 0; };

struct Snapshot {
  int64_t serial = 0;             // processed-frame counter of the session
  core::Frame frame;              // the source frame the pipeline saw (frame px)
  core::Blackboard bb;            // pipeline output
  vision::DebugTaps taps;         // fovea, edges, saliency, hough, patches (when taps are on)
  std::vector<saccade_overlay> overlays;  // the agent's overlays (working px)
  std::vector<std::pair<std::string, std::string>> notes;  // the tWM notepad
  GroundTruth truth;
  bool keyHeld = false;           // jump key held at capture time (the pink cross)
  bool autopilot = false;
  double pipelineMs = 0;          // wall time of VisionPipeline::run
  double agentMs = 0;             // wall time of the plugin tick
  double latencyMs = 0;           // capture -> key decision (real clock); window: capture -> keys at the X server
  bool keySent = false;           // this frame sent a key (the window source) or started a hold (game)
  double agentSpeedPxS = -1;      // the agent's speed estimate (notepad speed_px_s), working px/s; <0 unknown
  int64_t sourceIndex = 0;        // game tick, recording frame position (0-based) or window capture index
  int64_t sourceCount = 0;        // recording length (0: live source)
  std::string recordedPercept;    // the recording's PERCEPT text for this frame, if any
  std::string error;              // a pipeline/plugin error of this frame, if any
};

// [SECTION] Commands (UI -> session, applied between frames)
namespace cmd {
struct SetParam { std::string name; double value; };
struct SetParamText { std::string name; std::string text; };
struct ResetParam { std::string name; };
struct ResetAll {};
struct LoadPreset { std::string path; };
struct SavePreset { std::string path; };
struct SetAutopilot { bool on; };
struct SetPaused { bool on; };
struct StepOnce {};                       // one game tick (+ one pipeline frame), or next recorded frame
struct StepBack {};                       // recordings only
struct Seek { int64_t index; };           // recordings only
struct Rerun {};                          // re-run the pipeline on the current frame with the current params
struct SetSpeed { double factor; };
struct OpenRecording { std::string path; };  // a .srec file
struct OpenWindow { std::string title; };    // a live X11 window by title substring
struct UseGame { uint64_t seed; };
struct RestartGame {};
struct HoldKey { bool down; };            // manual jump key (autopilot off)
struct SetTaps { bool on; };              // fill the DebugTaps (the UI's other views, the pixel inspector)
}  // namespace cmd
using SessionCommand = std::variant<cmd::SetParam, cmd::SetParamText, cmd::ResetParam, cmd::ResetAll, cmd::LoadPreset,
                             cmd::SavePreset, cmd::SetAutopilot, cmd::SetPaused, cmd::StepOnce, cmd::StepBack,
                             cmd::Seek, cmd::Rerun, cmd::SetSpeed, cmd::OpenRecording, cmd::OpenWindow, cmd::UseGame,
                             cmd::RestartGame, cmd::HoldKey, cmd::SetTaps>;

// [SECTION] Session
struct SessionOptions {
  vision::Backend backend = vision::Backend::Vulkan;
  std::string agent = "rooftop";
  uint64_t seed = 1;
  std::string aimBasis, cnnWeights;   // empty: shipped assets, else synthetic fallback
  bool autopilot = true;
  bool taps = true;                   // fill DebugTaps every frame (initially; cmd::SetTaps changes it)
  bool realClock = true;              // false: each update() advances the game by exactly one agent frame (tests)
  double virtualFrameMs = 16.6667;    // game time per update() when !realClock
};

struct RecordingState;  // an open .srec (Session.cpp)

class Session {
 public:
  // Declares vision params into `params` before the plugin adds its own.
  static core::Result<std::unique_ptr<Session>> create(SessionOptions options, core::ParamRegistry& params,
                                                       const std::string& presetPath = "",
                                                       const std::vector<std::string>& sets = {});
  ~Session();  // releases every key (a live window's XTest sink included)

  void post(SessionCommand c) { m_queue.push_back(std::move(c)); }
  // Applies queued commands, advances the source on the clock and processes at most one frame.
  // Returns true when a new snapshot was published.
  bool update();
  std::shared_ptr<const Snapshot> snapshot() const { return m_snapshot; }

  const core::ParamRegistry& params() const { return m_params; }
  // Messages for the UI: the last command error ("" none) and an info line.
  const std::string& lastError() const { return m_lastError; }
  const std::string& lastInfo() const { return m_lastInfo; }
  bool autopilot() const { return m_autopilot; }
  // Live window only: the autopilot is on but waits for the game window to have the input focus
  // (keys go out only then; XTestKeySink's rule).
  bool autopilotArmed() const { return m_armed; }
  bool paused() const { return m_paused; }
  bool taps() const { return m_options.taps; }
  double speed() const { return m_speed; }
  bool syntheticModels() const { return m_synthetic; }
  SourceKind sourceKind() const;
  std::string sourceName() const;     // one line: "built-in rooftop game, seed 3", the recording, the window
  bool recording() const { return m_recording != nullptr; }
  const std::string& recordingPath() const;
  // "" for an intact recording; else the reader's one line (what was lost); the intact part plays.
  const std::string& recordingDamage() const;
  int64_t currentIndex() const;       // game tick, recording frame position or the window capture's index
  int64_t recordingLength() const;
  const std::vector<GameStat>& games() const { return m_games; }
  const std::vector<double>& pressMs() const { return m_pressMs; }
  std::string deviceName() const;
  const char* backendName() const;
  const std::string& agentName() const;

 private:
  Session(SessionOptions options, core::ParamRegistry& params);
  void apply(const SessionCommand& c);
  core::Status processFrame(bool rerun);
  void advanceGameTo(int64_t gameNs);
  void endGame(const std::string& cause);
  void releaseKeys();
  void closeWindow();
  core::Status openWindow(const std::string& title);
  core::Status loadRecordedFrame(int64_t index);
  bool captureWindowFrame();          // one capture; false: none this time (error or ended, see messages)
  void sendWindowKeys(const saccade_action& action, Snapshot& snap);
  bool recordedKeyHeld(int64_t tNs) const;

  SessionOptions m_options;
  core::ParamRegistry& m_params;
  std::unique_ptr<vision::VisionPipeline> m_pipeline;
  std::unique_ptr<AgentPlugin> m_plugin;
  PerceptBuilder m_percept;
  std::unique_ptr<games::rooftop::RooftopGame> m_game;
  std::unique_ptr<RecordingState> m_recording;
  int64_t m_recIndex = 0;              // position in the recording (0-based)
  std::unique_ptr<capture::FrameSource> m_window;  // live X11 window (X11WindowSource)
  std::unique_ptr<input::KeySink> m_sink;          // its XTestKeySink (keys only while it has focus)

  core::Frame m_frame;                 // latest source frame
  core::Point2f m_gaze{120, 150};      // the agent's next gaze (working px)
  core::Point2f m_frameGaze{120, 150}; // the gaze m_frame was last processed at (re-runs reuse it)
  std::deque<SessionCommand> m_queue;
  std::shared_ptr<const Snapshot> m_snapshot;
  int64_t m_serial = 0;
  std::string m_lastError, m_lastInfo, m_empty;

  bool m_autopilot = true, m_armed = false, m_paused = false, m_stepRequest = false, m_rerunRequest = false;
  bool m_newFrame = false;             // a recorded frame was loaded (seek/step): process it
  bool m_manualKey = false;
  double m_speed = 1.0;
  bool m_synthetic = false;
  int64_t m_lastRealNs = 0;            // real clock at the previous update
  int64_t m_gameNs = 0;                // game clock
  int64_t m_ticks = 0;
  int64_t m_pressAt, m_releaseAt;      // the jump key's press interval, game clock
  double m_gameOverSince = -1;
  int m_jumps = 0, m_gameOverSeen = 0;
  std::vector<GameStat> m_games;
  std::vector<double> m_pressMs;
};

}  // namespace saccade::host

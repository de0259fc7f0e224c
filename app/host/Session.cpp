// Implementation of the debugger's live frame loop (Session.h): sources, clocks, commands, snapshots.
#include "host/Session.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "core/Assets.h"
#include "core/Clock.h"
#include "core/Log.h"
#include "core/Rng.h"
#include "capture/X11WindowSource.h"
#include "input/Keymap.h"
#include "input/XTestKeySink.h"
#include "record/RecordingReader.h"
#include "record/RecordingWriter.h"
#include "host/Presets.h"
#include "rooftop/RooftopGame.h"
#include "vision/VisionParams.h"

namespace saccade::host {

namespace {
constexpr int64_t kNever = std::numeric_limits<int64_t>::max();
constexpr int64_t kMaxStepNs = 100'000'000;  // real time one update() may advance the game (a slow frame slows the game)
int64_t tickTimeNs(int64_t k) { return k * 1'000'000'000LL / 60; }
double msSince(int64_t t0) { return static_cast<double>(core::monotonicNs() - t0) * 1e-6; }

GroundTruth truthOf(const games::rooftop::RooftopGame& game) {
  const auto t = game.truth();
  GroundTruth g;
  g.valid = !game.world().dead();
  g.runnerX = t.runner.x * 2;
  g.runnerY = t.runner.y * 2;
  g.runnerW = t.runner.w * 2;
  g.runnerH = t.runner.h * 2;
  g.speedPxS = t.speed * 2;
  g.distanceM = t.distanceM;
  return g;
}
}  // namespace

// [SECTION] Recordings
// An open .srec: the reader (random access by frame position) and, per frame position, the ground
// truth and the PERCEPT text the recording carries (dumpRooftopFrames writes truth; a live run its
// percept summaries).
struct RecordingState {
  std::unique_ptr<record::RecordingReader> reader;
  std::vector<GroundTruth> truth;
  std::vector<std::string> percepts;

  static core::Result<std::unique_ptr<RecordingState>> open(const std::string& path) {
    auto reader = record::RecordingReader::open(path);
    if (!reader) return reader.error();
    auto r = std::make_unique<RecordingState>();
    r->reader = std::move(reader.value());
    const auto& frames = r->reader->frames();
    if (frames.empty())
      return core::makeError(core::ErrorCode::BadInput,
                             path + ": no frames" + (r->reader->damage().empty() ? "" : " (" + r->reader->damage() + ")"));
    r->truth.resize(frames.size());
    r->percepts.resize(frames.size());
    std::unordered_map<int64_t, size_t> position;  // Frame::index -> position
    for (size_t i = 0; i < frames.size(); ++i) position.emplace(frames[i].index, i);
    for (const auto& p : r->reader->percepts()) {
      const auto it = position.find(p.frameIndex);
      if (it == position.end()) continue;
      r->percepts[it->second] = p.text;
      const auto j = nlohmann::json::parse(p.text, nullptr, false);
      if (j.is_discarded() || !j.is_object() || !j.contains("truth")) continue;
      const auto& t = j["truth"];
      if (!t.is_object() || !t.contains("runner") || !t["runner"].is_array() || t["runner"].size() != 4) continue;
      GroundTruth& g = r->truth[it->second];
      g.valid = true;
      g.runnerX = t["runner"][0].get<float>();
      g.runnerY = t["runner"][1].get<float>();
      g.runnerW = t["runner"][2].get<float>();
      g.runnerH = t["runner"][3].get<float>();
      g.speedPxS = t.value("speed_px_s", 0.0f);
      g.distanceM = t.value("distance_m", 0);
    }
    return r;
  }
};

core::Status dumpRooftopFrames(const std::string& path, int frames, uint64_t seed) {
  games::rooftop::RooftopGame game;
  game.reset(seed);
  record::WriterOptions wo;
  wo.blockWhenFull = true;  // offline: wait for the writer thread rather than drop frames
  auto writer = record::RecordingWriter::create(path, {"rooftop", seed, games::kFrameWidth, games::kFrameHeight, ""}, wo);
  if (!writer) return writer.error();
  record::RecordingWriter& rec = *writer.value();
  core::Frame f;
  for (int i = 0; i < frames; ++i) {
    f.width = games::kFrameWidth;
    f.height = games::kFrameHeight;
    f.rgba.resize(games::kFrameBytes);  // the writer hands back a recycled buffer (or an empty one)
    game.render(f.rgba);
    f.index = i;
    f.tCaptureNs = tickTimeNs(i);
    const GroundTruth t = truthOf(game);
    const nlohmann::json truth = {{"truth", {{"runner", {t.runnerX, t.runnerY, t.runnerW, t.runnerH}},
                                             {"speed_px_s", t.speedPxS}, {"distance_m", t.distanceM}}}};
    if (t.valid) rec.addPercept(f.tCaptureNs, i, truth.dump());  // no truth once the runner is dead
    if (!rec.addFrame(std::move(f))) break;  // only when the writer failed: close() says why
    game.step(games::GameKeys{});
  }
  return rec.close();
}

core::Result<vision::PipelineModels> loadModelsOrSynthetic(const std::string& aimPath, const std::string& cnnPath,
                                                            uint64_t seed, bool& synthetic) {
  synthetic = false;
  auto m = vision::loadPipelineModels(aimPath, cnnPath);
  if (m) return m;
  if (!aimPath.empty() || !cnnPath.empty()) return m.error();  // asked for by name: not found is an error
  core::logInfo(m.error().message, "; using synthetic models");
  vision::PipelineModels models;
  core::Rng rng(seed);
  models.aim = vision::randomAimBasis(8, 9, seed);
  models.cnn = vision::CnnWeights::randomInit(rng);
  synthetic = true;
  return models;
}

// [SECTION] Session
Session::Session(SessionOptions options, core::ParamRegistry& params)
    : m_options(std::move(options)), m_params(params), m_pressAt(kNever), m_releaseAt(kNever) {}

Session::~Session() {
  releaseKeys();
  closeWindow();
}

core::Result<std::unique_ptr<Session>> Session::create(SessionOptions options, core::ParamRegistry& params,
                                                       const std::string& presetPath,
                                                       const std::vector<std::string>& sets) {
  std::unique_ptr<Session> s(new Session(options, params));
  if (!params.has("vision.width")) SACCADE_TRY(vision::declareVisionParams(params));
  auto plugin = AgentPlugin::load(options.agent, params, options.seed);
  if (!plugin) return plugin.error();
  s->m_plugin = std::move(plugin.value());
  if (!presetPath.empty()) SACCADE_TRY(params.loadTomlFile(resolvePresetPath(presetPath)));
  SACCADE_TRY(params.applyOverrides(sets));

  auto models = loadModelsOrSynthetic(options.aimBasis, options.cnnWeights, options.seed, s->m_synthetic);
  if (!models) return models.error();
  auto p = vision::VisionPipeline::open(options.backend, std::move(models.value()), params, options.seed);
  if (!p) return p.error();
  s->m_pipeline = std::move(p.value());
  s->m_autopilot = options.autopilot;
  s->m_game = std::make_unique<games::rooftop::RooftopGame>();
  s->m_game->reset(options.seed);
  SACCADE_TRY(s->m_plugin->reset());
  s->m_frame.width = games::kFrameWidth;
  s->m_frame.height = games::kFrameHeight;
  s->m_frame.rgba.resize(games::kFrameBytes);
  s->m_game->render(s->m_frame.rgba);  // a valid first frame even when started paused
  s->m_lastRealNs = core::monotonicNs();
  return s;
}

std::string Session::deviceName() const { return m_pipeline->deviceName(); }
const char* Session::backendName() const { return vision::backendName(m_pipeline->backend()); }
const std::string& Session::agentName() const { return m_plugin->name(); }
SourceKind Session::sourceKind() const {
  return m_recording ? SourceKind::Recording : m_window ? SourceKind::Window : SourceKind::Game;
}
std::string Session::sourceName() const {
  if (m_recording) return "recording " + m_recording->reader->path();
  if (m_window) return m_window->describe();
  return "built-in rooftop game, seed " + std::to_string(m_game->seed());
}
const std::string& Session::recordingPath() const { return m_recording ? m_recording->reader->path() : m_empty; }
const std::string& Session::recordingDamage() const { return m_recording ? m_recording->reader->damage() : m_empty; }
int64_t Session::recordingLength() const {
  return m_recording ? static_cast<int64_t>(m_recording->reader->frames().size()) : 0;
}
int64_t Session::currentIndex() const { return m_recording ? m_recIndex : m_window ? m_frame.index : m_ticks; }

void Session::releaseKeys() {
  m_pressAt = m_releaseAt = kNever;
  m_manualKey = false;
  if (m_sink) m_sink->releaseAll();
}

void Session::closeWindow() {
  m_sink.reset();  // its destructor releases every key
  m_window.reset();
  m_armed = false;
}

core::Status Session::openWindow(const std::string& title) {
  if (title.empty()) return core::makeError(core::ErrorCode::BadInput, "say which window: a title substring");
  capture::CaptureTarget target;
  target.windowName = title;
  auto src = capture::X11WindowSource::open(target);
  if (!src) return src.error();
  auto keymap = input::Keymap::loadFile(core::assetPath("keymaps/rooftop.toml"));
  if (!keymap) return keymap.error();
  input::XTestOptions xo;
  xo.targetWindow = src.value()->windowId();
  auto sink = input::XTestKeySink::create(keymap.value(), xo);
  if (!sink) return sink.error();
  releaseKeys();
  m_recording.reset();
  m_window = std::move(src.value());
  m_sink = std::move(sink.value());
  m_jumps = 0;
  (void)m_plugin->reset();
  m_armed = m_autopilot;  // keys wait until the game window has the focus
  return {};
}

void Session::apply(const SessionCommand& c) {
  std::visit([this](const auto& v) {
    using T = std::decay_t<decltype(v)>;
    auto report = [this](const core::Status& st) { m_lastError = st ? "" : st.error().message; };
    if constexpr (std::is_same_v<T, cmd::SetParam>) report(m_params.setNumber(v.name, v.value, "ui"));
    else if constexpr (std::is_same_v<T, cmd::SetParamText>) report(m_params.setFromText(v.name, v.text, "ui"));
    else if constexpr (std::is_same_v<T, cmd::ResetParam>) m_params.reset(v.name);
    else if constexpr (std::is_same_v<T, cmd::ResetAll>) m_params.resetAll();
    else if constexpr (std::is_same_v<T, cmd::LoadPreset>) {
      // Load into a copy first so a corrupt preset leaves the live values untouched.
      core::ParamRegistry copy = m_params;
      auto st = copy.loadTomlFile(resolvePresetPath(v.path));
      if (st) { m_params = copy; m_lastInfo = "loaded preset " + v.path; }
      report(st);
    } else if constexpr (std::is_same_v<T, cmd::SavePreset>) {
      auto st = m_params.saveTomlFile(v.path);
      if (st) m_lastInfo = "saved preset " + v.path;
      report(st);
    } else if constexpr (std::is_same_v<T, cmd::SetAutopilot>) {
      m_autopilot = v.on;
      m_armed = v.on && m_sink;  // a live window: engage once the game has the focus
      releaseKeys();
    } else if constexpr (std::is_same_v<T, cmd::SetPaused>) {
      m_paused = v.on;
      if (m_paused) releaseKeys();
    } else if constexpr (std::is_same_v<T, cmd::StepOnce>) {
      if (m_recording) report(loadRecordedFrame(m_recIndex + 1));
      else m_stepRequest = true;
    } else if constexpr (std::is_same_v<T, cmd::StepBack>) {
      if (m_recording) report(loadRecordedFrame(m_recIndex - 1));
      else m_lastError = "step back needs a recording (a live source cannot run backwards)";
    } else if constexpr (std::is_same_v<T, cmd::Seek>) {
      if (m_recording) report(loadRecordedFrame(v.index));
    } else if constexpr (std::is_same_v<T, cmd::Rerun>) {
      m_rerunRequest = true;
    } else if constexpr (std::is_same_v<T, cmd::SetSpeed>) {
      m_speed = std::clamp(v.factor, 0.05, 8.0);
    } else if constexpr (std::is_same_v<T, cmd::OpenRecording>) {
      auto r = RecordingState::open(v.path);
      if (!r) { report(r.error()); return; }
      releaseKeys();
      closeWindow();
      m_recording = std::move(r.value());
      m_paused = true;
      (void)m_plugin->reset();
      if (auto st = loadRecordedFrame(0); !st) { report(st); m_recording.reset(); return; }
      const auto& rd = *m_recording->reader;
      m_lastInfo = "opened " + rd.path() + " (" + std::to_string(rd.frames().size()) + " frames)";
      // A damaged file plays its intact part; the reader's line says what was lost.
      m_lastError = rd.damage();
    } else if constexpr (std::is_same_v<T, cmd::OpenWindow>) {
      if (auto st = openWindow(v.title); !st) { report(st); return; }
      m_lastInfo = "live: " + m_window->describe();
      m_lastError.clear();
    } else if constexpr (std::is_same_v<T, cmd::UseGame>) {
      m_recording.reset();
      closeWindow();
      m_game->reset(v.seed);
      (void)m_plugin->reset();
      m_ticks = 0; m_gameNs = 0; m_jumps = 0; m_gameOverSince = -1;
      releaseKeys();
      m_lastInfo = "built-in game, seed " + std::to_string(v.seed);
    } else if constexpr (std::is_same_v<T, cmd::RestartGame>) {
      if (!m_recording && !m_window) endGame("restart");
    } else if constexpr (std::is_same_v<T, cmd::SetTaps>) {
      m_options.taps = v.on;
    } else if constexpr (std::is_same_v<T, cmd::HoldKey>) {
      if (!m_autopilot && !m_window) m_manualKey = v.down;  // never type into a live window by hand from here
    }
  }, c);
}

core::Status Session::loadRecordedFrame(int64_t index) {
  const int64_t n = static_cast<int64_t>(m_recording->reader->frames().size());
  index = std::clamp<int64_t>(index, 0, n - 1);
  SACCADE_TRY(m_recording->reader->readFrame(static_cast<size_t>(index), m_frame));
  m_recIndex = index;
  m_newFrame = true;
  return {};
}

bool Session::recordedKeyHeld(int64_t tNs) const {
  bool down = false;
  for (const auto& k : m_recording->reader->keys()) {
    if (k.tNs > tNs) break;
    if (k.key == core::Key::Jump) down = k.down;
  }
  return down;
}

bool Session::captureWindowFrame() {
  auto got = m_window->next(m_frame);
  if (!got) {  // unmapped, off-screen: a later capture may work
    m_lastInfo = "capture: " + got.error().message;
    return false;
  }
  if (!got.value()) {  // closed, X gone: stay on the last frame
    m_lastError = m_window->endReason();
    m_autopilot = false;
    releaseKeys();
    m_paused = true;
    return false;
  }
  return true;
}

void Session::endGame(const std::string& cause) {
  const auto& w = m_game->world();
  m_games.push_back({m_game->seed(), static_cast<int>(w.distanceM()), cause, w.time(), m_jumps});
  const uint64_t next = m_game->seed() + 1;
  m_game->reset(next);
  (void)m_plugin->reset();
  m_ticks = 0; m_gameNs = 0; m_jumps = 0; m_gameOverSince = -1; m_gameOverSeen = 0;
  releaseKeys();
}

void Session::advanceGameTo(int64_t gameNs) {
  auto held = [&](int64_t at) { return m_manualKey || (at >= m_pressAt && at < m_releaseAt); };
  while (tickTimeNs(m_ticks + 1) <= gameNs) {
    ++m_ticks;
    games::GameKeys keys;
    keys.jump = held(tickTimeNs(m_ticks));
    m_game->step(keys);
  }
  m_gameNs = gameNs;
}

bool Session::update() {
  while (!m_queue.empty()) {
    SessionCommand c = std::move(m_queue.front());
    m_queue.pop_front();
    apply(c);
  }
  const int64_t realNow = core::monotonicNs();
  const int64_t realDt = std::min<int64_t>(realNow - m_lastRealNs, kMaxStepNs);
  m_lastRealNs = realNow;

  // What runs this update: a new frame (the agent ticks on it) or the same frame again (rerun:
  // same gaze, only parameters differ).
  bool process = false, rerun = false;
  if (m_recording) {
    // Playing (not paused): one recorded frame per update, pausing on the last one.
    if (!m_paused && !m_newFrame) {
      if (m_recIndex + 1 < recordingLength()) {
        if (auto st = loadRecordedFrame(m_recIndex + 1); !st) { m_lastError = st.error().message; m_paused = true; }
      } else {
        m_paused = true;
      }
    }
    process = m_newFrame || m_rerunRequest;
    rerun = !m_newFrame;
  } else if (m_window) {
    if ((!m_paused || m_stepRequest) && captureWindowFrame()) process = true;
    else if (m_rerunRequest) process = rerun = true;
  } else {
    if (!m_paused) {
      const int64_t dt = m_options.realClock ? static_cast<int64_t>(static_cast<double>(realDt) * m_speed)
                                             : static_cast<int64_t>(m_options.virtualFrameMs * 1e6);
      advanceGameTo(m_gameNs + dt);
      process = true;
    } else if (m_stepRequest) {
      advanceGameTo(tickTimeNs(m_ticks + 1));
      process = true;
    } else if (m_rerunRequest) {
      process = rerun = true;
    }
    // A game that is over ends after the agent saw it or 2 s: next seed.
    const auto& w = m_game->world();
    if (w.dead() && m_game->gameOverShown()) {
      if (m_gameOverSince < 0) m_gameOverSince = w.time();
      if (m_gameOverSeen > 0 || w.time() - m_gameOverSince > 2.0 || w.runner().deadTime > 2.0)
        endGame(games::rooftop::toString(w.runner().cause));
    }
    if (process && !rerun) {
      m_game->render(m_frame.rgba);
      m_frame.index = m_ticks;
      m_frame.tCaptureNs = m_gameNs;
    }
  }
  m_stepRequest = m_rerunRequest = m_newFrame = false;
  if (!process) return false;
  if (auto st = processFrame(rerun); !st) {
    m_lastError = st.error().message;
    m_autopilot = m_armed = false;  // the design: a failing agent stops the autopilot
    releaseKeys();
  }
  return true;
}

void Session::sendWindowKeys(const saccade_action& action, Snapshot& snap) {
  if (!m_autopilot || m_paused) return;
  if (m_armed) {  // the operator turned the autopilot on: engage once the game window has the focus
    if (!m_sink->resume()) return;
    m_armed = false;
    m_lastInfo = "autopilot engaged on " + m_window->describe();
  }
  if (m_sink->autopilotStopped()) {  // focus lost, panic key, signal: the operator turns it on again
    m_lastError = "autopilot stopped: " + m_sink->stopReason();
    m_autopilot = false;
    return;
  }
  for (uint32_t i = 0; i < action.key_count && i < SACCADE_MAX_KEY_EVENTS; ++i) {
    const auto& k = action.keys[i];
    const core::Key key = k.action == SACCADE_ACTION_DASH ? core::Key::Dash : core::Key::Jump;
    core::Status st;
    if (k.op == SACCADE_KEY_PRESS) st = m_sink->press(key);
    else if (k.op == SACCADE_KEY_RELEASE) st = m_sink->release(key);
    else if (k.op == SACCADE_KEY_HOLD && k.duration_ns > 0) {
      st = m_sink->hold(key, k.duration_ns);
      if (st) { ++m_jumps; m_pressMs.push_back(static_cast<double>(k.duration_ns) * 1e-6); }
    }
    if (!st) {
      m_lastError = st.error().message;
      m_autopilot = false;
      return;
    }
    snap.keySent = true;
  }
}

core::Status Session::processFrame(bool rerun) {
  // Latency starts at the capture: a window frame's own timestamp (same clock), else now.
  const int64_t captureReal = m_window && !rerun ? m_frame.tCaptureNs : core::monotonicNs();
  auto snap = std::make_shared<Snapshot>();
  snap->serial = ++m_serial;
  snap->frame = m_frame;
  snap->autopilot = m_autopilot;
  auto held = [&](int64_t at) { return m_manualKey || (at >= m_pressAt && at < m_releaseAt); };
  if (m_recording) {
    const auto pos = static_cast<size_t>(m_recIndex);
    snap->sourceIndex = m_recIndex;
    snap->sourceCount = static_cast<int64_t>(m_recording->reader->frames().size());
    snap->truth = m_recording->truth[pos];
    snap->recordedPercept = m_recording->percepts[pos];
    snap->keyHeld = recordedKeyHeld(m_frame.tCaptureNs);
  } else if (m_window) {
    snap->sourceIndex = m_frame.index;
    snap->keyHeld = m_sink->isDown(core::Key::Jump);
  } else {
    snap->sourceIndex = m_ticks;
    snap->truth = truthOf(*m_game);
    snap->keyHeld = held(m_gameNs);
  }
  int64_t t0 = core::monotonicNs();
  if (!rerun) m_frameGaze = m_gaze;
  auto bb = m_pipeline->run(m_frame, m_frameGaze, m_params, m_options.taps ? &snap->taps : nullptr);
  snap->pipelineMs = msSince(t0);
  if (!bb) {
    snap->error = bb.error().message;
    m_snapshot = std::move(snap);
    return bb.error();
  }
  snap->bb = std::move(bb.value());
  t0 = core::monotonicNs();
  const int64_t now = m_recording || m_window ? m_frame.tCaptureNs : m_gameNs;
  const saccade_percept& percept = m_percept.build(snap->bb, m_frame, now, snap->keyHeld ? 1 : 0);
  auto action = std::make_unique<saccade_action>();
  auto st = m_plugin->tick(percept, *action);
  snap->agentMs = msSince(t0);
  if (!st) {
    snap->error = st.error().message;
    m_snapshot = std::move(snap);
    return st.error();
  }
  snap->overlays.assign(action->overlays, action->overlays + std::min<uint32_t>(action->overlay_count, SACCADE_MAX_OVERLAYS));
  for (uint32_t i = 0; i < action->note_count && i < SACCADE_MAX_NOTES; ++i) {
    snap->notes.emplace_back(action->notes[i].key, action->notes[i].value);
    if (std::string_view(action->notes[i].key) == "speed_px_s") snap->agentSpeedPxS = std::atof(action->notes[i].value);
  }
  if (action->game_over) ++m_gameOverSeen;
  // Keys: the built-in game through its simulated key state, a live window through XTest (only
  // while it has the focus); a recording receives none.
  if (m_window) {
    sendWindowKeys(*action, *snap);
  } else if (m_autopilot && !m_recording && !m_paused) {
    // The key reaches the game as late as the agent took to decide, in game time (real time x speed,
    // capped like the clock; 0 on the test clock): the game runs on while the pipeline works.
    const int64_t decideNs = std::min<int64_t>(core::monotonicNs() - captureReal, kMaxStepNs);
    const int64_t at = m_gameNs + (m_options.realClock ? static_cast<int64_t>(static_cast<double>(decideNs) * m_speed) : 0);
    for (uint32_t i = 0; i < action->key_count && i < SACCADE_MAX_KEY_EVENTS; ++i) {
      const auto& k = action->keys[i];
      if (k.action != SACCADE_ACTION_JUMP) continue;
      if (k.op == SACCADE_KEY_PRESS) { m_pressAt = at; m_releaseAt = kNever; }
      if (k.op == SACCADE_KEY_RELEASE) m_releaseAt = at;
      if (k.op == SACCADE_KEY_HOLD && k.duration_ns > 0) {
        m_pressAt = at;
        m_releaseAt = at + k.duration_ns;
        ++m_jumps;
        m_pressMs.push_back(static_cast<double>(k.duration_ns) * 1e-6);
        snap->keySent = true;
      }
    }
  }
  if (!rerun) m_gaze = {action->next_gaze_x, action->next_gaze_y};
  snap->latencyMs = msSince(captureReal);
  m_snapshot = std::move(snap);
  return {};
}

}  // namespace saccade::host

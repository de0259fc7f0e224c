// Implementation of the debugger's live frame loop (Session.h): sources, clocks, commands, snapshots.
#include "host/Session.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/Clock.h"
#include "core/Log.h"
#include "core/Rng.h"
#include "host/Presets.h"
#include "rooftop/RooftopGame.h"
#include "vision/ImageFile.h"
#include "vision/VisionParams.h"

namespace saccade::host {

namespace {
constexpr int64_t kNever = std::numeric_limits<int64_t>::max();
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
core::Result<PngRecording> PngRecording::open(const std::string& dir) {
  const std::string metaPath = dir + "/meta.json";
  std::ifstream in(metaPath);
  if (!in) return core::makeError(core::ErrorCode::BadInput, metaPath + ": cannot open recording metadata");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("frames") || !j["frames"].is_array())
    return core::makeError(core::ErrorCode::BadInput, metaPath + ": not a recording (expected {\"frames\":[...]})");
  PngRecording r;
  r.dir = dir;
  for (const auto& f : j["frames"]) {
    if (!f.is_object() || !f.contains("file") || !f["file"].is_string())
      return core::makeError(core::ErrorCode::BadInput, metaPath + ": a frame entry has no \"file\"");
    RecordedFrameInfo info;
    info.index = f.value("index", static_cast<int64_t>(r.frames.size()));
    info.file = f["file"].get<std::string>();
    info.tNs = f.value("t_ns", static_cast<int64_t>(0));
    if (f.contains("runner") && f["runner"].is_array() && f["runner"].size() == 4) {
      info.hasTruth = true;
      for (size_t i = 0; i < 4; ++i) info.runner[i] = f["runner"][i].get<float>();
      info.speed = f.value("speed", 0.0f);
    }
    r.frames.push_back(std::move(info));
  }
  if (r.frames.empty()) return core::makeError(core::ErrorCode::BadInput, metaPath + ": recording has no frames");
  return r;
}

core::Status dumpRooftopFrames(const std::string& dir, int frames, uint64_t seed) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return core::makeError(core::ErrorCode::BadInput, dir + ": cannot create directory");
  games::rooftop::RooftopGame game;
  game.reset(seed);
  core::Frame f;
  f.width = games::kFrameWidth;
  f.height = games::kFrameHeight;
  f.rgba.resize(games::kFrameBytes);
  nlohmann::json list = nlohmann::json::array();
  for (int i = 0; i < frames; ++i) {
    game.render(f.rgba);
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    SACCADE_TRY(vision::saveFrame(dir + "/" + name, f));
    const auto t = game.truth();
    list.push_back({{"index", i}, {"file", name}, {"t_ns", tickTimeNs(i)},
                    {"runner", {t.runner.x * 2, t.runner.y * 2, t.runner.w * 2, t.runner.h * 2}},
                    {"speed", t.speed * 2}});
    game.step(games::GameKeys{});
  }
  nlohmann::json meta{{"source", "rooftop"}, {"seed", seed}, {"frames", list}};
  std::ofstream out(dir + "/meta.json");
  out << meta.dump(1) << "\n";
  if (!out) return core::makeError(core::ErrorCode::Runtime, dir + "/meta.json: write failed");
  return {};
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

Session::~Session() { releaseKeys(); }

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
int64_t Session::currentIndex() const { return m_recording ? m_recIndex : m_ticks; }

void Session::releaseKeys() {
  m_pressAt = m_releaseAt = kNever;
  m_manualKey = false;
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
      releaseKeys();
    } else if constexpr (std::is_same_v<T, cmd::SetPaused>) {
      m_paused = v.on;
      if (m_paused) releaseKeys();
    } else if constexpr (std::is_same_v<T, cmd::StepOnce>) {
      if (m_recording) { if (auto st = loadRecordedFrame(m_recIndex + 1); !st) report(st); }
      else m_stepRequest = true;
    } else if constexpr (std::is_same_v<T, cmd::StepBack>) {
      if (m_recording) { if (auto st = loadRecordedFrame(m_recIndex - 1); !st) report(st); }
      else m_lastError = "step back needs a recording (the live game cannot run backwards)";
    } else if constexpr (std::is_same_v<T, cmd::Seek>) {
      if (m_recording) { if (auto st = loadRecordedFrame(v.index); !st) report(st); }
    } else if constexpr (std::is_same_v<T, cmd::Rerun>) {
      m_rerunRequest = true;
    } else if constexpr (std::is_same_v<T, cmd::SetSpeed>) {
      m_speed = std::clamp(v.factor, 0.05, 8.0);
    } else if constexpr (std::is_same_v<T, cmd::OpenRecording>) {
      auto r = PngRecording::open(v.dir);
      if (!r) { report(r.error()); return; }
      m_recording = std::move(r.value());
      releaseKeys();
      m_paused = true;
      if (auto st = loadRecordedFrame(0); !st) { report(st); m_recording.reset(); return; }
      m_lastInfo = "opened recording " + v.dir + " (" + std::to_string(m_recording->frames.size()) + " frames)";
      m_lastError.clear();
    } else if constexpr (std::is_same_v<T, cmd::UseGame>) {
      m_recording.reset();
      m_game->reset(v.seed);
      (void)m_plugin->reset();
      m_ticks = 0; m_gameNs = 0; m_jumps = 0; m_gameOverSince = -1;
      releaseKeys();
      m_lastInfo = "built-in game, seed " + std::to_string(v.seed);
    } else if constexpr (std::is_same_v<T, cmd::RestartGame>) {
      if (!m_recording) endGame("restart");
    } else if constexpr (std::is_same_v<T, cmd::HoldKey>) {
      if (!m_autopilot) m_manualKey = v.down;
    }
  }, c);
}

core::Status Session::loadRecordedFrame(int64_t index) {
  const int64_t n = static_cast<int64_t>(m_recording->frames.size());
  index = std::clamp<int64_t>(index, 0, n - 1);
  const auto& info = m_recording->frames[static_cast<size_t>(index)];
  auto f = vision::loadFrame(m_recording->dir + "/" + info.file);
  if (!f) return f.error();
  m_frame = std::move(f.value());
  m_frame.index = info.index;
  m_frame.tCaptureNs = info.tNs;
  m_recIndex = index;
  m_rerunRequest = true;
  return {};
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
  const int64_t realDt = std::min<int64_t>(realNow - m_lastRealNs, 100'000'000);  // at most 100 ms per update
  m_lastRealNs = realNow;

  bool process = false, tickAgent = true;
  if (m_recording) {
    process = m_rerunRequest;
    tickAgent = true;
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
      process = true;
    }
    // A game that is over ends after the agent saw it or 2 s: next seed.
    const auto& w = m_game->world();
    if (w.dead() && m_game->gameOverShown()) {
      if (m_gameOverSince < 0) m_gameOverSince = w.time();
      if (m_gameOverSeen > 0 || w.time() - m_gameOverSince > 2.0 || w.runner().deadTime > 2.0)
        endGame(games::rooftop::toString(w.runner().cause));
    }
    if (process && !m_rerunRequest) {
      m_game->render(m_frame.rgba);
      m_frame.index = m_ticks;
      m_frame.tCaptureNs = m_gameNs;
    }
  }
  // A re-run of the same frame (not a new game frame) repeats its gaze, so only parameters differ.
  const bool rerun = m_rerunRequest && !m_stepRequest && (m_recording.has_value() || m_paused);
  m_stepRequest = false;
  m_rerunRequest = false;
  if (!process) return false;
  if (auto st = processFrame(tickAgent, rerun && !m_recording); !st) {
    m_lastError = st.error().message;
    m_autopilot = false;  // the design: a failing agent stops the autopilot
    releaseKeys();
  }
  return true;
}

core::Status Session::processFrame(bool tickAgent, bool rerun) {
  const int64_t captureReal = core::monotonicNs();
  auto snap = std::make_shared<Snapshot>();
  snap->serial = ++m_serial;
  snap->frame = m_frame;
  snap->autopilot = m_autopilot;
  auto held = [&](int64_t at) { return m_manualKey || (at >= m_pressAt && at < m_releaseAt); };
  snap->keyHeld = !m_recording && held(m_gameNs);
  if (m_recording) {
    const auto& info = m_recording->frames[static_cast<size_t>(m_recIndex)];
    snap->sourceIndex = m_recIndex;
    snap->sourceCount = static_cast<int64_t>(m_recording->frames.size());
    if (info.hasTruth) {
      snap->truth = {true, info.runner[0], info.runner[1], info.runner[2], info.runner[3], info.speed, 0};
    }
  } else {
    snap->sourceIndex = m_ticks;
    snap->truth = truthOf(*m_game);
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
  if (tickAgent) {
    t0 = core::monotonicNs();
    const int64_t now = m_recording ? m_frame.tCaptureNs : m_gameNs;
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
    // Keys: only the live game with the autopilot on receives them (a recording has no key sink).
    if (m_autopilot && !m_recording && !m_paused) {
      for (uint32_t i = 0; i < action->key_count && i < SACCADE_MAX_KEY_EVENTS; ++i) {
        const auto& k = action->keys[i];
        if (k.action != SACCADE_ACTION_JUMP) continue;
        if (k.op == SACCADE_KEY_PRESS) { m_pressAt = m_gameNs; m_releaseAt = kNever; }
        if (k.op == SACCADE_KEY_RELEASE) m_releaseAt = m_gameNs;
        if (k.op == SACCADE_KEY_HOLD && k.duration_ns > 0) {
          m_pressAt = m_gameNs;
          m_releaseAt = m_gameNs + k.duration_ns;
          ++m_jumps;
          m_pressMs.push_back(static_cast<double>(k.duration_ns) * 1e-6);
        }
      }
    }
    if (!m_recording) m_gaze = {action->next_gaze_x, action->next_gaze_y};
  }
  snap->latencyMs = msSince(captureReal);
  m_snapshot = std::move(snap);
  return {};
}

}  // namespace saccade::host
